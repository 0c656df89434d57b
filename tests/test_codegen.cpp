// Generated C (modyn/codegen/codegen.hpp): each generated file is compiled
// with the system's C compiler (C99, warnings as errors; -O0, the quickest to
// compile: tools/modyn/tests/codegen_tests.py compiles with -O1), loaded, and its
// functions compared with the library's algorithms at random states: the
// five shared robots, random trees of every joint kind (free-flyer and
// spherical joints, screws, general axes), mimic couplings, drives and joint
// springs. Also what folding leaves (a UR5's forward kinematics needs one
// sine and one cosine a joint) and the errors.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>

#include "modyn/codegen/codegen.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

namespace modyn {
namespace {

CodegenOptions codegenOptions(std::vector<std::string> functions, std::string prefix = "",
                              std::string frame = "") {
  CodegenOptions o;
  o.functions = std::move(functions);
  o.prefix = std::move(prefix);
  o.frame = std::move(frame);
  return o;
}

using CodegenFn1 = void (*)(const double*, double*);
using CodegenFn3 = void (*)(const double*, const double*, const double*, double*);

// A generated file compiled into a shared object and loaded.
class CompiledCode {
 public:
  CompiledCode(const GeneratedCode& code, const std::string& tag) {
    dir_ = (std::filesystem::temp_directory_path() / ("modyn_test_codegen_" + tag)).string();
    std::filesystem::remove_all(dir_);
    writeGeneratedC(code, dir_);
    const std::string so = dir_ + "/lib" + code.prefix + ".so";
    const std::string cmd = std::string(MODYN_TEST_C_COMPILER) +
                            " -std=c99 -O0 -Wall -Wextra -pedantic -Werror -fPIC -shared -o " + so +
                            " " + dir_ + "/" + code.prefix + ".c -lm 2> " + dir_ + "/cc.log";
    compiled_ = std::system(cmd.c_str()) == 0;
    if (compiled_) handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    prefix_ = code.prefix;
  }
  ~CompiledCode() {
    if (handle_ != nullptr) dlclose(handle_);
    std::filesystem::remove_all(dir_);
  }
  CompiledCode(const CompiledCode&) = delete;
  CompiledCode& operator=(const CompiledCode&) = delete;
  bool ok() const { return handle_ != nullptr; }
  std::string log() const {
    std::ifstream in(dir_ + "/cc.log");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  template <class F>
  F get(const std::string& what) const {
    void* f = dlsym(handle_, (prefix_ + "_" + what).c_str());
    return reinterpret_cast<F>(f);  // NOLINT: dlsym's void* to the function's type
  }

 private:
  std::string dir_, prefix_;
  bool compiled_ = false;
  void* handle_ = nullptr;
};

double codegenScale(const MatrixX& x) {
  return 1.0 + x.cwiseAbs().maxCoeff();
}

// Every generated function against the library at `states` random states.
using CodegenSampler = std::function<VectorX(std::mt19937_64&)>;

void expectGeneratedMatchesLibrary(const Model& model, const std::string& tag, int states,
                                   double aba_tolerance = 1e-12, CodegenSampler sample = {}) {
  if (!sample) sample = [&model](std::mt19937_64& rng) { return randomConfiguration(model, rng); };
  // The Jacobian of the last frame (a tool, for the robots).
  const int tool = static_cast<int>(model.frames.size()) - 1;
  const GeneratedCode code =
      generateC(model, codegenOptions({"all"}, "", model.frames.back().name));
  const CompiledCode lib(code, tag);
  ASSERT_TRUE(lib.ok()) << tag << ": the generated C does not compile:\n" << lib.log();
  const auto fk = lib.get<CodegenFn1>("fk");
  const auto jacobian = lib.get<CodegenFn1>("jacobian");
  const auto gravity = lib.get<CodegenFn1>("gravity");
  const auto crba_c = lib.get<CodegenFn1>("crba");
  const auto rnea_c = lib.get<CodegenFn3>("rnea");
  const auto aba_c = lib.get<CodegenFn3>("aba");
  ASSERT_TRUE(fk && jacobian && gravity && crba_c && rnea_c && aba_c) << tag;
  Data data(model);
  std::mt19937_64 rng(11);
  const int n = model.nv;
  VectorX out(std::max<int>(6 * n, 12 * static_cast<int>(model.frames.size())));
  MatrixX M(n, n);
  for (int s = 0; s < states; ++s) {
    const VectorX q = sample(rng);
    const VectorX v = test::randomVector(rng, n), a = test::randomVector(rng, n);
    const VectorX tau = test::randomVector(rng, n) * 10.0;
    // Poses of every frame.
    fk(q.data(), out.data());
    forwardKinematics(model, data, q);
    updateFramePlacements(model, data);
    for (std::size_t f = 0; f < model.frames.size(); ++f) {
      const Transform& T = data.oMf[f];
      const double* g = out.data() + 12 * f;
      double e = 0;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(g[3 * r + c] - T.R(r, c)));
        e = std::max(e, std::abs(g[9 + r] - T.p(r)));
      }
      EXPECT_LT(e, 1e-12 * (1 + T.p.norm())) << tag << " frame " << model.frames[f].name;
    }
    // The tool's Jacobian, row-major.
    const Matrix6X J = computeFrameJacobian(model, data, q, tool);
    jacobian(q.data(), out.data());
    double ej = 0;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < n; ++c) ej = std::max(ej, std::abs(out(r * n + c) - J(r, c)));
    EXPECT_LT(ej, 1e-12 * codegenScale(J)) << tag;
    // Inverse dynamics, gravity.
    const VectorX ref_tau = rnea(model, data, q, v, a);
    rnea_c(q.data(), v.data(), a.data(), out.data());
    EXPECT_LT((out.head(n) - ref_tau).cwiseAbs().maxCoeff(), 1e-12 * codegenScale(ref_tau)) << tag;
    const VectorX ref_g = computeGeneralizedGravity(model, data, q);
    gravity(q.data(), out.data());
    EXPECT_LT((out.head(n) - ref_g).cwiseAbs().maxCoeff(), 1e-12 * codegenScale(ref_g)) << tag;
    // Mass matrix: full and row-major.
    const MatrixX ref_M = crba(model, data, q);
    crba_c(q.data(), M.data());  // row-major into a column-major matrix: M^T, and M is symmetric
    EXPECT_LT((M - ref_M).cwiseAbs().maxCoeff(), 1e-12 * codegenScale(ref_M)) << tag;
    EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0) << tag << ": not symmetric";
    // Forward dynamics, against ABA (its error grows with M's condition number).
    const VectorX ref_qdd = aba(model, data, q, v, tau);
    aba_c(q.data(), v.data(), tau.data(), out.data());
    EXPECT_LT((out.head(n) - ref_qdd).cwiseAbs().maxCoeff(), aba_tolerance * codegenScale(ref_qdd))
        << tag;
  }
}

