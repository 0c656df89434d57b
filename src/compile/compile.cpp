#include "modyn/compile/compile.hpp"

#include "phases.hpp"

namespace modyn {

Model compile(Base& base, const CompileOptions& options) {
  Model model;
  model.name = options.name;
  model.gravity = options.gravity;
  model.mimics = options.mimics;
  const std::vector<Component*> components = detail::collectComponents(base, options);
  detail::buildTree(base, components, options, model);
  detail::finalizeModel(model);
  return model;
}

}  // namespace modyn
