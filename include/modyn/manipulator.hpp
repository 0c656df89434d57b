#pragma once
// A robot: owns the compiled Model and its Data, optionally owns components
// (parsers create them here), and offers the classic method names on top of the
// free-function algorithms.
//
//   Base base; RevoluteJoint r1(Axis::Z, "r1"); Link l1(...);
//   connect(base.frame_b, r1.frame_a); connect(r1.frame_b, l1.frame_a);
//   Manipulator robot; connect(robot, base); robot.init();
#include <memory>
#include <optional>

#include "modyn/algorithms/regressor.hpp"
#include "modyn/compile/compile.hpp"
#include "modyn/compile/data.hpp"
#include "modyn/model/assembly.hpp"
#include "modyn/model/bodies.hpp"
#include "modyn/model/joints.hpp"

namespace modyn {

class Manipulator {
 public:
  explicit Manipulator(std::string name = "robot") : name_(std::move(name)) {}
  Manipulator(const Manipulator&) = delete;
  Manipulator& operator=(const Manipulator&) = delete;

  const std::string& name() const { return name_; }
  void setBase(Base& base) { base_ = &base; }
  Base* base() const { return base_; }

  // Create a component owned by the robot (it must end up connected).
  template <class T, class... Args>
  T& add(Args&&... args) {
    owned_.push_back(std::make_unique<T>(std::forward<Args>(args)...));
    return static_cast<T&>(*owned_.back());
  }
  const std::vector<std::unique_ptr<Component>>& ownedComponents() const { return owned_; }
  // Find a component by (full) name among the owned ones and everything
  // reachable from the base; nullptr if none.
  Component* find(const std::string& name) const;

  CompileOptions& options() { return options_; }
  // Compile the description; may be called again after re-configuration.
  void init();
  bool initialized() const { return model_.has_value(); }
  const Model& model() const;
  Data& data();

  // Classic facade (results are in data()).
  void do_position(const VectorX& q);
  void do_velocity(const VectorX& q, const VectorX& v);
  void do_acceleration(const VectorX& q, const VectorX& v, const VectorX& a);
  const Matrix6X& do_Jacobian(const VectorX& q, const std::string& frame);
  // d tau / d (parameter k of the named link, payload or rod as written):
  // jointTorqueComponentDerivative.
  const VectorX& do_forcePrime(const VectorX& q, const VectorX& v, const VectorX& a,
                               const std::string& component, MassParameter k = MassParameter::Mass);
  const Transform& framePose(const std::string& frame) const;

 private:
  std::string name_;
  Base* base_ = nullptr;
  std::vector<std::unique_ptr<Component>> owned_;
  CompileOptions options_;
  std::optional<Model> model_;
  std::optional<Data> data_;
};

inline void connect(Manipulator& robot, Base& base) {
  robot.setBase(base);
}

}  // namespace modyn