TEST(Codegen, SharedRobotsMatchTheLibrary) {
  for (const char* robot : {"ur5", "panda", "iiwa14", "solo12", "romeo_small"}) {
    const auto r = loadUrdf(test::sharedPath(std::string("robots/") + robot + ".urdf"));
    const Model& m = r->model();
    // ABA against a Cholesky solve: both round at cond(M) eps; romeo's and
    // solo12's light distal links make M ill-conditioned.
    Data d(m);
    std::mt19937_64 rng(3);
    const MatrixX M = crba(m, d, randomConfiguration(m, rng));
    Eigen::SelfAdjointEigenSolver<MatrixX> eig(M);
    const double cond = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
    expectGeneratedMatchesLibrary(m, robot, 8, std::max(1e-12, 1e-15 * cond));
  }
}

TEST(Codegen, RandomTreesOfEveryJointKindMatchTheLibrary) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(seed);
    const auto r = test::randomTree(rng, {.joints = 7,
                                          .free_flyer = seed % 2 == 0,
                                          .general_axes = true,
                                          .fixed_offsets = true,
                                          .spherical = seed != 3});
    expectGeneratedMatchesLibrary(r->model(), "tree" + std::to_string(seed), 6, 1e-10);
  }
}

TEST(Codegen, MimicCouplingsDrivesAndJointSpringsMatchTheLibrary) {
  std::mt19937_64 rng(21);
  auto r = test::randomTree(rng, {.joints = 6,
                                  .free_flyer = false,
                                  .general_axes = true,
                                  .fixed_offsets = false,
                                  .spherical = false});
  const Model& before = r->model();
  r->options().mimics.push_back({before.joint_names[3], before.joint_names[1], -0.7, 0.2});
  r->options().mimics.push_back({before.joint_names[5], before.joint_names[3], 1.5, -0.1});
  for (const char* name : {"j1", "j2", "j4"}) {
    auto* j = dynamic_cast<Joint*>(r->find(name));
    ASSERT_NE(j, nullptr) << name;
    j->setGear({.ratio = 50, .rotor_inertia = 2e-4, .viscous = 0.3, .coulomb = 0.8});
    j->setSpring({.stiffness = 12, .rest = 0.3, .damping = 0.05});
  }
  r->init();
  const Model& m = r->model();
  ASSERT_EQ(m.couplings.size(), 2u);
  ASSERT_GT(m.armature[m.jointId("j1")], 0.0);
  ASSERT_GT(m.coulomb[m.jointId("j2")], 0.0);
  ASSERT_GT(m.stiffness[m.jointId("j4")], 0.0);
  expectGeneratedMatchesLibrary(m, "coupled", 10, 1e-10);
}

