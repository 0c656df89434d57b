// The C code generator (modyn/codegen/codegen.hpp): each function's
// algorithm runs once on symbols (symbolic_dynamics.cpp), and what is left of
// it after folding this model's constants is written out as C99.
#include "modyn/codegen/codegen.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "codegen/c_emitter.hpp"
#include "codegen/differentiate.hpp"
#include "codegen/symbolic_dynamics.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {

using codegen::EmittedOutput;
using codegen::ExpressionGraph;
using codegen::GraphScope;
using codegen::STransform;
using codegen::Sym;

const std::vector<std::string>& codegenFunctionNames() {
  static const std::vector<std::string> names = {
      "fk", "jacobian", "rnea", "gravity", "crba", "aba", "rnea_derivatives", "aba_derivatives"};
  return names;
}

std::string prefixFromName(const std::string& name) {
  std::string p;
  for (const char c : name)
    p += std::isalnum(static_cast<unsigned char>(c)) != 0
             ? static_cast<char>(std::tolower(static_cast<unsigned char>(c)))
             : '_';
  if (p.empty() || std::isdigit(static_cast<unsigned char>(p[0])) != 0) p.insert(0, "model_");
  return p;
}

bool isCIdentifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0])) != 0) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

std::vector<Sym> inputArray(ExpressionGraph& g, int input, int n) {
  std::vector<Sym> x;
  x.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) x.push_back(g.input(input, k));
  return x;
}

void appendOutputs(std::vector<EmittedOutput>& out, const std::string& array,
                   const std::vector<Sym>& values) {
  for (std::size_t k = 0; k < values.size(); ++k)
    out.push_back({array, static_cast<int>(k), values[k]});
}

struct FunctionPlan {
  std::string what;                  // "rnea", ...
  std::vector<std::string> inputs;   // argument names, in order
  std::vector<std::string> outputs;  // output argument names, in order
  std::string comment;               // for the header
};

FunctionPlan planOf(const std::string& what, const Model& m, const std::string& frame) {
  const std::string nv = std::to_string(m.nv);
  if (what == "fk")
    return {what,
            {"q"},
            {"T"},
            "World pose of every frame (P_NFRAMES, P_frame_names order): T[12 k .. 12 k + 8] its "
            "rotation, row-major, T[12 k + 9 .. 12 k + 11] its position (m)."};
  if (what == "jacobian")
    return {what,
            {"q"},
            {"J"},
            "World-aligned Jacobian of frame '" + frame + "' (6 x " + nv +
                ", row-major; rows vx vy vz wx wy wz of its origin in world axes): modyn's "
                "frameJacobian."};
  if (what == "rnea")
    return {what,
            {"q", "v", "a"},
            {"tau"},
            "Inverse dynamics tau(q, v, a) (" + nv +
                "), with gravity, drives and joint springs: modyn's rnea."};
  if (what == "gravity")
    return {what, {"q"}, {"g"}, "Generalized gravity g(q) = rnea(q, 0, 0) (" + nv + ")."};
  if (what == "crba")
    return {what,
            {"q"},
            {"M"},
            "Joint-space inertia matrix M(q), full and row-major (" + nv + " x " + nv +
                "), the drives' reflected inertias included: modyn's crba."};
  if (what == "aba")
    return {what,
            {"q", "v", "tau"},
            {"qdd"},
            "Forward dynamics qdd = M(q)^-1 (tau - h(q, v)) (" + nv +
                "), by a Cholesky factorisation unrolled."};
  if (what == "rnea_derivatives")
    return {what,
            {"q", "v", "a"},
            {"dtau_dq", "dtau_dv"},
            "Partial derivatives of rnea: dtau_dq[i * " + nv +
                " + k] = d tau_i / d q_k, dtau_dv "
                "the same for v (" +
                nv + " x " + nv + ", row-major; d tau / d a is M)."};
  return {what,
          {"q", "v", "tau"},
          {"dqdd_dq", "dqdd_dv", "dqdd_dtau"},
          "Partial derivatives of aba (" + nv + " x " + nv +
              ", row-major): dqdd_dq = -M^-1 d tau / d q and dqdd_dv = -M^-1 d tau / d v at "
              "(q, v, qdd), dqdd_dtau = M^-1."};
}

