#pragma once
// C99 text of one function from the expression graph: one `const double`
// per operation the outputs need (in graph order, which is an order of
// evaluation), constants written as literals that read back exactly.
#include <string>
#include <vector>

#include "codegen/expression.hpp"

namespace modyn::codegen {

struct EmittedOutput {
  std::string array;  // the output argument
  int index = 0;      // its entry
  Sym value;
};

struct EmittedBody {
  std::string text;  // the statements, indented, ending in the output stores
  std::size_t operations = 0;
  std::size_t transcendentals = 0;
};

// `inputs[k]` names the array of Input nodes with input k.
EmittedBody emitCBody(const ExpressionGraph& graph, const std::vector<std::string>& inputs,
                      const std::vector<EmittedOutput>& outputs);

// A double literal that C reads back as exactly `x` (shortest round trip).
std::string cLiteral(double x);

}  // namespace modyn::codegen
