// Dynamics of the shipped robots against ../shared/robots/reference/*.json
// (Pinocchio 3.7.0): tau_rnea, mass_matrix and aba_ddq for every state, to 1e-8
// relative (|x - ref| <= 1e-8 * (1 + |ref|_inf), entry-wise).
#include <gtest/gtest.h>

#include "modyn/modyn.hpp"
#include "support/reference_data.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

double relErr(const MatrixX& x, const MatrixX& ref) {
  return (x - ref).cwiseAbs().maxCoeff() / (1.0 + ref.cwiseAbs().maxCoeff());
}

class ReferenceDynamics : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceDynamics, RneaCrbaAba) {
  const nlohmann::json ref = test::readJson(test::sharedPath("robots/reference/" + GetParam() + ".json"));
  auto robot = loadUrdf(test::sharedPath("robots/" + GetParam() + ".urdf"));
  const Model& m = robot->model();
  ASSERT_EQ(m.jointNamesInOrder(), ref["joint_names"].get<std::vector<std::string>>());
  const Vector3 gravity = test::toVector(ref["gravity"]);
  ASSERT_TRUE(m.gravity.isApprox(gravity));
  Data d(m);
  double worst_tau = 0, worst_M = 0, worst_ddq = 0;
  for (const auto& s : ref["states"]) {
    const VectorX q = test::toVector(s["q"]), v = test::toVector(s["v"]), a = test::toVector(s["a"]);
    const VectorX tau_ref = test::toVector(s["tau_rnea"]);
    const MatrixX M_ref = test::toMatrix(s["mass_matrix"], m.nv, m.nv);
    const VectorX ddq_ref = test::toVector(s["aba_ddq"]);
    worst_tau = std::max(worst_tau, relErr(rnea(m, d, q, v, a), tau_ref));
    worst_M = std::max(worst_M, relErr(crba(m, d, q), M_ref));
    worst_ddq = std::max(worst_ddq, relErr(aba(m, d, q, v, tau_ref), ddq_ref));
    EXPECT_LT(relErr(forwardDynamicsCholesky(m, d, q, v, tau_ref), ddq_ref), 1e-8);
  }
  EXPECT_LT(worst_tau, 1e-8);
  EXPECT_LT(worst_M, 1e-8);
  EXPECT_LT(worst_ddq, 1e-8);
  RecordProperty("worst_tau", std::to_string(worst_tau));
  std::printf("%s: worst relative error tau %.2e  M %.2e  ddq %.2e\n", GetParam().c_str(), worst_tau, worst_M,
              worst_ddq);
}

INSTANTIATE_TEST_SUITE_P(Shared, ReferenceDynamics,
                         ::testing::Values("ur5", "panda", "iiwa14", "solo12", "romeo_small"),
                         [](const auto& info) { return info.param; });

}  // namespace