// The derivatives of `f` with respect to each of the inputs `x`, as a
// row-major matrix (rows: f's entries).
std::vector<Sym> jacobianOf(ExpressionGraph& g, const std::vector<Sym>& f,
                            const std::vector<Sym>& x, const std::vector<Sym>& held = {}) {
  const std::size_t rows = f.size(), cols = x.size();
  std::vector<Sym> J(rows * cols);
  for (std::size_t k = 0; k < cols; ++k) {
    const std::vector<Sym> d = codegen::derivative(g, f, x[k], held);
    for (std::size_t i = 0; i < rows; ++i) J[i * cols + k] = d[i];
  }
  return J;
}

// -M^-1 D, column by column (the Cholesky factor is shared by hash-consing).
std::vector<Sym> solveColumns(const std::vector<Sym>& M, const std::vector<Sym>& D, int n,
                              double sign) {
  const auto un = static_cast<std::size_t>(n);
  std::vector<Sym> out(un * un);
  for (std::size_t c = 0; c < un; ++c) {
    std::vector<Sym> col(un);
    for (std::size_t r = 0; r < un; ++r) col[r] = Sym(sign) * D[r * un + c];
    const std::vector<Sym> x = codegen::choleskySolve(M, col, n);
    for (std::size_t r = 0; r < un; ++r) out[r * un + c] = x[r];
  }
  return out;
}

// The outputs of function `what`, one array each, in planOf's order.
std::vector<std::vector<Sym>> buildFunction(const Model& m, const std::string& what, int frame,
                                            ExpressionGraph& g) {
  namespace cg = codegen;
  const int n = m.nv;
  const bool loops = !m.loops.empty();
  const std::vector<Sym> qin = inputArray(g, 0, m.nq);
  // The tree coordinates, and G = d q_tree / d q folding the tree's results.
  const std::vector<Sym> q =
      loops ? cg::closedTreeCoordinates(m, qin) : cg::treeCoordinates(m, qin);
  const std::vector<Sym> G = loops ? jacobianOf(g, q, qin) : cg::couplingMap(m);
  const std::vector<STransform> X = cg::jointPlacements(m, q);
  const std::vector<Sym> zeros(static_cast<std::size_t>(m.nv_tree));
  std::vector<std::vector<Sym>> out;
  if (what == "fk") {
    std::vector<Sym> T;
    for (const STransform& t : cg::framePoses(m, X)) {
      T.insert(T.end(), t.R.m.begin(), t.R.m.end());
      T.insert(T.end(), t.p.x.begin(), t.p.x.end());
    }
    out.push_back(T);
    return out;
  }
  if (what == "jacobian") {
    out.push_back(cg::foldColumns(G, cg::frameJacobian(m, X, frame), 6, n));
    return out;
  }
  if (what == "gravity") {
    out.push_back(cg::foldVector(G, cg::rneaTau(m, X, q, zeros, zeros), n));
    return out;
  }
  const std::vector<Sym> M = cg::foldMatrix(G, cg::crbaMatrix(m, X), n);
  if (what == "crba") {
    out.push_back(M);
    return out;
  }
  // The functions of (q, v, third): rnea's a, aba's tau.
  const std::vector<Sym> vin = inputArray(g, 1, n), third = inputArray(g, 2, n);
  // Tree rates: G v; tree accelerations: G a + (d/dt G) v, the time
  // derivatives of q_tree along (v, a).
  std::vector<cg::Seed> along_v;
  along_v.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    along_v.push_back({qin[static_cast<std::size_t>(k)], vin[static_cast<std::size_t>(k)]});
  const std::vector<Sym> v =
      loops ? cg::directionalDerivative(g, q, along_v) : cg::treeRates(m, vin);
  const auto treeAcc = [&](const std::vector<Sym>& a) {
    if (!loops) return cg::treeRates(m, a);
    std::vector<cg::Seed> seeds = along_v;
    for (int k = 0; k < n; ++k)
      seeds.push_back({vin[static_cast<std::size_t>(k)], a[static_cast<std::size_t>(k)]});
    return cg::directionalDerivative(g, v, seeds);
  };
  const auto tau = [&](const std::vector<Sym>& a) {
    return cg::foldVector(G, cg::rneaTau(m, X, q, v, treeAcc(a)), n);
  };
  if (what == "rnea") {
    out.push_back(tau(third));
  } else if (what == "rnea_derivatives") {
    const std::vector<Sym> t = tau(third);
    out.push_back(jacobianOf(g, t, qin));
    out.push_back(jacobianOf(g, t, vin));
  } else {
    const std::vector<Sym> h = tau(std::vector<Sym>(static_cast<std::size_t>(n)));
    std::vector<Sym> rhs(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < rhs.size(); ++k) rhs[k] = third[k] - h[k];
    const std::vector<Sym> qdd = cg::choleskySolve(M, rhs, n);
    if (what == "aba") {
      out.push_back(qdd);
    } else {
      // d qdd = -M^-1 d tau at fixed qdd (held: the qdd nodes do not move).
      const std::vector<Sym> t = tau(qdd);
      out.push_back(solveColumns(M, jacobianOf(g, t, qin, qdd), n, -1.0));
      out.push_back(solveColumns(M, jacobianOf(g, t, vin, qdd), n, -1.0));
      std::vector<Sym> I(static_cast<std::size_t>(n * n));
      for (int k = 0; k < n; ++k) I[cg::flatIndex(k, n, k)] = Sym(1.0);
      out.push_back(solveColumns(M, I, n, 1.0));
    }
  }
  return out;
}

