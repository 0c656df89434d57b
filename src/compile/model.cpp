#include "modyn/compile/model.hpp"

#include "modyn/errors.hpp"

namespace modyn {

const char* toString(ConstraintKind k) {
  switch (k) {
    case ConstraintKind::Distance:
      return "connecting rod";
    case ConstraintKind::Spherical:
      return "spherical cut joint";
    case ConstraintKind::Rigid:
      return "rigid cut joint";
    case ConstraintKind::Revolute:
      return "revolute cut joint";
    case ConstraintKind::Universal:
      return "universal cut joint";
  }
  return "loop element";
}

const char* toString(FrameKind k) {
  switch (k) {
    case FrameKind::Base:
      return "base";
    case FrameKind::Joint:
      return "joint";
    case FrameKind::Link:
      return "link";
    case FrameKind::Body:
      return "body";
    case FrameKind::Port:
      return "port";
    case FrameKind::Other:
      return "frame";
  }
  return "?";
}

namespace {
template <class Names>
std::string listSome(const Names& names, size_t max = 12) {
  std::string s;
  size_t n = 0;
  for (const auto& nm : names) {
    if (nm.empty()) continue;
    if (n == max) return s + ", ...";
    s += (n++ == 0 ? "" : ", ") + nm;
  }
  return s;
}
}  // namespace

bool Model::hasFrame(const std::string& name) const {
  for (const Frame& f : frames)
    if (f.name == name) return true;
  return false;
}

int Model::frameId(const std::string& name) const {
  for (size_t i = 0; i < frames.size(); ++i)
    if (frames[i].name == name) return static_cast<int>(i);
  std::vector<std::string> names;
  for (const Frame& f : frames) names.push_back(f.name);
  throw ArgumentError("model '" + this->name + "' has no frame '" + name +
                      "' (frames: " + listSome(names, 40) + ")");
}

int Model::jointId(const std::string& name) const {
  for (int i = 1; i < nbodies; ++i)
    if (joint_names[i] == name) return i;
  throw ArgumentError("model '" + this->name + "' has no joint '" + name +
                      "' (joints: " + listSome(joint_names, 40) + ")");
}

std::vector<std::string> Model::jointNamesInOrder() const {
  std::vector<std::string> names;
  for (int i = 1; i < nbodies; ++i)
    if (!isCoupled(i)) names.push_back(joint_names[i]);
  return names;
}

int Model::componentParameterId(const std::string& name) const {
  for (size_t i = 0; i < component_parameter_names.size(); ++i)
    if (component_parameter_names[i] == name) return static_cast<int>(i);
  throw ArgumentError("model '" + this->name + "' has no kinematic parameter '" + name +
                      "' (parameters: " + listSome(component_parameter_names, 40) + ")");
}

int Model::componentId(const std::string& component) const {
  for (size_t i = 0; i < component_parameters.size(); ++i)
    if (component_parameters[i].component == component) return static_cast<int>(i);
  std::vector<std::string> names;
  for (const ComponentParameter& p : component_parameters) names.push_back(p.component);
  throw ArgumentError("model '" + this->name + "' has no named component '" + component +
                      "' with kinematic parameters (components: " + listSome(names, 40) + ")");
}

int Model::massComponentId(const std::string& component) const {
  for (size_t i = 0; i < mass_components.size(); ++i)
    if (mass_components[i].component == component) return static_cast<int>(i);
  std::vector<std::string> names;
  for (const MassComponent& c : mass_components) names.push_back(c.component);
  throw ArgumentError("model '" + this->name + "' has no named link or body '" + component +
                      "' (links and bodies: " + listSome(names, 40) + ")");
}

double Model::totalMass() const {
  double m = 0.0;
  for (const Inertia& I : inertia) m += I.mass;
  return m;
}

double Model::movingMass() const {
  double m = 0.0;
  for (size_t i = 1; i < inertia.size(); ++i) m += inertia[i].mass;
  return m;
}

}  // namespace modyn
