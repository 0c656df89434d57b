// Measurement choice by the observability index O1 (Borm and Menq): the index
// against one computed here from a finite-difference Jacobian; the chosen set
// against random subsets of the same size: a better O1, a lower condition
// number, and on average a calibration that predicts held-out poses no worse.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <numeric>
#include <random>

#include "modyn/calibration/measurement_selection.hpp"
#include "modyn/calibration/simulated_experiment.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {
namespace measurement_selection_test {

std::vector<VectorX> randomConfigurations(const Model& m, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<VectorX> qs;
  for (int k = 0; k < n; ++k) qs.push_back(randomConfiguration(m, rng));
  return qs;
}

// Every joint uniform in [-range, range]: a robot measured in part of its
// workspace, where the choice matters (over all of it, random sets are
// already well conditioned).
std::vector<VectorX> configurationsNearZero(const Model& m, int n, double range,
                                            std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-range, range);
  std::vector<VectorX> qs;
  for (int k = 0; k < n; ++k) qs.emplace_back(VectorX::NullaryExpr(m.nq, [&] { return u(rng); }));
  return qs;
}

// O1 from a central-difference Jacobian of the frame's pose over the offsets
// (position rows, then 0.1 m/rad times the rotation's), columns scaled to unit norm.
double finiteDifferenceO1(Manipulator& robot, const std::string& frame,
                          const std::vector<VectorX>& qs) {
  ComponentParameterEditor editor(robot);
  const int n = editor.size();
  const double h = 1e-6;
  MatrixX J(6 * static_cast<Eigen::Index>(qs.size()), n);
  for (int j = 0; j < n; ++j) {
    VectorX x = VectorX::Zero(n);
    std::vector<Transform> plus, minus;
    for (const double sign : {1.0, -1.0}) {
      x(j) = sign * h;
      editor.apply(x);
      Data d(robot.model());
      for (const VectorX& q : qs)
        (sign > 0 ? plus : minus)
            .push_back(framePlacement(robot.model(), d, q, robot.model().frameId(frame)));
    }
    for (size_t k = 0; k < qs.size(); ++k) {
      const Eigen::Index row = 6 * static_cast<Eigen::Index>(k);
      J.block<3, 1>(row, j) = (plus[k].p - minus[k].p) / (2 * h);
      J.block<3, 1>(row + 3, j) = 0.1 * logSO3(plus[k].R * minus[k].R.transpose()) / (2 * h);
    }
  }
  editor.restore();
  std::vector<Eigen::Index> keep;
  for (Eigen::Index j = 0; j < n; ++j)
    if (J.col(j).norm() > 1e-9) keep.push_back(j);
  MatrixX S(J.rows(), static_cast<Eigen::Index>(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i)
    S.col(static_cast<Eigen::Index>(i)) = J.col(keep[i]).normalized();
  const VectorX s = Eigen::JacobiSVD<MatrixX>(S).singularValues();
  double log_sum = 0;
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s(i) > 1e-6 * s(0)) {
      log_sum += std::log(s(i));
      ++r;
    }
  return std::exp(log_sum / r) / std::sqrt(static_cast<double>(qs.size()));
}

// Validation RMS position error after calibrating from noisy measurements of
// the perturbed robot (offsets `truth`) at `qs`.
double validationAfter(Manipulator& robot, const VectorX& truth, const std::vector<VectorX>& qs,
                       const std::vector<PoseMeasurement>& validation, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  const double noise_p = 5e-5, noise_r = 0.01 * M_PI / 180;
  ComponentParameterEditor editor(robot);
  editor.apply(truth);
  std::vector<PoseMeasurement> ms;
  {
    Data d(robot.model());
    const int f = robot.model().frameId("tool0");
    for (const VectorX& q : qs) {
      Transform T = framePlacement(robot.model(), d, q, f);
      T.p += noise_p * Vector3::NullaryExpr([&] { return g(rng); });
      T.R = expSO3(noise_r * Vector3::NullaryExpr([&] { return g(rng); })) * T.R;
      ms.push_back({q, T, {}});
    }
  }
  editor.restore();
  return calibrateKinematics(robot, "tool0", ms, validation).validation_after.rms_position;
}

}  // namespace measurement_selection_test
}  // namespace

