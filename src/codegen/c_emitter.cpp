// C99 text from the expression graph (c_emitter.hpp).
#include "codegen/c_emitter.hpp"

#include <charconv>
#include <cmath>

#include "modyn/errors.hpp"

namespace modyn::codegen {

std::string cLiteral(double x) {
  if (!std::isfinite(x))
    throw ArgumentError("codegen: a constant of the model folds to " + std::to_string(x) +
                        " (a division by zero?)");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  if (x >= 0) return s;
  std::string wrapped = "(";  // appended, not "(" + s: GCC 12's false -Wstringop-overflow
  wrapped += s;
  wrapped += ')';
  return wrapped;
}

namespace {

std::string operandText(const ExpressionGraph& g, const std::vector<std::string>& inputs, int id) {
  const ExprNode& n = g.node(id);
  if (n.op == Op::Const) return cLiteral(n.value);
  std::string s;
  if (n.op == Op::Input) {
    s = inputs.at(static_cast<std::size_t>(n.input));
    s += '[';
    s += std::to_string(n.index);
    s += ']';
  } else {
    s = "t";
    s += std::to_string(id);
  }
  return s;
}

}  // namespace

EmittedBody emitCBody(const ExpressionGraph& g, const std::vector<std::string>& inputs,
                      const std::vector<EmittedOutput>& outputs) {
  std::vector<Sym> values;
  values.reserve(outputs.size());
  for (const EmittedOutput& o : outputs) values.push_back(o.value);
  const std::vector<char> needed = g.neededBy(values);
  EmittedBody body;
  std::string& s = body.text;
  for (std::size_t id = 0; id < needed.size(); ++id) {
    const ExprNode& n = g.node(static_cast<int>(id));
    if (needed[id] == 0 || n.op == Op::Const || n.op == Op::Input) continue;
    const std::string a = operandText(g, inputs, n.a);
    const std::string b = n.b >= 0 ? operandText(g, inputs, n.b) : std::string();
    // Built by appending (GCC 12 warns falsely on "literal" + std::string).
    std::string e;
    const auto call = [&](const char* f) {
      e = f;
      e += '(';
      e += a;
      e += ')';
      ++body.transcendentals;
    };
    switch (n.op) {
      case Op::Add:
        e = a + " + " + b;
        break;
      case Op::Sub:
        e = a + " - " + b;
        break;
      case Op::Mul:
        e = a + " * " + b;
        break;
      case Op::Div:
        e = a + " / " + b;
        break;
      case Op::Neg:
        e = "-";
        e += a;
        break;
      case Op::Sin:
        call("sin");
        break;
      case Op::Cos:
        call("cos");
        break;
      case Op::Sqrt:
        call("sqrt");
        break;
      case Op::Acos:
        call("acos");
        break;
      case Op::Atan2:
        e = "atan2(";
        e += a;
        e += ", ";
        e += b;
        e += ')';
        ++body.transcendentals;
        break;
      case Op::Sign:
        e = "(double)((";
        e += a;
        e += " > 0.0) - (";
        e += a;
        e += " < 0.0))";
        break;
      case Op::Const:
      case Op::Input:
        break;
    }
    ++body.operations;
    s += "  const double t";
    s += std::to_string(id);
    s += " = ";
    s += e;
    s += ";\n";
  }
  for (const EmittedOutput& o : outputs) {
    s += "  ";
    s += o.array;
    s += "[";
    s += std::to_string(o.index);
    s += "] = ";
    s += operandText(g, inputs, o.value.id());
    s += ";\n";
  }
  return body;
}

}  // namespace modyn::codegen
