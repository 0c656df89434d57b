#pragma once
// An assembly is a component built of components. It exposes ports that stand
// for connectors of its parts, can be instantiated many times and is connected
// like any primitive; init() flattens it. Write one as a class:
//
//   struct Wrist : Assembly {
//     RevoluteJoint r4{Axis::Z, "r4"}; Link l45{...}; RevoluteJoint r5{Axis::Y, "r5"};
//     Wrist(std::string name) : Assembly(std::move(name)) {
//       adopt(r4); adopt(l45); adopt(r5);
//       connect(r4.frame_b, l45.frame_a); connect(l45.frame_b, r5.frame_a);
//       expose(frame_a, r4.frame_a); expose(frame_b, r5.frame_b);
//     }
//   };
#include <memory>

#include "modyn/model/component.hpp"

namespace modyn {

class Assembly : public Component {
 public:
  explicit Assembly(std::string name) : Component(ComponentKind::Assembly, std::move(name)) {}

  Connector frame_a{this, "frame_a", ConnectorSide::A};
  Connector frame_b{this, "frame_b", ConnectorSide::B};

  // Make `component` a part of this assembly (for names and validation).
  Component& adopt(Component& component);
  // Create a part owned by the assembly.
  template <class T, class... Args>
  T& make(Args&&... args) {
    owned_.push_back(std::make_unique<T>(std::forward<Args>(args)...));
    return static_cast<T&>(adopt(*owned_.back()));
  }
  // Let `port` (a connector of this assembly) stand for `inner`.
  void expose(Connector& port, Connector& inner);
  // An additional port; expose() it before use.
  Connector& addPort(const std::string& name, ConnectorSide side);

  const std::vector<Component*>& parts() const { return parts_; }
  std::vector<Connector*> connectors() override;

 private:
  std::vector<Component*> parts_;
  std::vector<std::unique_ptr<Component>> owned_;
  std::vector<std::unique_ptr<Connector>> extra_ports_;
};

}  // namespace modyn
