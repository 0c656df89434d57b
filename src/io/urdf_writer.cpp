// URDF export of a compiled Model: one URDF link per body, fixed-joint child
// links for the other named frames, and the joint order kept (see docs/urdf.md).
#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "modyn/errors.hpp"
#include "modyn/io/urdf.hpp"

namespace modyn {

namespace {

std::string num(double x) {
  if (x == 0.0) return "0";  // also for -0
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}
std::string num3(const Vector3& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

// Declared on <robot> for modyn's extension elements (<modyn:spring>,
// <modyn:rotorInertia>), which other URDF readers skip.
constexpr const char* kModynNamespace = "urn:modyn:urdf";

bool isIdentity(const Transform& T) {
  return T.R == Matrix3::Identity() && T.p == Vector3::Zero();
}
bool equal(const Transform& a, const Transform& b) {
  return a.R == b.R && a.p == b.p;
}

// A fixed URDF joint hanging from the link of a body: a named frame, or an
// attachment point that keeps the joint order.
struct FixedChild {
  std::string joint;
  std::string link;
  Transform placement;  // body_T_link
};

class Writer {
 public:
  explicit Writer(const Model& m) : m_(m) {
    for (const Frame& f : m.frames) reserved_.insert(f.name);
    for (int b = 1; b < m.nbodies; ++b) reserved_.insert(m.joint_names[b]);
  }

  std::string write() {
    const std::string model = "toUrdf: model '" + m_.name + "'";
    for (int b = 1; b < m_.nbodies; ++b) {
      if (m_.joint_type[b] == JointType::Screw)
        throw Error(model + ": joint '" + m_.joint_names[b] +
                    "' is a screw joint, which URDF cannot express");
      if (m_.joint_type[b] == JointType::Spherical)
        throw Error(
            model + ": joint '" + m_.joint_names[b] +
            "' is a spherical joint, which URDF cannot express (URDF has no spherical joint)");
    }
    // URDF describes trees of rigid bodies; what it cannot hold is refused
    // rather than dropped, so that the file always re-imports to the same model.
    // (A universal joint is two revolute joints with a massless cross body in
    // the model, and is written so; an actuated rod closes a loop.)
    if (!m_.loops.empty()) {
      const LoopClosure& l = m_.loops.front();
      throw Error(model + " has " + std::to_string(m_.loops.size()) + " closed loop" +
                  (m_.loops.size() == 1 ? "" : "s") + " (closed by " + toString(l.kind) + " '" +
                  l.rod + "'), which URDF cannot express (URDF describes trees)");
    }
    if (!m_.springs.empty())
      throw Error(model + " has spring '" + m_.springs.front().name +
                  "' between two bodies, which URDF cannot express");
    if (!m_.loads.empty())
      throw Error(model + " has external load '" + m_.loads.front().name +
                  "', which URDF cannot express");
    chooseBodyLinks();
    collectFixedChildren();
    attachJoints();
    keepBaseFrame();
    return emit();
  }

 private:
  // A model name, unless already written (then a fresh one).
  std::string own(const std::string& name) {
    if (!name.empty() && emitted_.insert(name).second) return name;
    return fresh(name.empty() ? "unnamed" : name);
  }
  // A name that no frame or joint of the model has and none written so far.
  std::string fresh(const std::string& wanted) {
    std::string n = wanted;
    for (int k = 2; reserved_.contains(n) || emitted_.contains(n); ++k)
      n = wanted + "_" + std::to_string(k);
    emitted_.insert(n);
    return n;
  }

  void chooseBodyLinks() {
    used_.assign(m_.frames.size(), false);
    body_link_.resize(m_.nbodies);
    joint_name_.resize(m_.nbodies);
    for (int b = 1; b < m_.nbodies; ++b) {
      joint_name_[b] = own(m_.joint_names[b]);
      for (size_t f = 0; f < m_.frames.size(); ++f) {
        const Frame& fr = m_.frames[f];
        if (fr.body == b && fr.kind == FrameKind::Joint && fr.name == m_.joint_names[b] &&
            isIdentity(fr.placement))
          used_[f] = true;
      }
    }
    for (int b = 0; b < m_.nbodies; ++b) {
      // The body's own link: a link frame at the body origin, its name preferred.
      int pick = -1;
      for (size_t f = 0; f < m_.frames.size(); ++f) {
        const Frame& fr = m_.frames[f];
        if (used_[f] || fr.body != b || fr.kind != FrameKind::Link || !isIdentity(fr.placement))
          continue;
        if (pick < 0 || fr.name == m_.body_names[b]) pick = static_cast<int>(f);
        if (fr.name == m_.body_names[b]) break;
      }
      // No link at the world origin (floating base): the base frame gives the
      // root link its name, unless it is "world", which the importer gives its base.
      if (pick < 0 && b == 0) {
        for (size_t f = 0; f < m_.frames.size(); ++f)
          if (!used_[f] && m_.frames[f].body == 0 && m_.frames[f].kind == FrameKind::Base &&
              isIdentity(m_.frames[f].placement) && m_.frames[f].name != "world")
            pick = static_cast<int>(f);
      }
      if (pick >= 0) {
        used_[pick] = true;
        body_link_[b] = own(m_.frames[pick].name);
      } else {
        body_link_[b] = fresh(b == 0 ? "world_root" : m_.joint_names[b] + "_link");
      }
    }
  }

  void collectFixedChildren() {
    fixed_.resize(m_.nbodies);
    for (size_t f = 0; f < m_.frames.size(); ++f) {
      if (used_[f]) continue;
      const Frame& fr = m_.frames[f];
      if (fr.kind == FrameKind::Base && fr.body == 0 && isIdentity(fr.placement)) {
        base_frame_ = static_cast<int>(f);  // see keepBaseFrame()
        continue;
      }
      used_[f] = true;
      FixedChild c{"", "", fr.placement};
      if (fr.kind == FrameKind::Other || fr.kind == FrameKind::Joint) {
        c.joint = own(fr.name);
        // A fixed joint and the link after it share a pose: one URDF pair.
        for (size_t g = f + 1; g < m_.frames.size(); ++g) {
          const Frame& gr = m_.frames[g];
          if (!used_[g] && gr.body == fr.body && gr.kind == FrameKind::Link &&
              equal(gr.placement, fr.placement)) {
            used_[g] = true;
            c.link = own(gr.name);
            break;
          }
        }
        if (c.link.empty()) c.link = fresh(fr.name + "_link");
      } else {
        c.link = own(fr.name);
        c.joint = fresh(fr.name + "_joint");
      }
      fixed_[fr.body].push_back(std::move(c));
    }
  }

  // The importer visits the children of a link in the byte order of their joint
  // names, a fixed child's own children in turn. Hang each moving joint from the
  // body link or one of its fixed child links so that this order is the model's:
  // the body link when the joint's name sorts after the previous child's key,
  // else the fixed child with the smallest (fixed joint name, joint name) key
  // above it; when there is none, add a fixed link whose name sorts after it.
  void attachJoints() {
    attach_.assign(m_.nbodies, -1);
    std::vector<std::vector<int>> children(m_.nbodies);
    for (int b = 1; b < m_.nbodies; ++b) children[m_.parent[b]].push_back(b);
    for (int b = 0; b < m_.nbodies; ++b) {
      using Key = std::pair<std::string, std::string>;
      bool have_last = false;
      Key last;
      for (int c : children[b]) {
        const std::string& n = joint_name_[c];
        int best = -2;  // -2 none, -1 direct, k fixed child k
        Key best_key;
        auto consider = [&](int option, const Key& k) {
          if (have_last && !(last < k)) return;
          if (best == -2 || k < best_key) {
            best = option;
            best_key = k;
          }
        };
        consider(-1, Key(n, ""));
        if (best == -2)
          for (size_t k = 0; k < fixed_[b].size(); ++k)
            consider(static_cast<int>(k), Key(fixed_[b][k].joint, n));
        if (best == -2) {
          const std::string j = fresh(last.first + "_" + n);
          fixed_[b].push_back(FixedChild{j, fresh(j + "_link"), Transform::Identity()});
          best = static_cast<int>(fixed_[b].size()) - 1;
          best_key = Key(j, n);
        }
        attach_[c] = best;
        last = best_key;
        have_last = true;
      }
    }
  }

  // The importer names its base "world", or "__world__" (more underscores)
  // when a link or joint has that name. A base frame at the world origin that
  // this would not reproduce becomes a fixed link at the root.
  void keepBaseFrame() {
    if (base_frame_ < 0) return;
    std::string n = "world";
    if (emitted_.contains(n)) n = "__world__";
    while (emitted_.contains(n)) n += "_";
    const std::string& name = m_.frames[base_frame_].name;
    if (n == name) return;
    const std::string link = own(name);
    fixed_[0].push_back(FixedChild{fresh(name + "_joint"), link, Transform::Identity()});
  }

  tinyxml2::XMLElement* add(tinyxml2::XMLNode* parent, const char* tag) {
    return parent->InsertEndChild(doc_.NewElement(tag))->ToElement();
  }
  void addOrigin(tinyxml2::XMLElement* e, const Transform& T) {
    if (isIdentity(T)) return;
    auto* o = add(e, "origin");
    o->SetAttribute("xyz", num3(T.p).c_str());
    o->SetAttribute("rpy", num3(rpyFromRotation(T.R)).c_str());
  }
  void addLink(tinyxml2::XMLElement* robot, const std::string& name, const Inertia* inertia) {
    auto* l = add(robot, "link");
    l->SetAttribute("name", name.c_str());
    if (inertia == nullptr || (inertia->mass == 0.0 && inertia->I_com.isZero(0.0))) return;
    auto* in = add(l, "inertial");
    auto* o = add(in, "origin");
    o->SetAttribute("xyz", num3(inertia->com).c_str());
    o->SetAttribute("rpy", "0 0 0");
    add(in, "mass")->SetAttribute("value", num(inertia->mass).c_str());
    auto* t = add(in, "inertia");
    const Matrix3& I = inertia->I_com;
    t->SetAttribute("ixx", num(I(0, 0)).c_str());
    t->SetAttribute("ixy", num(I(0, 1)).c_str());
    t->SetAttribute("ixz", num(I(0, 2)).c_str());
    t->SetAttribute("iyy", num(I(1, 1)).c_str());
    t->SetAttribute("iyz", num(I(1, 2)).c_str());
    t->SetAttribute("izz", num(I(2, 2)).c_str());
  }
  tinyxml2::XMLElement* addJoint(tinyxml2::XMLElement* robot, const std::string& name,
                                 const char* type, const std::string& parent,
                                 const std::string& child, const Transform& origin) {
    auto* j = add(robot, "joint");
    j->SetAttribute("name", name.c_str());
    j->SetAttribute("type", type);
    add(j, "parent")->SetAttribute("link", parent.c_str());
    add(j, "child")->SetAttribute("link", child.c_str());
    addOrigin(j, origin);
    return j;
  }

  // Joint friction as URDF <dynamics>, a joint spring as <modyn:spring>, and a
  // gear (ratio, reflected rotor inertia) as a simple <transmission>, written
  // after all links and joints.
  void addDrive(tinyxml2::XMLElement* joint, int b) {
    if (m_.damping[b] != 0.0 || m_.coulomb[b] != 0.0) {
      auto* d = add(joint, "dynamics");
      d->SetAttribute("damping", num(m_.damping[b]).c_str());
      d->SetAttribute("friction", num(m_.coulomb[b]).c_str());
    }
    if (m_.stiffness[b] != 0.0 || m_.rest[b] != 0.0) {
      auto* sp = add(joint, "modyn:spring");
      sp->SetAttribute("stiffness", num(m_.stiffness[b]).c_str());
      sp->SetAttribute("rest", num(m_.rest[b]).c_str());
    }
    if (m_.gear_ratio[b] == 1.0 && m_.armature[b] == 0.0) return;
    auto* t = doc_.NewElement("transmission");
    t->SetAttribute("name", fresh(joint_name_[b] + "_transmission").c_str());
    add(t, "type")->SetText("transmission_interface/SimpleTransmission");
    auto* tj = add(t, "joint");
    tj->SetAttribute("name", joint_name_[b].c_str());
    add(tj, "hardwareInterface")->SetText("hardware_interface/EffortJointInterface");
    auto* a = add(t, "actuator");
    a->SetAttribute("name", fresh(joint_name_[b] + "_motor").c_str());
    add(a, "mechanicalReduction")->SetText(num(m_.gear_ratio[b]).c_str());
    const double r = m_.gear_ratio[b];
    if (m_.armature[b] != 0.0)
      add(a, "modyn:rotorInertia")->SetText(num(m_.armature[b] / (r * r)).c_str());
    transmissions_.push_back(t);
  }

  std::string emit() {
    doc_.InsertEndChild(doc_.NewDeclaration());
    doc_.InsertEndChild(doc_.NewComment(" Written by modyn::toUrdf "));
    auto* robot = add(&doc_, "robot");
    robot->SetAttribute("name", m_.name.c_str());
    robot->SetAttribute("xmlns:modyn", kModynNamespace);
    std::unordered_map<std::string, const MimicRecord*> mimic;
    for (const MimicRecord& r : m_.mimics) mimic[r.joint] = &r;
    std::unordered_map<std::string, std::string> exported;  // model joint name -> URDF joint name
    for (int b = 1; b < m_.nbodies; ++b) exported.emplace(m_.joint_names[b], joint_name_[b]);

    for (int b = 0; b < m_.nbodies; ++b) {
      addLink(robot, body_link_[b], &m_.inertia[b]);
      for (const FixedChild& c : fixed_[b]) {
        addLink(robot, c.link, nullptr);
        addJoint(robot, c.joint, "fixed", body_link_[b], c.link, c.placement);
      }
      if (b == 0) continue;
      const int p = m_.parent[b];
      const JointType t = m_.joint_type[b];
      const JointLimits& lim = m_.limits[b];
      const char* type = "floating";
      if (isRevolute(t))
        type = std::isinf(lim.lower) && lim.lower < 0 && std::isinf(lim.upper) && lim.upper > 0
                   ? "continuous"
                   : "revolute";
      else if (isPrismatic(t))
        type = "prismatic";
      std::string parent = body_link_[p];
      Transform origin = m_.placement[b];
      if (attach_[b] >= 0) {
        const FixedChild& f = fixed_[p][attach_[b]];
        parent = f.link;
        origin = f.placement.inverseTimes(origin);
      }
      auto* j = addJoint(robot, joint_name_[b], type, parent, body_link_[b], origin);
      if (t == JointType::FreeFlyer) continue;
      add(j, "axis")->SetAttribute("xyz", num3(m_.axis[b]).c_str());
      const bool bounded = std::string(type) != "continuous";
      if (bounded || std::isfinite(lim.effort) || std::isfinite(lim.velocity)) {
        auto* l = add(j, "limit");
        if (bounded) {
          l->SetAttribute("lower", num(lim.lower).c_str());
          l->SetAttribute("upper", num(lim.upper).c_str());
        }
        if (std::isfinite(lim.effort)) l->SetAttribute("effort", num(lim.effort).c_str());
        if (std::isfinite(lim.velocity)) l->SetAttribute("velocity", num(lim.velocity).c_str());
      }
      if (auto it = mimic.find(m_.joint_names[b]); it != mimic.end()) {
        auto* mm = add(j, "mimic");
        auto e = exported.find(it->second->mimicked);
        mm->SetAttribute("joint",
                         e != exported.end() ? e->second.c_str() : it->second->mimicked.c_str());
        mm->SetAttribute("multiplier", num(it->second->multiplier).c_str());
        mm->SetAttribute("offset", num(it->second->offset).c_str());
      }
      addDrive(j, b);
    }
    for (auto* t : transmissions_) robot->InsertEndChild(t);
    tinyxml2::XMLPrinter printer;
    doc_.Print(&printer);
    return printer.CStr();
  }

  const Model& m_;
  tinyxml2::XMLDocument doc_;
  std::unordered_set<std::string> reserved_, emitted_;
  std::vector<bool> used_;
  std::vector<std::string> body_link_, joint_name_;
  std::vector<std::vector<FixedChild>> fixed_;
  std::vector<int> attach_;
  std::vector<tinyxml2::XMLElement*> transmissions_;
  int base_frame_ = -1;  // fixed child of the parent body a joint hangs from, -1: the body link
};

}  // namespace

std::string toUrdf(const Model& model) {
  return Writer(model).write();
}

void saveUrdf(const Model& model, const std::string& path) {
  const std::string text = toUrdf(model);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error("saveUrdf: cannot open '" + path + "' for writing");
  out << text;
  out.close();
  if (!out) throw Error("saveUrdf: cannot write '" + path + "'");
}

}  // namespace modyn
