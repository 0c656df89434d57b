#pragma once
// Connectors are the ports through which components are joined. A component has
// one A connector (towards the base) and any number of B connectors (away from
// it); connect() joins a B connector of one component to the A connector of
// another. Assembly ports forward to a connector of an inner component.
#include <string>
#include <vector>

namespace modyn {

class Component;

enum class ConnectorSide { A, B };

class Connector {
 public:
  Connector(Component* owner, std::string name, ConnectorSide side);
  ~Connector();
  Connector(const Connector&) = delete;
  Connector& operator=(const Connector&) = delete;

  Component& owner() const { return *owner_; }
  const std::string& name() const { return name_; }
  ConnectorSide side() const { return side_; }
  // "component.connector", with the component's full (assembly-qualified) name.
  std::string fullName() const;
  // The primitive connector this one stands for (itself unless an assembly port).
  Connector& resolve();
  const Connector& resolve() const;
  bool isForwarded() const { return forward_ != nullptr; }
  // Connectors joined to this one (of the resolved connector).
  const std::vector<Connector*>& peers() const { return resolve().peers_; }

 private:
  friend void connect(Connector&, Connector&);
  friend void disconnect(Connector&, Connector&);
  friend class Assembly;

  Component* owner_;
  std::string name_;
  ConnectorSide side_;
  Connector* forward_ = nullptr;
  std::vector<Connector*> peers_;
};

// Join a B connector and an A connector (in either argument order).
// Throws ModelError when both are of the same side or already joined.
void connect(Connector& x, Connector& y);
// Undo connect(x, y). Throws ModelError when they are not joined.
void disconnect(Connector& x, Connector& y);

}  // namespace modyn
