// URDF import, the parse half: tinyxml2 parse and every check that needs only
// the file, with line numbers (urdf_build.cpp makes the components).
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <unordered_map>

#include "modyn/errors.hpp"
#include "urdf_description.hpp"

namespace modyn::urdf {

namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// Deepest link tree accepted. Nothing in modyn walks the tree recursively any
// more (compile() keeps an explicit stack); the bound keeps a hostile file's
// cost in check at twice the deepest chain the tests evaluate (10,000 joints).
constexpr int kMaxTreeDepth = 20000;

// A <transmission> as written; applied to its joint once all joints are read.
struct UrdfTransmission {
  std::string owner;  // for messages: "transmission 'name'" or "<transmission> at line N"
  int line = 0;
  std::string joint;
  int joint_line = 0;
  double reduction = 1.0;
  double rotor_inertia = 0.0;
};

std::string number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw ParseError(source_, line, what);
  }

  void parse(const std::string& xml) {
    XMLDocument doc;
    if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
      fail(std::max(1, doc.ErrorLineNum()), xmlError(doc));
    const XMLElement* robot = doc.RootElement();
    if (robot == nullptr) fail(0, "no XML element found; a URDF file has a <robot> element");
    if (std::string(robot->Name()) != "robot")
      fail(robot->GetLineNum(), std::string("root element is <") + robot->Name() +
                                    ">; a URDF file has a <robot> element");
    if (const char* n = robot->Attribute("name")) robot_name_ = n;
    failIfTooDeep(*robot);

    for (const XMLElement* e = robot->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "link")
        parseLink(*e);
      else if (tag == "joint")
        parseJoint(*e);
      else if (tag == "transmission")
        parseTransmission(*e);
      // Everything else (material, gazebo, ...) is neither kinematics nor dynamics; ignored.
    }
    if (links_.empty())
      fail(robot->GetLineNum(), "<robot> has no <link>; a URDF model has at least one link");
    checkJoints();
    applyTransmissions();
    findTree();
  }

  UrdfDescription take() {
    UrdfDescription d;
    d.source = source_;
    d.robot_name = std::move(robot_name_);
    d.links = std::move(links_);
    d.joints = std::move(joints_);
    d.warnings = std::move(warnings_);
    d.link_index = std::move(link_index_);
    d.joint_index = std::move(joint_index_);
    d.root = root_;
    d.children = std::move(children_);
    return d;
  }

 private:
  // "malformed XML: mismatched element (XMLElement name=link)" from tinyxml2's
  // "Error=XML_ERROR_MISMATCHED_ELEMENT ErrorID=14 (0xe) Line number=2: XMLElement name=link".
  static std::string xmlError(const XMLDocument& doc) {
    std::string what = doc.ErrorName();
    if (what.rfind("XML_ERROR_", 0) == 0) what = what.substr(10);
    for (char& c : what)
      c = c == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::string full = doc.ErrorStr() != nullptr ? doc.ErrorStr() : "";
    const size_t ln = full.find("Line number=");
    const size_t colon = ln == std::string::npos ? ln : full.find(": ", ln);
    if (colon != std::string::npos && colon + 2 < full.size())
      what += " (" + full.substr(colon + 2) + ")";
    return "malformed XML: " + what;
  }

  // --- attributes and numbers ---

  std::string where(const XMLElement& e, const std::string& owner) const {
    std::string s = "<";  // appended, not "<" + ...: GCC 12 -Wrestrict false positive
    s.append(e.Name()).append(">");
    if (!owner.empty()) s.append(" of ").append(owner);
    return s;
  }

  const char* required(const XMLElement& e, const char* attr, const std::string& owner) const {
    const char* v = e.Attribute(attr);
    if (v == nullptr) fail(e.GetLineNum(), where(e, owner) + " has no '" + attr + "' attribute");
    return v;
  }

  int attrLine(const XMLElement& e, const char* attr) const {
    const XMLAttribute* a = attr != nullptr ? e.FindAttribute(attr) : nullptr;
    return a != nullptr ? a->GetLineNum() : e.GetLineNum();
  }

  // Whitespace-separated numbers; `allow_infinite` admits inf/-inf (limits).
  std::vector<double> numbers(const XMLElement& e, const char* attr, const char* text,
                              const std::string& owner, bool allow_infinite = false) const {
    std::vector<double> out;
    const std::string s = text;
    // attr == nullptr: the numbers are the element's text.
    const std::string what = attr != nullptr ? where(e, owner) + " " + attr + "=\"" + s + "\""
                                             : where(e, owner) + " \"" + s + "\"";
    size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
      if (i == s.size()) break;
      size_t j = i;
      while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      const std::string tok = s.substr(i, j - i);
      const char* b = tok.data();
      const char* end = tok.data() + tok.size();
      if (b + 1 < end && *b == '+' && b[1] != '-') ++b;
      double x = 0.0;
      const auto r = std::from_chars(b, end, x);
      if (r.ec == std::errc::result_out_of_range)
        fail(attrLine(e, attr), what + ": '" + tok + "' is out of range");
      if (r.ec != std::errc() || r.ptr != end || std::isnan(x))
        fail(attrLine(e, attr), what + ": '" + tok + "' is not a number");
      if (!allow_infinite && !std::isfinite(x))
        fail(attrLine(e, attr), what + ": '" + tok + "' is not finite");
      out.push_back(x);
      i = j;
    }
    return out;
  }

  std::vector<double> numbersN(const XMLElement& e, const char* attr, size_t n,
                               const std::string& owner) const {
    const char* text = e.Attribute(attr);
    std::vector<double> v = numbers(e, attr, text, owner);
    if (v.size() != n)
      fail(attrLine(e, attr), where(e, owner) + " " + attr + "=\"" + text + "\" has " +
                                  std::to_string(v.size()) + " number" +
                                  (v.size() == 1 ? "" : "s") + "; expected " + std::to_string(n));
    return v;
  }

  Vector3 vector3(const XMLElement& e, const char* attr, const std::string& owner,
                  const Vector3& dflt) const {
    if (e.Attribute(attr) == nullptr) return dflt;
    const std::vector<double> v = numbersN(e, attr, 3, owner);
    return Vector3(v[0], v[1], v[2]);
  }

  double scalar(const XMLElement& e, const char* attr, const std::string& owner,
                bool allow_infinite = false) const {
    const char* text = required(e, attr, owner);
    const std::vector<double> v = numbers(e, attr, text, owner, allow_infinite);
    if (v.size() != 1)
      fail(attrLine(e, attr), where(e, owner) + " " + attr + "=\"" + text + "\" has " +
                                  std::to_string(v.size()) + " numbers; expected one");
    return v[0];
  }
  double scalarOr(const XMLElement& e, const char* attr, const std::string& owner, double dflt,
                  bool allow_infinite = false) const {
    return e.Attribute(attr) == nullptr ? dflt : scalar(e, attr, owner, allow_infinite);
  }

  // The element's text as one finite number (e.g. <mechanicalReduction>50</mechanicalReduction>).
  double textScalar(const XMLElement& e, const std::string& owner) const {
    const char* text = e.GetText();
    const std::vector<double> v = numbers(e, nullptr, text != nullptr ? text : "", owner);
    if (v.size() != 1)
      fail(e.GetLineNum(),
           where(e, owner) + " has " + std::to_string(v.size()) + " numbers; expected one");
    return v[0];
  }
  // An optional attribute that must be a finite number >= 0.
  double nonNegative(const XMLElement& e, const char* attr, const std::string& owner) const {
    const double x = scalarOr(e, attr, owner, 0.0);
    if (x < 0.0)
      fail(attrLine(e, attr),
           where(e, owner) + " " + attr + " is " + number(x) + "; it must be >= 0");
    return x;
  }

  Transform origin(const XMLElement* parent, const std::string& owner) const {
    const XMLElement* o = parent->FirstChildElement("origin");
    if (o == nullptr) return Transform::Identity();
    return Transform::FromXyzRpy(vector3(*o, "xyz", owner, Vector3::Zero()),
                                 vector3(*o, "rpy", owner, Vector3::Zero()));
  }

  const XMLElement& child(const XMLElement& e, const char* tag, const std::string& owner) const {
    const XMLElement* c = e.FirstChildElement(tag);
    if (c == nullptr) fail(e.GetLineNum(), owner + " has no <" + tag + "> element");
    return *c;
  }

  // --- elements ---

  void parseLink(const XMLElement& e) {
    UrdfLink l;
    l.line = e.GetLineNum();
    const char* name = e.Attribute("name");
    if (name == nullptr || *name == '\0') fail(l.line, "<link> has no 'name' attribute");
    l.name = name;
    const std::string owner = "link '" + l.name + "'";
    if (auto it = link_index_.find(l.name); it != link_index_.end())
      fail(l.line, owner + " is defined twice (first at line " +
                       std::to_string(links_[it->second].line) + ")");
    if (const XMLElement* in = e.FirstChildElement("inertial")) {
      const XMLElement& m = child(*in, "mass", "<inertial> of " + owner);
      l.mass.mass = scalar(m, "value", owner);
      if (l.mass.mass < 0.0)
        fail(attrLine(m, "value"), "<mass> of " + owner + " is " +
                                       std::string(m.Attribute("value")) +
                                       " kg; a mass must be >= 0");
      const XMLElement& i = child(*in, "inertia", "<inertial> of " + owner);
      const double ixx = scalar(i, "ixx", owner), ixy = scalar(i, "ixy", owner),
                   ixz = scalar(i, "ixz", owner);
      const double iyy = scalar(i, "iyy", owner), iyz = scalar(i, "iyz", owner),
                   izz = scalar(i, "izz", owner);
      // The tensor is given in the inertial frame (rotated by rpy); express it in link axes.
      const Transform T = origin(in, owner);
      l.mass.com = T.p;
      l.mass.inertia = T.R * Inertia::Tensor(ixx, ixy, ixz, iyy, iyz, izz) * T.R.transpose();
    }
    link_index_[l.name] = links_.size();
    links_.push_back(std::move(l));
  }

  void parseJoint(const XMLElement& e) {
    UrdfJoint j;
    j.line = e.GetLineNum();
    const char* name = e.Attribute("name");
    if (name == nullptr || *name == '\0') fail(j.line, "<joint> has no 'name' attribute");
    j.name = name;
    const std::string owner = "joint '" + j.name + "'";
    if (auto it = joint_index_.find(j.name); it != joint_index_.end())
      fail(j.line, owner + " is defined twice (first at line " +
                       std::to_string(joints_[it->second].line) + ")");
    const char* type = e.Attribute("type");
    if (type == nullptr) fail(j.line, owner + " has no 'type' attribute");
    const std::string t = type;
    if (t == "revolute")
      j.type = UrdfJointType::Revolute;
    else if (t == "continuous")
      j.type = UrdfJointType::Continuous;
    else if (t == "prismatic")
      j.type = UrdfJointType::Prismatic;
    else if (t == "fixed")
      j.type = UrdfJointType::Fixed;
    else if (t == "floating")
      j.type = UrdfJointType::Floating;
    else if (t == "planar")
      fail(attrLine(e, "type"),
           owner +
               ": planar joints are not supported by modyn (use two prismatic and one "
               "revolute joint with massless links in between)");
    else
      fail(attrLine(e, "type"),
           owner + " has unknown type '" + t +
               "' (expected revolute, continuous, prismatic, fixed or floating)");

    j.parent = required(child(e, "parent", owner), "link", owner);
    j.child = required(child(e, "child", owner), "link", owner);
    j.origin = origin(&e, owner);
    if (const XMLElement* a = e.FirstChildElement("axis")) {
      j.axis = vector3(*a, "xyz", owner, Vector3::UnitX());
      if (j.type != UrdfJointType::Fixed && j.type != UrdfJointType::Floating &&
          !(j.axis.norm() > 1e-9))
        fail(attrLine(*a, "xyz"),
             "<axis> of " + owner + " has zero length; give a non-zero direction");
    }
    const XMLElement* lim = e.FirstChildElement("limit");
    if (j.type == UrdfJointType::Revolute || j.type == UrdfJointType::Prismatic) {
      if (lim == nullptr)
        fail(j.line, owner + " (" + t + ") has no <limit>; give lower and upper" +
                         (j.type == UrdfJointType::Revolute ? " (or make it continuous)" : ""));
      // URDF: lower and upper default to 0.
      j.limits.lower = scalarOr(*lim, "lower", owner, 0.0, true);
      j.limits.upper = scalarOr(*lim, "upper", owner, 0.0, true);
      if (j.limits.lower > j.limits.upper)
        fail(lim->GetLineNum(), "<limit> of " + owner + ": lower " + number(j.limits.lower) +
                                    " is above upper " + number(j.limits.upper));
    }
    if (lim != nullptr &&
        (j.type == UrdfJointType::Revolute || j.type == UrdfJointType::Prismatic ||
         j.type == UrdfJointType::Continuous)) {
      j.limits.effort = scalarOr(*lim, "effort", owner, j.limits.effort, true);
      j.limits.velocity = scalarOr(*lim, "velocity", owner, j.limits.velocity, true);
      if (j.limits.effort < 0.0 || j.limits.velocity < 0.0)
        fail(lim->GetLineNum(), "<limit> of " + owner + ": effort and velocity must be >= 0");
    }
    // Joint-side friction (URDF <dynamics>) and modyn's joint spring extension;
    // both mean nothing on fixed and floating joints.
    if (isMoving(j.type)) {
      if (const XMLElement* d = e.FirstChildElement("dynamics")) {
        j.gear.viscous = nonNegative(*d, "damping", owner);
        j.gear.coulomb = nonNegative(*d, "friction", owner);
      }
      if (const XMLElement* sp = e.FirstChildElement("modyn:spring")) {
        j.spring.stiffness = nonNegative(*sp, "stiffness", owner);
        j.spring.rest = scalarOr(*sp, "rest", owner, 0.0);
      }
    }
    if (const XMLElement* m = e.FirstChildElement("mimic")) {
      j.has_mimic = true;
      j.mimic.line = m->GetLineNum();
      j.mimic.joint = required(*m, "joint", owner);
      j.mimic.multiplier = scalarOr(*m, "multiplier", owner, 1.0);
      j.mimic.offset = scalarOr(*m, "offset", owner, 0.0);
    }
    joint_index_[j.name] = joints_.size();
    joints_.push_back(std::move(j));
  }

  // <transmission name>: <type> (element, or an attribute in the old format),
  // <joint name>, <actuator name> with <mechanicalReduction> (also directly
  // under <transmission> in the old format) and modyn's <modyn:rotorInertia>.
  // A simple transmission (one joint, one actuator) is a Gear on its joint;
  // others (differentials, four-bar transmissions) are recorded as warnings.
  void parseTransmission(const XMLElement& e) {
    UrdfTransmission t;
    t.line = e.GetLineNum();
    const char* name = e.Attribute("name");
    t.owner = name != nullptr && *name != '\0' ? "transmission '" + std::string(name) + "'"
                                               : "<transmission> at line " + std::to_string(t.line);
    const std::string& owner = t.owner;
    std::string type;
    if (const XMLElement* ty = e.FirstChildElement("type");
        ty != nullptr && ty->GetText() != nullptr)
      type = ty->GetText();
    else if (const char* a = e.Attribute("type"))
      type = a;
    int njoints = 0, nactuators = 0;
    const XMLElement* actuator = nullptr;
    for (const XMLElement* c = e.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      if (tag == "joint") {
        ++njoints;
        t.joint = required(*c, "name", owner);
        t.joint_line = c->GetLineNum();
      } else if (tag == "actuator") {
        ++nactuators;
        actuator = c;
      }
    }
    const bool simple = type.empty() || type.find("SimpleTransmission") != std::string::npos;
    if (!simple || njoints != 1 || nactuators > 1) {
      warnings_.push_back(
          source_ + ":" + std::to_string(t.line) + ": " + owner + " (" +
          (type.empty() ? "no type" : type) + ", " + std::to_string(njoints) + " joint" +
          (njoints == 1 ? "" : "s") + ", " + std::to_string(nactuators) + " actuator" +
          (nactuators == 1 ? "" : "s") +
          ") is not a simple transmission; modyn ignores it (no gear on its joints)");
      return;
    }
    const XMLElement* red =
        actuator != nullptr ? actuator->FirstChildElement("mechanicalReduction") : nullptr;
    if (red == nullptr) red = e.FirstChildElement("mechanicalReduction");
    if (red != nullptr) {
      t.reduction = textScalar(*red, owner);
      if (t.reduction == 0.0)
        fail(red->GetLineNum(),
             "<mechanicalReduction> of " + owner + " is 0; a gear ratio must be non-zero");
    }
    if (const XMLElement* ri =
            actuator != nullptr ? actuator->FirstChildElement("modyn:rotorInertia") : nullptr) {
      t.rotor_inertia = textScalar(*ri, owner);
      if (t.rotor_inertia < 0.0)
        fail(ri->GetLineNum(), "<modyn:rotorInertia> of " + owner + " is " +
                                   number(t.rotor_inertia) + "; it must be >= 0");
    }
    transmissions_.push_back(std::move(t));
  }

  void applyTransmissions() {
    for (const UrdfTransmission& t : transmissions_) {
      const std::string& owner = t.owner;
      auto it = joint_index_.find(t.joint);
      if (it == joint_index_.end())
        fail(t.joint_line, owner + " names joint '" + t.joint + "', which is not defined");
      UrdfJoint& j = joints_[it->second];
      if (!isMoving(j.type))
        fail(t.joint_line,
             owner + " drives joint '" + j.name + "' (" + typeName(j.type) +
                 "); a transmission drives a revolute, continuous or prismatic joint");
      if (j.transmission_line != 0)
        fail(t.line, owner + " drives joint '" + j.name + "', which the transmission at line " +
                         std::to_string(j.transmission_line) + " already drives");
      j.transmission_line = t.line;
      j.gear.ratio = t.reduction;
      j.gear.rotor_inertia = t.rotor_inertia;
    }
  }

  void checkJoints() {
    for (const UrdfJoint& j : joints_) {
      const std::string owner = "joint '" + j.name + "'";
      if (!link_index_.contains(j.parent))
        fail(j.line, owner + ": parent link '" + j.parent + "' is not defined");
      if (!link_index_.contains(j.child))
        fail(j.line, owner + ": child link '" + j.child + "' is not defined");
      if (j.parent == j.child)
        fail(j.line, owner + " has link '" + j.child + "' as both parent and child");
      if (auto it = link_index_.find(j.name); it != link_index_.end())
        fail(j.line, owner + " has the name of the link defined at line " +
                         std::to_string(links_[it->second].line) +
                         "; modyn names a frame after every link and joint, so they must differ");
      if (j.has_mimic) {
        auto it = joint_index_.find(j.mimic.joint);
        if (it == joint_index_.end())
          fail(j.mimic.line, "<mimic> of " + owner + " names joint '" + j.mimic.joint +
                                 "', which is not defined");
        const UrdfJoint& m = joints_[it->second];
        if (!isMoving(j.type) || !isMoving(m.type))
          fail(j.mimic.line, "<mimic> of " + owner + " (" + typeName(j.type) + ") mimics '" +
                                 m.name + "' (" + typeName(m.type) +
                                 "); both must be revolute, continuous or prismatic");
        if (m.name == j.name) fail(j.mimic.line, "<mimic> of " + owner + " names the joint itself");
      }
    }
  }

  // A first look at the tree, from the joints' <parent> and <child> names only:
  // a tree deeper than kMaxTreeDepth fails before its elements are read (for
  // 100000 joints that saves most of the time). Anything else wrong with the
  // structure is left to the full reading, which reports it at its line.
  void failIfTooDeep(const XMLElement& robot) const {
    struct Edge {
      const XMLElement* joint;
      std::string child;
    };
    std::unordered_map<std::string, std::vector<Edge>> below;  // parent link -> joints
    std::unordered_map<std::string, int> parents;              // link -> parent joints
    int njoints = 0;
    for (const XMLElement* e = robot.FirstChildElement("joint"); e != nullptr;
         e = e->NextSiblingElement("joint")) {
      const XMLElement* p = e->FirstChildElement("parent");
      const XMLElement* c = e->FirstChildElement("child");
      const char* pl = p != nullptr ? p->Attribute("link") : nullptr;
      const char* cl = c != nullptr ? c->Attribute("link") : nullptr;
      if (pl == nullptr || cl == nullptr) return;  // reported by the full reading
      below[pl].push_back(Edge{e, cl});
      ++parents[cl];
      ++njoints;
    }
    if (njoints <= kMaxTreeDepth) return;
    // Depth-first from every link that is no joint's child, in file order of
    // the joints; `seen` stops at links reached twice (a link with two parents).
    std::unordered_map<std::string, int> seen;
    for (const auto& [root, edges] : below) {
      if (parents.contains(root)) continue;
      std::vector<std::pair<const std::string*, int>> todo{{&root, 0}};
      while (!todo.empty()) {
        const auto [link, depth] = todo.back();
        todo.pop_back();
        auto it = below.find(*link);
        if (it == below.end()) continue;
        for (const Edge& j : it->second) {
          if (!seen.emplace(j.child, depth + 1).second) continue;
          if (depth + 1 > kMaxTreeDepth) {
            const char* name = j.joint->Attribute("name");
            fail(j.joint->GetLineNum(), "the link tree is deeper than " +
                                            std::to_string(kMaxTreeDepth) + " joints at joint '" +
                                            (name != nullptr ? name : "") + "'");
          }
          todo.emplace_back(&j.child, depth + 1);
        }
      }
    }
  }

  // Root link, parent joint per link, children sorted by joint name; cycles.
  void findTree() {
    std::vector<int> parent_joint(links_.size(), -1);
    children_.assign(links_.size(), {});
    for (size_t ji = 0; ji < joints_.size(); ++ji) {
      const UrdfJoint& j = joints_[ji];
      const size_t c = link_index_.at(j.child);
      if (parent_joint[c] >= 0) {
        const UrdfJoint& first = joints_[parent_joint[c]];
        fail(j.line, "link '" + j.child + "' is the child of joint '" + first.name + "' (line " +
                         std::to_string(first.line) + ") and of joint '" + j.name +
                         "'; a link has at most one parent joint (URDF describes trees)");
      }
      parent_joint[c] = static_cast<int>(ji);
      children_[link_index_.at(j.parent)].push_back(static_cast<int>(ji));
    }
    for (auto& ch : children_)
      std::sort(ch.begin(), ch.end(),
                [&](int a, int b) { return joints_[a].name < joints_[b].name; });

    std::vector<size_t> roots;
    for (size_t i = 0; i < links_.size(); ++i)
      if (parent_joint[i] < 0) roots.push_back(i);
    if (roots.size() > 1) {
      std::string list;
      for (size_t k = 0; k < roots.size() && k < 8; ++k)
        list += (k ? ", '" : "'") + links_[roots[k]].name + "' (line " +
                std::to_string(links_[roots[k]].line) + ")";
      if (roots.size() > 8) list += ", ...";
      fail(links_[roots[1]].line,
           std::to_string(roots.size()) + " links are not the child of any joint: " + list +
               "; a URDF tree has exactly one root link (connect the others with joints)");
    }
    // Walk from the root (iteratively); links not reached lie on cycles.
    std::vector<int> depth(links_.size(), -1);
    if (!roots.empty()) {
      root_ = roots[0];
      std::vector<size_t> todo{root_};
      depth[root_] = 0;
      while (!todo.empty()) {
        const size_t l = todo.back();
        todo.pop_back();
        for (int ji : children_[l]) {
          const size_t c = link_index_.at(joints_[ji].child);
          depth[c] = depth[l] + 1;
          if (depth[c] > kMaxTreeDepth)
            fail(joints_[ji].line, "the link tree is deeper than " + std::to_string(kMaxTreeDepth) +
                                       " joints at joint '" + joints_[ji].name + "'");
          todo.push_back(c);
        }
      }
    }
    for (size_t i = 0; i < links_.size(); ++i) {
      if (depth[i] >= 0) continue;
      // Follow parents until a link repeats: that is the cycle.
      std::vector<size_t> chain;
      std::unordered_map<size_t, size_t> pos;
      size_t l = i;
      while (pos.find(l) == pos.end()) {
        pos[l] = chain.size();
        chain.push_back(l);
        l = link_index_.at(joints_[parent_joint[l]].parent);
      }
      // The cycle's joints from parent to child, starting at the first in the file.
      std::vector<const UrdfJoint*> loop;
      for (size_t k = chain.size(); k-- > pos[l];) loop.push_back(&joints_[parent_joint[chain[k]]]);
      std::rotate(loop.begin(),
                  std::min_element(loop.begin(), loop.end(),
                                   [](auto* a, auto* b) { return a->line < b->line; }),
                  loop.end());
      std::string cycle;
      const int line = loop.front()->line;
      for (const UrdfJoint* j : loop) cycle += (cycle.empty() ? "'" : "', '") + j->name;
      fail(line, "joints " + cycle + "' form a cycle" +
                     (roots.empty() ? " and no link is the root (every link is some joint's child)"
                                    : "") +
                     "; URDF describes trees");
    }
  }

  std::string source_;
  std::string robot_name_;
  std::vector<UrdfLink> links_;
  std::vector<UrdfJoint> joints_;
  std::vector<UrdfTransmission> transmissions_;
  std::vector<std::string> warnings_;
  std::unordered_map<std::string, size_t> link_index_;
  std::unordered_map<std::string, size_t> joint_index_;
  std::vector<std::vector<int>> children_;
  size_t root_ = 0;
};

}  // namespace

const char* typeName(UrdfJointType t) {
  switch (t) {
    case UrdfJointType::Revolute:
      return "revolute";
    case UrdfJointType::Continuous:
      return "continuous";
    case UrdfJointType::Prismatic:
      return "prismatic";
    case UrdfJointType::Fixed:
      return "fixed";
    case UrdfJointType::Floating:
      return "floating";
  }
  return "?";
}

int UrdfDescription::lineOf(const std::string& name) const {
  if (auto it = link_index.find(name); it != link_index.end()) return links[it->second].line;
  if (auto it = joint_index.find(name); it != joint_index.end()) return joints[it->second].line;
  return 0;
}

UrdfDescription parseUrdf(const std::string& xml, const std::string& source) {
  Parser p(source);
  p.parse(xml);
  return p.take();
}

}  // namespace modyn::urdf
