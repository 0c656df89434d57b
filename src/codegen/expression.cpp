// The symbolic scalar of the code generator (expression.hpp).
#include "codegen/expression.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "modyn/errors.hpp"

namespace modyn::codegen {

namespace {

thread_local ExpressionGraph* g_current_graph = nullptr;

// The key of a node for hash-consing: its op, operands and value, as bytes.
std::string exprKey(const ExprNode& n) {
  std::string k(1 + 4 * sizeof(int) + sizeof(double), '\0');
  k[0] = static_cast<char>(n.op);
  std::size_t at = 1;
  for (const int x : {n.a, n.b, n.input, n.index}) {
    std::memcpy(&k[at], &x, sizeof(int));
    at += sizeof(int);
  }
  const double v = n.value == 0.0 ? 0.0 : n.value;  // -0 and +0 are one constant
  std::memcpy(&k[at], &v, sizeof(double));
  return k;
}

bool commutes(Op op) {
  return op == Op::Add || op == Op::Mul;
}

}  // namespace

ExpressionGraph& currentGraph() {
  if (g_current_graph == nullptr)
    throw Error("codegen: a symbolic value was used outside of a GraphScope");
  return *g_current_graph;
}

GraphScope::GraphScope(ExpressionGraph& graph) : previous_(g_current_graph) {
  g_current_graph = &graph;
}
GraphScope::~GraphScope() {
  g_current_graph = previous_;
}

ExpressionGraph::ExpressionGraph() {
  ExprNode zero;
  add(zero);  // node 0 is the constant 0: a default Sym
}

int ExpressionGraph::add(const ExprNode& n) {
  const std::string key = exprKey(n);
  const auto found = index_.find(key);
  if (found != index_.end()) return found->second;
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  index_.emplace(key, id);
  return id;
}

std::vector<char> ExpressionGraph::neededBy(const std::vector<Sym>& outputs) const {
  int last = 0;
  for (const Sym& o : outputs) last = std::max(last, o.id());
  std::vector<char> needed(static_cast<std::size_t>(last) + 1, 0);
  for (const Sym& o : outputs) needed[static_cast<std::size_t>(o.id())] = 1;
  // Operands have smaller ids than the nodes that use them.
  for (std::size_t id = needed.size(); id-- > 0;) {
    if (needed[id] == 0) continue;
    const ExprNode& e = nodes_[id];
    if (e.a >= 0) needed[static_cast<std::size_t>(e.a)] = 1;
    if (e.b >= 0) needed[static_cast<std::size_t>(e.b)] = 1;
  }
  return needed;
}

Sym ExpressionGraph::input(int input, int index) {
  ExprNode n;
  n.op = Op::Input;
  n.input = input;
  n.index = index;
  return Sym::fromId(add(n));
}

Sym ExpressionGraph::constant(double c) {
  ExprNode n;
  n.value = c;
  return Sym::fromId(add(n));
}

Sym ExpressionGraph::unary(Op op, const Sym& x) {
  if (x.isConst()) {
    const double c = x.constValue();
    switch (op) {
      case Op::Neg:
        return constant(-c);
      case Op::Sin:
        return constant(std::sin(c));
      case Op::Cos:
        return constant(std::cos(c));
      case Op::Sqrt:
        return constant(std::sqrt(c));
      case Op::Sign:
        return constant(c > 0 ? 1.0 : (c < 0 ? -1.0 : 0.0));
      case Op::Acos:
        return constant(std::acos(c));
      case Op::Const:
      case Op::Input:
      case Op::Add:
      case Op::Sub:
      case Op::Mul:
      case Op::Div:
      case Op::Atan2:
        break;
    }
  }
  if (op == Op::Neg && node(x.id()).op == Op::Neg) return Sym::fromId(node(x.id()).a);
  ExprNode n;
  n.op = op;
  n.a = x.id();
  return Sym::fromId(add(n));
}

Sym ExpressionGraph::binary(Op op, const Sym& x, const Sym& y) {
  // Two constants fold; then the identities that make a model's zeros and
  // ones free. (x * 0 = 0 holds for the finite values the generated functions
  // are defined on.)
  const bool fold = x.isConst() && y.isConst();
  const double a = fold ? x.constValue() : 0.0, b = fold ? y.constValue() : 0.0;
  switch (op) {
    case Op::Add:
      if (fold) return constant(a + b);
      if (x.isConst(0.0)) return y;
      if (y.isConst(0.0)) return x;
      if (node(y.id()).op == Op::Neg) return binary(Op::Sub, x, Sym::fromId(node(y.id()).a));
      if (node(x.id()).op == Op::Neg) return binary(Op::Sub, y, Sym::fromId(node(x.id()).a));
      break;
    case Op::Sub:
      if (fold) return constant(a - b);
      if (y.isConst(0.0)) return x;
      if (x.isConst(0.0)) return unary(Op::Neg, y);
      if (x.id() == y.id()) return constant(0.0);
      if (node(y.id()).op == Op::Neg) return binary(Op::Add, x, Sym::fromId(node(y.id()).a));
      break;
    case Op::Mul:
      if (fold) return constant(a * b);
      if (x.isConst(0.0) || y.isConst(0.0)) return constant(0.0);
      if (x.isConst(1.0)) return y;
      if (y.isConst(1.0)) return x;
      if (x.isConst(-1.0)) return unary(Op::Neg, y);
      if (y.isConst(-1.0)) return unary(Op::Neg, x);
      if (node(x.id()).op == Op::Neg)
        return unary(Op::Neg, binary(Op::Mul, Sym::fromId(node(x.id()).a), y));
      if (node(y.id()).op == Op::Neg)
        return unary(Op::Neg, binary(Op::Mul, x, Sym::fromId(node(y.id()).a)));
      break;
    case Op::Div:
      if (fold) return constant(a / b);
      if (x.isConst(0.0)) return constant(0.0);
      if (y.isConst(1.0)) return x;
      break;
    case Op::Atan2:
      if (fold) return constant(std::atan2(a, b));
      break;
    case Op::Const:
    case Op::Input:
    case Op::Neg:
    case Op::Sin:
    case Op::Cos:
    case Op::Sqrt:
    case Op::Acos:
    case Op::Sign:
      break;
  }
  ExprNode n;
  n.op = op;
  n.a = x.id();
  n.b = y.id();
  if (commutes(op) && n.a > n.b) std::swap(n.a, n.b);
  return Sym::fromId(add(n));
}

Sym::Sym() = default;
Sym::Sym(double c) : id_(c == 0.0 ? 0 : currentGraph().constant(c).id()) {}

bool Sym::isConst() const {
  return currentGraph().node(id_).op == Op::Const;
}
bool Sym::isConst(double c) const {
  return isConst() && constValue() == c;
}
double Sym::constValue() const {
  return currentGraph().node(id_).value;
}

Sym& Sym::operator+=(const Sym& o) {
  return *this = *this + o;
}
Sym& Sym::operator-=(const Sym& o) {
  return *this = *this - o;
}
Sym& Sym::operator*=(const Sym& o) {
  return *this = *this * o;
}

Sym operator+(const Sym& x, const Sym& y) {
  return currentGraph().binary(Op::Add, x, y);
}
Sym operator-(const Sym& x, const Sym& y) {
  return currentGraph().binary(Op::Sub, x, y);
}
Sym operator*(const Sym& x, const Sym& y) {
  return currentGraph().binary(Op::Mul, x, y);
}
Sym operator/(const Sym& x, const Sym& y) {
  return currentGraph().binary(Op::Div, x, y);
}
Sym operator-(const Sym& x) {
  return currentGraph().unary(Op::Neg, x);
}
Sym sin(const Sym& x) {
  return currentGraph().unary(Op::Sin, x);
}
Sym cos(const Sym& x) {
  return currentGraph().unary(Op::Cos, x);
}
Sym sqrt(const Sym& x) {
  return currentGraph().unary(Op::Sqrt, x);
}
Sym sign(const Sym& x) {
  return currentGraph().unary(Op::Sign, x);
}
Sym acos(const Sym& x) {
  return currentGraph().unary(Op::Acos, x);
}
Sym atan2(const Sym& y, const Sym& x) {
  return currentGraph().binary(Op::Atan2, y, x);
}

}  // namespace modyn::codegen
