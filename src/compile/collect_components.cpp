#include <algorithm>
#include <deque>
#include <unordered_set>

#include "modyn/errors.hpp"
#include "phases.hpp"

namespace modyn::detail {

namespace {
std::string joinNames(const std::vector<Connector*>& cs) {
  std::string s;
  for (const Connector* c : cs) s += (s.empty() ? "'" : ", '") + c->fullName() + "'";
  return s;
}
}  // namespace

std::vector<Component*> collectComponents(Base& base, const CompileOptions& options) {
  std::vector<Component*> order{&base};
  std::unordered_set<const Component*> seen{&base};
  std::deque<Component*> todo{&base};
  while (!todo.empty()) {
    Component* c = todo.front();
    todo.pop_front();
    for (Connector* k : c->connectors()) {
      for (Connector* peer : k->peers()) {
        Component* o = &peer->owner();
        if (seen.insert(o).second) {
          order.push_back(o);
          todo.push_back(o);
        }
      }
    }
  }

  // Checked in passes, so that the root cause is reported: a second base, then
  // a loose A connector (a branch hanging by its B side), then double parents.
  for (Component* c : order)
    if (c != &base && c->kind() == ComponentKind::Base)
      throw ModelError(c->describe() + " is connected to the robot of " + base.describe() +
                           "; a robot has exactly one base",
                       *c);
  for (Component* c : order)
    for (Connector* k : c->connectors())
      if (k->side() == ConnectorSide::A && k->peers().empty())
        throw ModelError(
            c->describe() + ": " + k->name() +
                " is not connected; every component but the base needs its A connector "
                "joined to a B connector (frame_b or a port) of another component",
            *c);
  for (Component* c : order)
    for (Connector* k : c->connectors())
      if (k->side() == ConnectorSide::A && k->peers().size() > 1)
        throw ModelError(c->describe() + ": " + k->name() + " is connected to " +
                             std::to_string(k->peers().size()) + " parents (" +
                             joinNames(k->peers()) +
                             "); an A connector takes exactly one (close loops with a "
                             "ConnectingRod or a CutJoint)",
                         *c);

  for (const Component* e : options.expected) {
    if (e->kind() == ComponentKind::Assembly || seen.contains(e)) continue;
    throw ModelError(e->describe() + " is not connected to " + base.describe() +
                         "; connect it or remove it from the model",
                     *e);
  }
  return order;
}

}  // namespace modyn::detail