using CodegenFn3x2 = void (*)(const double*, const double*, const double*, double*, double*);
using CodegenFn3x3 = void (*)(const double*, const double*, const double*, double*, double*,
                              double*);

// Generated derivatives of rnea and aba against central differences of the
// library's rnea and aba (step 1e-6), to 1e-6 relative.
void expectGeneratedDerivativesMatchDifferences(const Model& model, const std::string& tag,
                                                int states, CodegenSampler sample = {}) {
  if (!sample) sample = [&model](std::mt19937_64& rng) { return randomConfiguration(model, rng); };
  const GeneratedCode code = generateC(model, codegenOptions({"derivatives"}, "d"));
  ASSERT_EQ(code.functions.size(), 2u);
  const CompiledCode lib(code, tag);
  ASSERT_TRUE(lib.ok()) << tag << ": the generated C does not compile:\n" << lib.log();
  const auto drnea = lib.get<CodegenFn3x2>("rnea_derivatives");
  const auto daba = lib.get<CodegenFn3x3>("aba_derivatives");
  ASSERT_TRUE(drnea && daba) << tag;
  Data data(model);
  std::mt19937_64 rng(5);
  const int n = model.nv;
  const double h = 1e-6;
  MatrixX A(n, n), B(n, n), C(n, n), fd(n, n);
  // Row-major n x n from the C function into a column-major matrix.
  const auto rowMajor = [n](const MatrixX& m) {
    MatrixX t = m.transpose();
    return MatrixX(Eigen::Map<const MatrixX>(t.data(), n, n));
  };
  for (int s = 0; s < states; ++s) {
    const VectorX q = sample(rng);
    const VectorX v = test::randomVector(rng, n), a = test::randomVector(rng, n);
    const VectorX tau = 10.0 * test::randomVector(rng, n);
    drnea(q.data(), v.data(), a.data(), A.data(), B.data());
    for (int which = 0; which < 2; ++which) {
      for (int k = 0; k < n; ++k) {
        VectorX qp = q, qm = q, vp = v, vm = v;
        (which == 0 ? qp : vp)(k) += h;
        (which == 0 ? qm : vm)(k) -= h;
        const VectorX plus = rnea(model, data, qp, vp, a);  // a copy: rnea returns data.tau
        fd.col(k) = (plus - rnea(model, data, qm, vm, a)) / (2 * h);
      }
      const MatrixX got = rowMajor(which == 0 ? A : B);
      EXPECT_LT((got - fd).cwiseAbs().maxCoeff(), 1e-6 * codegenScale(fd))
          << tag << (which == 0 ? " dtau/dq" : " dtau/dv");
    }
    // And against the library's analytic derivatives (an independent
    // implementation: Carpentier-Mansard recursions), trees only.
    if (model.loops.empty()) {
      computeRneaDerivatives(model, data, q, v, a);
      EXPECT_LT((rowMajor(A) - data.dtau_dq).cwiseAbs().maxCoeff(),
                1e-10 * codegenScale(data.dtau_dq))
          << tag;
      EXPECT_LT((rowMajor(B) - data.dtau_dv).cwiseAbs().maxCoeff(),
                1e-10 * codegenScale(data.dtau_dv))
          << tag;
    }
    daba(q.data(), v.data(), tau.data(), A.data(), B.data(), C.data());
    if (model.loops.empty()) {
      computeAbaDerivatives(model, data, q, v, tau);
      EXPECT_LT((rowMajor(A) - data.ddq_dq).cwiseAbs().maxCoeff(), 1e-9 * codegenScale(data.ddq_dq))
          << tag;
      EXPECT_LT((rowMajor(C) - data.ddq_dtau).cwiseAbs().maxCoeff(),
                1e-9 * codegenScale(data.ddq_dtau))
          << tag;
    }
    for (int which = 0; which < 3; ++which) {
      for (int k = 0; k < n; ++k) {
        VectorX qp = q, qm = q, vp = v, vm = v, tp = tau, tm = tau;
        (which == 0 ? qp : which == 1 ? vp : tp)(k) += h;
        (which == 0 ? qm : which == 1 ? vm : tm)(k) -= h;
        const VectorX plus = aba(model, data, qp, vp, tp);
        fd.col(k) = (plus - aba(model, data, qm, vm, tm)) / (2 * h);
      }
      const MatrixX got = rowMajor(which == 0 ? A : which == 1 ? B : C);
      EXPECT_LT((got - fd).cwiseAbs().maxCoeff(), 1e-6 * codegenScale(fd))
          << tag << " dqdd/d"
          << (which == 0   ? "q"
              : which == 1 ? "v"
                           : "tau");
    }
  }
}

