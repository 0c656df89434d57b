#include "modyn/model/connector.hpp"

#include <algorithm>

#include "modyn/errors.hpp"
#include "modyn/model/component.hpp"

namespace modyn {

Connector::Connector(Component* owner, std::string name, ConnectorSide side)
    : owner_(owner), name_(std::move(name)), side_(side) {}

Connector::~Connector() {
  // A destroyed component must not leave dangling links in its peers.
  for (Connector* p : peers_) std::erase(p->peers_, this);
}

std::string Connector::fullName() const { return owner_->fullName() + "." + name_; }

Connector& Connector::resolve() {
  Connector* c = this;
  while (c->forward_ != nullptr) c = c->forward_;
  return *c;
}
const Connector& Connector::resolve() const { return const_cast<Connector*>(this)->resolve(); }

namespace {
Connector& resolveOrThrow(Connector& c) {
  if (c.owner().kind() == ComponentKind::Assembly && !c.isForwarded())
    throw ModelError("connect: assembly port '" + c.fullName() +
                     "' stands for no inner connector; call expose() in the assembly first");
  return c.resolve();
}
}  // namespace

void connect(Connector& x, Connector& y) {
  Connector& a = resolveOrThrow(x);
  Connector& b = resolveOrThrow(y);
  if (&a == &b) throw ModelError("connect: '" + x.fullName() + "' cannot be connected to itself");
  if (&a.owner() == &b.owner())
    throw ModelError("connect: '" + x.fullName() + "' and '" + y.fullName() +
                     "' belong to the same component");
  if (a.side() == b.side())
    throw ModelError("connect: '" + x.fullName() + "' and '" + y.fullName() + "' are both " +
                     (a.side() == ConnectorSide::A ? "A" : "B") +
                     " connectors; join a B connector (frame_b, a port) to an A connector (frame_a)");
  if (std::find(a.peers_.begin(), a.peers_.end(), &b) != a.peers_.end())
    throw ModelError("connect: '" + x.fullName() + "' and '" + y.fullName() +
                     "' are already connected");
  // Keep the B side first in the child's list and the child order of the B side
  // as connected: it defines the depth-first joint numbering.
  a.peers_.push_back(&b);
  b.peers_.push_back(&a);
}

void disconnect(Connector& x, Connector& y) {
  Connector& a = x.resolve();
  Connector& b = y.resolve();
  auto it = std::find(a.peers_.begin(), a.peers_.end(), &b);
  if (it == a.peers_.end())
    throw ModelError("disconnect: '" + x.fullName() + "' and '" + y.fullName() +
                     "' are not connected");
  a.peers_.erase(it);
  std::erase(b.peers_, &a);
}

}  // namespace modyn
