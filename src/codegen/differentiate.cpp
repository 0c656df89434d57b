// Forward-mode differentiation on the expression graph (differentiate.hpp).
#include "codegen/differentiate.hpp"

#include <unordered_map>

namespace modyn::codegen {

std::vector<Sym> derivative(ExpressionGraph& g, const std::vector<Sym>& outputs, const Sym& x,
                            const std::vector<Sym>& held) {
  return directionalDerivative(g, outputs, {{x, Sym(1.0)}}, held);
}

std::vector<Sym> directionalDerivative(ExpressionGraph& g, const std::vector<Sym>& outputs,
                                       const std::vector<Seed>& seeds,
                                       const std::vector<Sym>& held) {
  std::unordered_map<int, Sym> seed;
  for (const Seed& s : seeds) seed[s.input.id()] = s.value;
  // Only what the outputs depend on.
  const std::vector<char> needed = g.neededBy(outputs);
  const std::size_t n = needed.size();
  std::vector<char> constant(n, 0);
  for (const Sym& h : held)
    if (static_cast<std::size_t>(h.id()) < n) constant[static_cast<std::size_t>(h.id())] = 1;
  std::vector<Sym> d(n);  // zero by default
  for (std::size_t id = 0; id < n; ++id) {
    if (needed[id] == 0 || constant[id] != 0) continue;
    const ExprNode e = g.node(static_cast<int>(id));  // a copy: the graph grows below
    const Sym a = Sym::fromId(e.a), b = Sym::fromId(e.b);
    const Sym da = e.a >= 0 ? d[static_cast<std::size_t>(e.a)] : Sym();
    const Sym db = e.b >= 0 ? d[static_cast<std::size_t>(e.b)] : Sym();
    const Sym y = Sym::fromId(static_cast<int>(id));
    switch (e.op) {
      case Op::Const:
      case Op::Sign:  // piecewise constant
        break;
      case Op::Input:
        if (const auto it = seed.find(static_cast<int>(id)); it != seed.end()) d[id] = it->second;
        break;
      case Op::Add:
        d[id] = da + db;
        break;
      case Op::Sub:
        d[id] = da - db;
        break;
      case Op::Mul:
        d[id] = da * b + a * db;
        break;
      case Op::Div:  // (a / b)' = (a' - y b') / b
        d[id] = (da - y * db) / b;
        break;
      case Op::Neg:
        d[id] = -da;
        break;
      case Op::Sin:
        d[id] = cos(a) * da;
        break;
      case Op::Cos:
        d[id] = -(sin(a) * da);
        break;
      case Op::Sqrt:  // (sqrt a)' = a' / (2 y)
        d[id] = da / (Sym(2.0) * y);
        break;
      case Op::Acos:  // -a' / sqrt(1 - a^2)
        d[id] = -(da / sqrt(Sym(1.0) - a * a));
        break;
      case Op::Atan2:  // atan2(a, b)' = (b a' - a b') / (a^2 + b^2)
        d[id] = (b * da - a * db) / (a * a + b * b);
        break;
    }
  }
  std::vector<Sym> out;
  out.reserve(outputs.size());
  for (const Sym& o : outputs) out.push_back(d[static_cast<std::size_t>(o.id())]);
  return out;
}

}  // namespace modyn::codegen