TEST(Codegen, DerivativesMatchCentralDifferences) {
  for (const char* robot : {"ur5", "panda"}) {
    const auto r = loadUrdf(test::sharedPath(std::string("robots/") + robot + ".urdf"));
    expectGeneratedDerivativesMatchDifferences(r->model(), std::string("d") + robot, 3);
  }
  std::mt19937_64 rng(8);
  const auto tree = test::randomTree(rng, {.joints = 6,
                                           .free_flyer = false,
                                           .general_axes = true,
                                           .fixed_offsets = true,
                                           .spherical = false});
  expectGeneratedDerivativesMatchDifferences(tree->model(), "dtree", 3);
}

// The palletizer's four loops, closed in closed form by connecting rods with
// mass: the generated functions against the library at assembled
// configurations, and the derivatives (through the closure) against
// differences.
TEST(Codegen, PalletizerClosedLoopsMatchTheLibrary) {
  const auto pal = loadModel(test::sourcePath("models/palletizer.yaml"));
  const Model& m = pal->model();
  ASSERT_FALSE(m.loops.empty());
  ASSERT_TRUE(m.hasMassiveRods());
  Data d(m);
  const int flange = m.frameId("flange");
  const CodegenSampler sample = [&](std::mt19937_64& rng) {
    VectorX q;
    Transform target;
    test::randomPalletizerFlangeTarget(m, d, flange, rng, q, target);
    return q;
  };
  expectGeneratedMatchesLibrary(m, "palletizer", 10, 1e-10, sample);
  expectGeneratedDerivativesMatchDifferences(m, "dpalletizer", 3, sample);
}

TEST(Codegen, DerivativesOfQuaternionModelsAreRefused) {
  UrdfOptions floating;
  floating.floating_base = true;
  const auto solo = loadUrdf(test::sharedPath("robots/solo12.urdf"), floating);
  EXPECT_ERROR(generateC(solo->model(), codegenOptions({"rnea_derivatives"})), ArgumentError,
               "quaternion");
}

TEST(Codegen, FoldingLeavesOneSineAndCosineAJointInUr5Kinematics) {
  const auto r = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const GeneratedCode code = generateC(r->model(), codegenOptions({"fk", "rnea"}, "ur5"));
  ASSERT_EQ(code.functions.size(), 2u);
  EXPECT_EQ(code.functions[0].name, "ur5_fk");
  EXPECT_EQ(code.functions[0].transcendentals, 12u);  // 6 joints, each a sine and a cosine
  EXPECT_LE(code.functions[1].transcendentals, 12u);
  EXPECT_NE(code.header.find("void ur5_rnea(const double* q, const double* v, const double* a, "
                             "double* tau);"),
            std::string::npos);
  EXPECT_NE(code.header.find("#define UR5_NV 6"), std::string::npos);
  // Nothing but math.h: no allocation, no other header.
  EXPECT_EQ(code.source.find("malloc"), std::string::npos);
  std::size_t includes = 0;
  for (std::size_t at = code.source.find("#include"); at != std::string::npos;
       at = code.source.find("#include", at + 1))
    ++includes;
  EXPECT_EQ(includes, 2u);  // its own header and <math.h>
  EXPECT_NE(code.source.find("#include <math.h>"), std::string::npos);
}

TEST(Codegen, RefusesLoopsUnknownFunctionsAndBadPrefixes) {
  EXPECT_ERROR(generateC(loadModel(test::sourcePath("models/delta.yaml"))->model()), ArgumentError,
               "closed numerically");
  const auto r = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  EXPECT_ERROR(generateC(r->model(), codegenOptions({"jacobian2"}, "")), ArgumentError,
               "unknown function 'jacobian2'");
  EXPECT_ERROR(generateC(r->model(), codegenOptions({"rnea"}, "9lives")), ArgumentError,
               "not a C identifier");
  EXPECT_ERROR(generateC(r->model(), codegenOptions({}, "")), ArgumentError, "no function");
}

}  // namespace
}  // namespace modyn
