#include "modyn/compile/compile.hpp"

#include "phases.hpp"

namespace modyn {

Model compile(Base& base, const CompileOptions& options) {
  Model model;
  model.name = options.name;
  model.gravity = options.gravity;
  model.mimics = options.mimics;
  const std::vector<Component*> components = detail::collectComponents(base, options);
  std::vector<detail::PendingCoupling> couplings;
  detail::buildTree(base, components, options, model, couplings);
  detail::addNamedCouplings(model, options.mimics, couplings);
  if (!options.couple_mimics) couplings.clear();  // recorded in model.mimics only
  detail::finalizeModel(model, couplings);
  return model;
}

}  // namespace modyn