std::string signatureOf(const std::string& name, const FunctionPlan& plan) {
  std::string s = "void " + name + "(";
  for (const std::string& in : plan.inputs) s += "const double* " + in + ", ";
  for (std::size_t k = 0; k < plan.outputs.size(); ++k)
    s += (k > 0 ? ", double* " : "double* ") + plan.outputs[k];
  return s + ")";
}

std::string cString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += (static_cast<unsigned char>(c) < 32) ? '?' : c;
  }
  return out + "\"";
}

}  // namespace

std::string codegenUnsupported(const Model& model) {
  for (const ClosureGroup& g : model.closure_groups)
    if (!g.analytic)
      return "model '" + model.name + "' has a loop closed numerically (by '" +
             model.loops[static_cast<std::size_t>(g.first_loop)].rod +
             "'): the generator writes loops closed in closed form only (a connecting rod "
             "and one revolute or prismatic joint)";
  if (!model.loops.empty() && model.nq != model.nv)
    return "model '" + model.name +
           "' has closed loops and quaternion coordinates: not generated yet";
  if (model.hasBodyForceElements())
    return "model '" + model.name +
           "' has linear springs or loads between bodies: the generator writes joint drives and "
           "joint springs only";
  return {};
}

GeneratedCode generateC(const Model& model, const CodegenOptions& options) {
  if (const std::string why = codegenUnsupported(model); !why.empty())
    throw ArgumentError("codegen: " + why);
  std::vector<std::string> wanted;
  for (const std::string& f : options.functions) {
    if (f == "all" || f == "derivatives") {
      for (const std::string& k : codegenFunctionNames()) {
        const bool derivative = k.find("_derivatives") != std::string::npos;
        if ((f == "derivatives") == derivative && (k != "jacobian" || !options.frame.empty()) &&
            std::find(wanted.begin(), wanted.end(), k) == wanted.end())
          wanted.push_back(k);
      }
      continue;
    }
    const auto& known = codegenFunctionNames();
    if (std::find(known.begin(), known.end(), f) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ArgumentError("codegen: unknown function '" + f + "' (known: " + list +
                          ", all, derivatives)");
    }
    if (std::find(wanted.begin(), wanted.end(), f) == wanted.end()) wanted.push_back(f);
  }
  if (wanted.empty()) throw ArgumentError("codegen: no function asked for");
  for (const std::string& w : wanted)
    if (w.find("_derivatives") != std::string::npos && model.nq != model.nv)
      throw ArgumentError("codegen: " + w + " of model '" + model.name +
                          "': derivatives with respect to quaternion coordinates (free-flyer "
                          "and spherical joints) are not generated yet");
  int frame = -1;
  if (std::find(wanted.begin(), wanted.end(), "jacobian") != wanted.end()) {
    if (options.frame.empty())
      throw ArgumentError("codegen: the jacobian needs a frame (CodegenOptions::frame, --frame)");
    frame = model.frameId(options.frame);  // throws, listing the frames
  }
  GeneratedCode code;
  code.prefix = options.prefix.empty() ? prefixFromName(model.name) : options.prefix;
  if (!isCIdentifier(code.prefix))
    throw ArgumentError("codegen: prefix '" + code.prefix + "' is not a C identifier");
  std::string upper = code.prefix;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));

  std::string& h = code.header;
  h = "/* " + code.prefix + ".h: generated by modyn from model '" + model.name +
      "'. Do not edit: run modyn codegen again.\n"
      " * Arguments in modyn's joint order (modyn info): q has " +
      upper + "_NQ entries, v, a and tau " + upper + "_NV. */\n";
  h += "#ifndef " + upper + "_H\n#define " + upper +
       "_H\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  h += "#define " + upper + "_NQ " + std::to_string(model.nq) + "\n";
  h += "#define " + upper + "_NV " + std::to_string(model.nv) + "\n";
  h += "#define " + upper + "_NFRAMES " + std::to_string(model.frames.size()) + "\n\n";
  h += "/* The independent joints, in q order. */\nextern const char* const " + code.prefix +
       "_joint_names[" +
       std::to_string(std::max<std::size_t>(1, model.jointNamesInOrder().size())) + "];\n";
  h += "/* The frames of " + code.prefix + "_fk, in its order. */\nextern const char* const " +
       code.prefix + "_frame_names[" +
       std::to_string(std::max<std::size_t>(1, model.frames.size())) + "];\n\n";

  std::string& c = code.source;
  c = "/* " + code.prefix + ".c: generated by modyn from model '" + model.name +
      "'. Do not edit. C99, no allocation, no dependency but <math.h>. */\n#include \"" +
      code.prefix + ".h\"\n\n#include <math.h>\n\n";
  {
    std::string names;
    for (const std::string& n : model.jointNamesInOrder()) names += "  " + cString(n) + ",\n";
    if (names.empty()) names = "  \"\",\n";
    c += "const char* const " + code.prefix + "_joint_names[] = {\n" + names + "};\n";
    names.clear();
    for (const Frame& f : model.frames) names += "  " + cString(f.name) + ",\n";
    if (names.empty()) names = "  \"\",\n";
    c += "const char* const " + code.prefix + "_frame_names[] = {\n" + names + "};\n\n";
  }
  for (const std::string& what : wanted) {
    const FunctionPlan plan = planOf(what, model, options.frame);
    ExpressionGraph graph;
    const GraphScope scope(graph);
    const std::vector<std::vector<Sym>> arrays = buildFunction(model, what, frame, graph);
    std::vector<EmittedOutput> out;
    for (std::size_t k = 0; k < arrays.size(); ++k) appendOutputs(out, plan.outputs[k], arrays[k]);
    const codegen::EmittedBody body = codegen::emitCBody(graph, plan.inputs, out);
    GeneratedFunction f;
    f.name = code.prefix + "_" + what;
    f.signature = signatureOf(f.name, plan);
    f.operations = body.operations;
    f.transcendentals = body.transcendentals;
    h += "/* " + plan.comment + " */\n" + f.signature + ";\n";
    c += f.signature + " {\n";
    for (const std::string& in : plan.inputs) c += "  (void)" + in + ";\n";
    c += body.text + "}\n\n";
    code.functions.push_back(f);
  }
  h += "\n#ifdef __cplusplus\n}\n#endif\n\n#endif\n";
  return code;
}

std::vector<std::string> writeGeneratedC(const GeneratedCode& code, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("codegen: cannot create directory '" + dir + "': " + ec.message());
  std::vector<std::string> paths;
  for (const auto& [ext, text] :
       {std::pair<std::string, const std::string*>{".h", &code.header}, {".c", &code.source}}) {
    const std::string path = (fs::path(dir) / (code.prefix + ext)).string();
    std::ofstream out(path, std::ios::binary);
    out << *text;
    if (!out) throw Error("codegen: cannot write '" + path + "'");
    paths.push_back(path);
  }
  return paths;
}

}  // namespace modyn
