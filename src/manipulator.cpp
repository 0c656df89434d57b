#include "modyn/manipulator.hpp"

#include <deque>
#include <unordered_set>

#include "modyn/algorithms/jacobian.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {
// Every component owned by the robot or part of a reachable assembly.
void addExpected(Component* c, std::vector<const Component*>& out) {
  out.push_back(c);
  if (c->kind() == ComponentKind::Assembly)
    for (Component* p : static_cast<Assembly*>(c)->parts()) addExpected(p, out);
}
}  // namespace

void Manipulator::init() {
  if (base_ == nullptr)
    throw ModelError("robot '" + name_ + "' has no base; call connect(robot, base) before init()");
  CompileOptions options = options_;
  options.name = name_;
  for (auto& c : owned_) addExpected(c.get(), options.expected);
  // Parts of assemblies whose parts are in the model must be in it too.
  std::unordered_set<const Assembly*> assemblies;
  std::deque<Component*> todo{base_};
  std::unordered_set<const Component*> seen{base_};
  while (!todo.empty()) {
    Component* c = todo.front();
    todo.pop_front();
    for (Assembly* a = c->assembly(); a != nullptr; a = a->assembly()) assemblies.insert(a);
    for (Connector* k : c->connectors())
      for (Connector* p : k->peers())
        if (seen.insert(&p->owner()).second) todo.push_back(&p->owner());
  }
  for (const Assembly* a : assemblies)
    for (Component* p : a->parts()) options.expected.push_back(p);

  Model m = compile(*base_, options);
  data_.reset();
  model_ = std::move(m);
  data_.emplace(*model_);
}

const Model& Manipulator::model() const {
  if (!model_) throw ModelError("robot '" + name_ + "' is not initialised; call init() first");
  return *model_;
}

Data& Manipulator::data() {
  if (!data_) throw ModelError("robot '" + name_ + "' is not initialised; call init() first");
  return *data_;
}

Component* Manipulator::find(const std::string& name) const {
  for (auto& c : owned_)
    if (c->fullName() == name) return c.get();
  if (base_ == nullptr) return nullptr;
  std::deque<Component*> todo{base_};
  std::unordered_set<const Component*> seen{base_};
  while (!todo.empty()) {
    Component* c = todo.front();
    todo.pop_front();
    if (c->fullName() == name) return c;
    for (Connector* k : c->connectors())
      for (Connector* p : k->peers())
        if (seen.insert(&p->owner()).second) todo.push_back(&p->owner());
  }
  return nullptr;
}

void Manipulator::do_position(const VectorX& q) {
  forwardKinematics(model(), data(), q);
  updateFramePlacements(model(), data());
}
void Manipulator::do_velocity(const VectorX& q, const VectorX& v) {
  forwardKinematics(model(), data(), q, v);
  updateFramePlacements(model(), data());
}
void Manipulator::do_acceleration(const VectorX& q, const VectorX& v, const VectorX& a) {
  forwardKinematics(model(), data(), q, v, a);
  updateFramePlacements(model(), data());
}
const Matrix6X& Manipulator::do_Jacobian(const VectorX& q, const std::string& frame) {
  return computeFrameJacobian(model(), data(), q, model().frameId(frame));
}
const VectorX& Manipulator::do_forcePrime(const VectorX& q, const VectorX& v, const VectorX& a,
                                          const std::string& component, MassParameter k) {
  return jointTorqueComponentDerivative(model(), data(), q, v, a,
                                        model().massComponentId(component), k);
}
const Transform& Manipulator::framePose(const std::string& frame) const {
  const int id = model().frameId(frame);  // throws before init()
  return data_->oMf[static_cast<size_t>(id)];
}

}  // namespace modyn
