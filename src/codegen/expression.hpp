#pragma once
// A symbolic scalar for code generation: every operation on a Sym adds a node
// to the current ExpressionGraph (or finds the same node already there, so
// common subexpressions are shared), and operations on constants, zeros and
// ones fold away. The algorithms written on Sym (symbolic_dynamics.cpp) thus
// leave in the graph only the arithmetic this model's numbers need: an axis
// along z, a placement without rotation or a zero centre of mass cost nothing.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace modyn::codegen {

enum class Op : std::uint8_t {
  Const,
  Input,
  Add,
  Sub,
  Mul,
  Div,
  Atan2,  // atan2(a, b)
  Neg,
  Sin,
  Cos,
  Sqrt,
  Acos,
  Sign
};

struct ExprNode {
  Op op = Op::Const;
  int a = -1, b = -1;  // operands (node ids), -1 if none
  double value = 0.0;  // Const: the value
  int input = -1;      // Input: which argument array
  int index = -1;      // Input: its entry
};

class ExpressionGraph;

// A node of the current graph (GraphScope). Default: the constant 0.
class Sym {
 public:
  Sym();
  Sym(double c);  // NOLINT(google-explicit-constructor): constants mix freely with symbols
  static Sym fromId(int id) {
    Sym s(0.0);
    s.id_ = id;
    return s;
  }
  int id() const { return id_; }
  bool isConst() const;
  bool isConst(double c) const;
  double constValue() const;  // only for isConst()

  Sym& operator+=(const Sym& o);
  Sym& operator-=(const Sym& o);
  Sym& operator*=(const Sym& o);

 private:
  int id_ = 0;
};

Sym operator+(const Sym& x, const Sym& y);
Sym operator-(const Sym& x, const Sym& y);
Sym operator*(const Sym& x, const Sym& y);
Sym operator/(const Sym& x, const Sym& y);
Sym operator-(const Sym& x);
Sym sin(const Sym& x);
Sym cos(const Sym& x);
Sym sqrt(const Sym& x);
Sym sign(const Sym& x);  // -1, 0 or 1
Sym acos(const Sym& x);
Sym atan2(const Sym& y, const Sym& x);

class ExpressionGraph {
 public:
  ExpressionGraph();
  // The symbol of argument `input`'s entry `index` (an array of the generated
  // function: q, v, ...).
  Sym input(int input, int index);
  Sym constant(double c);
  Sym unary(Op op, const Sym& x);
  Sym binary(Op op, const Sym& x, const Sym& y);
  const ExprNode& node(int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return nodes_.size(); }
  // Per node up to the largest output's id: 1 if an output depends on it.
  std::vector<char> neededBy(const std::vector<Sym>& outputs) const;

 private:
  int add(const ExprNode& n);
  std::vector<ExprNode> nodes_;
  std::unordered_map<std::string, int> index_;  // node key -> id (hash-consing)
};

// Makes `graph` the one Sym operations build in, for the scope's life (one
// per thread; scopes nest).
class GraphScope {
 public:
  explicit GraphScope(ExpressionGraph& graph);
  ~GraphScope();
  GraphScope(const GraphScope&) = delete;
  GraphScope& operator=(const GraphScope&) = delete;

 private:
  ExpressionGraph* previous_;
};

ExpressionGraph& currentGraph();

}  // namespace modyn::codegen
