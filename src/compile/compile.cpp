#include "modyn/compile/compile.hpp"

#include <atomic>

#include "phases.hpp"

namespace modyn {

Model compile(Base& base, const CompileOptions& options) {
  static std::atomic<std::uint64_t> last_id{0};
  Model model;
  model.id = ++last_id;
  model.name = options.name;
  model.gravity = options.gravity;
  model.mimics = options.mimics;
  model.warnings = options.source_warnings;
  const std::vector<Component*> components = detail::collectComponents(base, options);
  detail::TreeExtras extras;
  detail::buildTree(base, components, options, model, extras);
  detail::addNamedCouplings(model, options.mimics, extras.couplings);
  if (!options.couple_mimics) extras.couplings.clear();  // recorded in model.mimics only
  model.nbodies = static_cast<int>(model.parent.size());
  std::vector<detail::PendingLoop> loops;
  std::vector<detail::PendingGroup> groups;
  detail::analyzeLoops(model, extras.rods, extras.dependent, options.closure_method, loops, groups);
  detail::finalizeModel(model, extras.couplings, extras.dependent);
  detail::setUpLoops(model, extras.rods, loops, groups, extras.assembly);
  return model;
}

}  // namespace modyn