using namespace measurement_selection_test;

TEST(MeasurementSelection, ObservabilityIndexMatchesAFiniteDifferenceJacobian) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const std::vector<VectorX> qs = randomConfigurations(robot->model(), 8, 3);
  const ObservabilityIndex o = observabilityIndex(*robot, "tool0", qs);
  EXPECT_EQ(o.rank, 30);  // 4 per revolute joint and 6 for base and tool
  EXPECT_NEAR(o.o1, finiteDifferenceO1(*robot, "tool0", qs), 1e-6 * o.o1);
}

TEST(MeasurementSelection, ChosenSetBeatsRandomSubsets) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  const std::vector<VectorX> candidates = configurationsNearZero(m, 150, 0.6, 11);
  const int k = 20;  // 120 equations: calibrateKinematics needs 108, one per parameter
  const MeasurementSelection sel = selectMeasurementConfigurations(*robot, "tool0", candidates, k);
  ASSERT_EQ(sel.chosen.size(), static_cast<size_t>(k));
  EXPECT_EQ(sel.index.rank, 30);
  std::printf("chosen: O1 %.4g, condition %.4g, %d exchanges in %d passes\n", sel.index.o1,
              sel.index.condition_number, sel.exchanges, sel.passes);

  SimulatedExperimentOptions so;
  so.identification = 0;
  so.validation = 40;
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "tool0", so);
  std::mt19937_64 rng(5);
  std::vector<VectorX> chosen_q;
  for (int c : sel.chosen) chosen_q.push_back(candidates[static_cast<size_t>(c)]);
  const int trials = 12;
  double chosen_err = 0, random_err = 0;
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  for (int t = 0; t < trials; ++t) {
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<VectorX> random_q;
    for (int i = 0; i < k; ++i) random_q.push_back(candidates[static_cast<size_t>(order[i])]);
    const ObservabilityIndex o = observabilityIndex(*robot, "tool0", random_q);
    EXPECT_EQ(o.rank, 30);
    std::printf("random subset %d: O1 %.4g, condition %.4g\n", t, o.o1, o.condition_number);
    EXPECT_GT(sel.index.o1, o.o1) << "random subset " << t;
    EXPECT_LT(sel.index.condition_number, o.condition_number) << "random subset " << t;
    // The same noise draws for both sets of each trial.
    std::mt19937_64 noise(100 + t);
    std::mt19937_64 same = noise;
    chosen_err += validationAfter(*robot, ex.true_errors, chosen_q, ex.validation_exact, noise);
    random_err += validationAfter(*robot, ex.true_errors, random_q, ex.validation_exact, same);
  }
  std::printf("validation rms after calibration, mean of %d: chosen %.3e m, random %.3e m\n",
              trials, chosen_err / trials, random_err / trials);
  EXPECT_LE(chosen_err, random_err);
}

TEST(MeasurementSelection, RejectsBadInput) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const std::vector<VectorX> candidates = randomConfigurations(robot->model(), 20, 1);
  EXPECT_ERROR(selectMeasurementConfigurations(*robot, "tool0", candidates, 0), ArgumentError,
               "must be between 1 and the 20 candidates");
  EXPECT_ERROR(selectMeasurementConfigurations(*robot, "tool0", candidates, 4), ArgumentError,
               "4 configurations give 24 equations, fewer than the 30 directions");
  std::vector<VectorX> bad = candidates;
  bad[3] = VectorX::Zero(5);
  EXPECT_ERROR(selectMeasurementConfigurations(*robot, "tool0", bad, 10), ArgumentError,
               "configuration 3 has 5 entries");
}
