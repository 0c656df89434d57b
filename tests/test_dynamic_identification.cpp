// Dynamic identification against simulated robots whose true parameters are
// known: the regressor against rnea (rods with mass, friction), the base
// parameters against K x_true, torques of a held-out trajectory against the
// identified model's rnea (an independent path: the model written back), the
// noise level and the standard deviations against the injected noise.
// UR5 (URDF) and the palletizer (closed loops, rods with mass).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "modyn/calibration/dynamic_identification.hpp"
#include "modyn/calibration/excitation_trajectory.hpp"
#include "modyn/calibration/filtered_differentiation.hpp"
#include "modyn/calibration/identified_description.hpp"
#include "modyn/calibration/pseudo_inertia.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {
namespace dynamic_identification_test {

std::unique_ptr<Manipulator> ur5() {
  return loadUrdf(test::sharedPath("robots/ur5.urdf"));
}
std::unique_ptr<Manipulator> palletizer() {
  return loadModel(test::sourcePath("models/palletizer.yaml"));
}

// Joint ranges that keep the palletizer's parallelograms far from folding.
ExcitationOptions excitationFor(const Model& m, std::uint64_t seed) {
  ExcitationOptions o;
  o.seed = seed;
  o.samples = 150;
  if (m.name == "palletizer") {
    o.lower = VectorX::Constant(m.nv, -0.35);
    o.upper = VectorX::Constant(m.nv, 0.35);
  }
  return o;
}

std::vector<TorqueSample> randomTrajectorySamples(const Model& m, std::uint64_t seed,
                                                  int periods = 1) {
  const ExcitationOptions o = excitationFor(m, seed);
  std::mt19937_64 rng(seed);
  const FourierTrajectory tr = randomExcitation(m, o, rng);
  // Times off the grid the limits were fitted on, over `periods` periods.
  std::vector<double> t = uniformTimes(periods / o.base_frequency, periods * o.samples);
  for (double& x : t) x += 0.37 / o.base_frequency / o.samples;
  return sampleTrajectory(m, tr, t);
}

// The true robot: every body's mass, centre of mass and inertia changed, still physical.
Model perturbedModel(const Model& nominal, std::uint64_t seed) {
  Model m = nominal;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 1; i < m.nbodies; ++i) {
    Inertia& I = m.inertia[static_cast<size_t>(i)];
    if (I.mass <= 0.0) continue;
    I.mass *= 1.0 + 0.2 * u(rng);
    I.com += 0.02 * Vector3(u(rng), u(rng), u(rng));
    I.I_com *= 1.0 + 0.3 * u(rng);
  }
  for (LoopClosure& l : m.loops)
    if (l.mass > 0) l.mass *= 1.0 + 0.2 * u(rng);
  return m;
}

void addNoise(std::vector<TorqueSample>& s, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  for (TorqueSample& x : s)
    for (Eigen::Index j = 0; j < x.tau.size(); ++j) x.tau(j) += g(rng);
}

double worstRelative(const VectorX& got, const VectorX& want) {
  const double scale = want.cwiseAbs().maxCoeff();
  double worst = 0.0;
  for (Eigen::Index k = 0; k < want.size(); ++k)
    worst = std::max(worst, std::abs(got(k) - want(k)) / std::max(std::abs(want(k)), 1e-6 * scale));
  return worst;
}

class DynamicIdentificationRobots : public ::testing::TestWithParam<const char*> {
 protected:
  std::unique_ptr<Manipulator> load() const {
    return std::string(GetParam()) == "ur5" ? ur5() : palletizer();
  }
};

// W x_nominal = rnea for random states: the rods' masses as their own
// parameters (their end masses taken out of the bodies) and the friction
// columns reproduce what rnea computes its own way.
TEST_P(DynamicIdentificationRobots, RegressorReproducesRnea) {
  auto robot = load();
  Model m = robot->model();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  for (int i = 1; i < m.nbodies; ++i)
    if (!m.isCoupled(i)) {
      m.damping[static_cast<size_t>(i)] = u(rng);
      m.coulomb[static_cast<size_t>(i)] = u(rng);
      m.armature[static_cast<size_t>(i)] = u(rng);
    }
  IdentificationRegressor reg(m, {.friction = true, .rotor_inertia = true});
  if (m.name == "palletizer") {
    EXPECT_EQ(reg.rods().size(), 2u);
  }
  Data d(m);
  MatrixX W;
  for (const TorqueSample& s : randomTrajectorySamples(m, 3)) {
    reg.compute(s.q, s.v, s.a, W);
    const VectorX tau = rnea(m, d, s.q, s.v, s.a);
    EXPECT_LT((W * reg.nominal() - tau).norm(), 1e-10 * (1.0 + tau.norm()));
    EXPECT_LT(reg.knownTorque(s.q, s.v, s.a).norm(), 1e-10 * (1.0 + tau.norm()));
  }
  // apply(nominal) is the model again.
  const Model back = reg.apply(reg.nominal());
  Data db(back);
  const TorqueSample s = randomTrajectorySamples(m, 4).front();
  EXPECT_LT((rnea(back, db, s.q, s.v, s.a) - rnea(m, d, s.q, s.v, s.a)).norm(), 1e-9);
}

// Noise-free data from a perturbed robot: the base parameters to 1e-8 and a
// validation trajectory's torques, through the identified model's rnea, to 1e-8.
TEST_P(DynamicIdentificationRobots, NoiseFreeRecoversBaseParameters) {
  auto robot = load();
  const Model& nominal = robot->model();
  const Model truth = perturbedModel(nominal, 11);
  const std::vector<TorqueSample> data = randomTrajectorySamples(truth, 21, 2);
  const std::vector<TorqueSample> validation = randomTrajectorySamples(truth, 22);
  const DynamicIdentificationResult r = identifyDynamics(nominal, data);
  const VectorX beta_true = r.base.K * IdentificationRegressor(truth).nominal();
  std::printf("%s: %d base parameters of %zu, condition %.3g, rms before %.3g after %.3g\n",
              nominal.name.c_str(), r.base.rank(), r.names.size(), r.condition_number,
              r.rms_tau_before, r.rms_tau_after);
  EXPECT_GT(r.rms_tau_before, 1.0);
  EXPECT_LT(worstRelative(r.base_values, beta_true), 1e-8);
  const Model identified = identifiedModel(nominal, r, {});
  const double tau_scale = std::sqrt([&] {
    double s = 0;
    for (const TorqueSample& x : validation) s += x.tau.squaredNorm();
    return s / static_cast<double>(validation.size() * static_cast<size_t>(nominal.nv));
  }());
  EXPECT_LT(torqueRms(identified, validation), 1e-8 * tau_scale);
  EXPECT_GT(torqueRms(nominal, validation), 1e-2 * tau_scale);
  EXPECT_LT(r.rms_tau_after, 1e-8 * tau_scale);
}

// The identification written into the description (applyIdentification)
// and saved as YAML: the re-read model predicts the same torques as the
// identified one, rods with mass (the palletizer) and friction included.
TEST_P(DynamicIdentificationRobots, WrittenAsYamlPredictsTheIdentifiedTorques) {
  auto robot = load();
  Model truth = perturbedModel(robot->model(), 13);
  for (int i = 1; i < truth.nbodies; ++i) {
    truth.damping[static_cast<size_t>(i)] += 0.5;
    truth.coulomb[static_cast<size_t>(i)] += 0.3;
  }
  const std::vector<TorqueSample> data = randomTrajectorySamples(truth, 31, 2);
  DynamicIdentificationOptions o;
  o.layout.friction = true;
  o.consistent = true;  // physical bodies: a model file holds positive masses
  const DynamicIdentificationResult r = identifyDynamics(robot->model(), data, o);
  const Model identified = identifiedModel(robot->model(), r, o.layout);
  applyIdentification(*robot, r, o.layout);
  auto back = loadYamlString(toYaml(*robot), YamlOptions{.strict_inertia = false}, "identified");
  const std::vector<TorqueSample> validation = randomTrajectorySamples(truth, 32);
  Data di(identified), db(back->model());
  double worst = 0, scale = 0;
  for (const TorqueSample& s : validation) {
    const VectorX want = rnea(identified, di, s.q, s.v, s.a);
    worst = std::max(worst, (rnea(back->model(), db, s.q, s.v, s.a) - want).cwiseAbs().maxCoeff());
    scale = std::max(scale, want.cwiseAbs().maxCoeff());
  }
  std::printf("%s written as YAML: worst torque difference %.3g of %.3g\n",
              robot->model().name.c_str(), worst, scale);
  EXPECT_LT(worst, 1e-10 * scale);
}

// Gaussian torque noise: the validation RMS against noisy validation torques
// near sigma, the per-joint noise estimated, the base parameters' errors
// consistent with their standard deviations.
TEST_P(DynamicIdentificationRobots, NoisyDataPredictsWithinTheNoise) {
  auto robot = load();
  const Model& nominal = robot->model();
  const Model truth = perturbedModel(nominal, 12);
  const double sigma = nominal.name == "palletizer" ? 5.0 : 0.2;  // N m
  std::vector<TorqueSample> data = randomTrajectorySamples(truth, 31, 4);
  std::vector<TorqueSample> validation = randomTrajectorySamples(truth, 32);
  addNoise(data, sigma, 41);
  addNoise(validation, sigma, 42);
  const DynamicIdentificationResult r = identifyDynamics(nominal, data);
  const Model identified = identifiedModel(nominal, r, {});
  const double rms_validation = torqueRms(identified, validation);
  std::printf("%s noise %.3g: rms after %.4g, validation %.4g (nominal %.4g)\n",
              nominal.name.c_str(), sigma, r.rms_tau_after, rms_validation,
              torqueRms(nominal, validation));
  EXPECT_LT(rms_validation, 1.2 * sigma);
  EXPECT_GT(rms_validation, 0.8 * sigma);
  for (Eigen::Index j = 0; j < r.joint_noise.size(); ++j) {
    EXPECT_GT(r.joint_noise(j), 0.85 * sigma);
    EXPECT_LT(r.joint_noise(j), 1.15 * sigma);
  }
  const VectorX beta_true = r.base.K * IdentificationRegressor(truth).nominal();
  int within = 0;
  for (Eigen::Index k = 0; k < beta_true.size(); ++k)
    within += std::abs(r.base_values(k) - beta_true(k)) < 3.0 * r.base_standard_deviations(k);
  EXPECT_GE(within, static_cast<int>(0.9 * static_cast<double>(beta_true.size())));
}

INSTANTIATE_TEST_SUITE_P(Robots, DynamicIdentificationRobots,
                         ::testing::Values("ur5", "palletizer"),
                         [](const auto& info) { return std::string(info.param); });

// Viscous and Coulomb friction and rotor inertia simulated by rnea (Model::
// damping, coulomb, armature) and recovered from noise-free data.
TEST(DynamicIdentification, RecoversFrictionAndRotorInertia) {
  auto robot = ur5();
  const Model& nominal = robot->model();
  Model truth = perturbedModel(nominal, 13);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.5, 3.0);
  for (int i = 1; i < truth.nbodies; ++i) {
    truth.damping[static_cast<size_t>(i)] = u(rng);
    truth.coulomb[static_cast<size_t>(i)] = u(rng);
    truth.armature[static_cast<size_t>(i)] = 0.1 * u(rng);
  }
  const IdentificationLayout layout{.friction = true, .rotor_inertia = true};
  const std::vector<TorqueSample> data = randomTrajectorySamples(truth, 51, 2);
  const DynamicIdentificationResult r = identifyDynamics(nominal, data, {.layout = layout});
  const VectorX beta_true = r.base.K * IdentificationRegressor(truth, layout).nominal();
  EXPECT_LT(worstRelative(r.base_values, beta_true), 1e-8);
  const Model identified = identifiedModel(nominal, r, layout);
  for (int i = 1; i < truth.nbodies; ++i) {
    EXPECT_NEAR(identified.damping[static_cast<size_t>(i)], truth.damping[static_cast<size_t>(i)],
                1e-8);
    EXPECT_NEAR(identified.coulomb[static_cast<size_t>(i)], truth.coulomb[static_cast<size_t>(i)],
                1e-8);
  }
  // Rotor inertia of the first joint (vertical axis) is seen only with the
  // first link's Izz: a combination named after both.
  bool named = false;
  for (const std::string& n : r.base.names) named |= n.find(".ia") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_LT(torqueRms(identified, randomTrajectorySamples(truth, 52)), 1e-7);
  // Without the friction columns the friction stays in the residual.
  const DynamicIdentificationResult plain = identifyDynamics(nominal, data);
  EXPECT_GT(plain.rms_tau_after, 0.1);
}

TEST(DynamicIdentification, BadInput) {
  auto robot = ur5();
  const Model& m = robot->model();
  std::vector<TorqueSample> data = randomTrajectorySamples(m, 61);
  std::vector<TorqueSample> few(data.begin(), data.begin() + 2);
  test::expectErrorContaining<ArgumentError>([&] { identifyDynamics(m, few); },
                                             {"equations", "base parameters"});
  data[3].tau(2) = std::nan("");
  test::expectErrorContaining<ArgumentError>([&] { identifyDynamics(m, data); },
                                             {"sample 3", "not finite"});
  data[3].tau.resize(2);
  test::expectErrorContaining<ArgumentError>([&] { identifyDynamics(m, data); }, {"sample 3"});
}

// The log-Cholesky map against finite differences and against checkInertia
// (an independent test of physical consistency).
TEST(DynamicIdentification, LogCholeskyIsPhysicalAndDifferentiable) {
  std::mt19937_64 rng(71);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    LogCholesky th;
    for (int k = 0; k < 10; ++k) th(k) = g(rng);
    const InertialParameters pi = logCholeskyParameters(th);
    const Inertia I = Inertia::FromParameters(pi);
    EXPECT_EQ(checkInertia(I.mass, I.I_com, 1e-9), "") << "trial " << trial;
    EXPECT_GT(pseudoInertiaMinEigenvalue(pi), 0.0);
    EXPECT_LT((logCholeskyFromParameters(pi) - th).norm(), 1e-9 * (1.0 + th.norm()));
    const Eigen::Matrix<double, 10, 10> J = logCholeskyJacobian(th);
    for (int k = 0; k < 10; ++k) {
      const double h = 1e-6;
      LogCholesky tp = th, tm = th;
      tp(k) += h;
      tm(k) -= h;
      const InertialParameters fd =
          (logCholeskyParameters(tp) - logCholeskyParameters(tm)) / (2 * h);
      EXPECT_LT((J.col(k) - fd).norm(), 1e-6 * (1.0 + fd.norm()));
    }
  }
  // A body that breaks the triangle inequality has no log-Cholesky parameters.
  InertialParameters bad;
  bad << 1.0, 0, 0, 0, 1.0, 0, 0, 0.1, 0, 0.1;  // Ixx > Iyy + Izz
  EXPECT_LT(pseudoInertiaMinEigenvalue(bad), 0.0);
  EXPECT_THROW(logCholeskyFromParameters(bad), ArgumentError);
}

// Built for it: few, poorly exciting samples (a short slow stretch) and torque
// noise far above what the UR5's light wrist bodies contribute, so plain least
// squares (the minimum-norm change from the nominal) makes some bodies
// non-physical; the consistent variant keeps every body physical with a torque
// residual close to least squares' (which no model can beat on this data).
TEST(DynamicIdentification, ConsistentVariantGivesPhysicalBodies) {
  auto robot = ur5();
  const Model& nominal = robot->model();
  const Model truth = perturbedModel(nominal, 14);
  std::mt19937_64 rng(81);
  ExcitationOptions o = excitationFor(truth, 81);
  o.harmonics = 2;
  const FourierTrajectory tr = randomExcitation(truth, o, rng);
  std::vector<TorqueSample> data = sampleTrajectory(truth, tr, uniformTimes(2.0, 20));
  const double sigma = 2.0;
  addNoise(data, sigma, 82);
  const DynamicIdentificationResult ls = identifyDynamics(nominal, data);
  DynamicIdentificationOptions consistent;
  consistent.consistent = true;
  const DynamicIdentificationResult cs = identifyDynamics(nominal, data, consistent);
  std::printf(
      "LS: rms %.4g, non-physical: %s\nconsistent: rms %.4g (%d iterations), "
      "non-physical: '%s'\n",
      ls.rms_tau_after, ls.non_physical.c_str(), cs.rms_tau_after, cs.iterations,
      cs.non_physical.c_str());
  EXPECT_NE(ls.non_physical, "");
  EXPECT_EQ(cs.non_physical, "");
  const Model identified = identifiedModel(nominal, cs, {});
  for (int i = 1; i < identified.nbodies; ++i) {
    const Inertia& I = identified.inertia[static_cast<size_t>(i)];
    if (I.mass == 0.0 && I.I_com.isZero(0.0)) continue;
    EXPECT_EQ(checkInertia(I.mass, I.I_com, 0.0), "") << identified.body_names[i];
  }
  EXPECT_GE(cs.rms_tau_after, ls.rms_tau_least_squares * (1 - 1e-12));
  EXPECT_LT(cs.rms_tau_after, 1.1 * ls.rms_tau_least_squares);
}

// The consistent variant on rich noise-free data (the palletizer's rods as
// log masses): it reaches the exact parameters' residual, zero.
TEST(DynamicIdentification, ConsistentVariantOnRichDataFitsExactly) {
  auto robot = palletizer();
  const Model& nominal = robot->model();
  const Model truth = perturbedModel(nominal, 15);
  const std::vector<TorqueSample> data = randomTrajectorySamples(truth, 91, 2);
  DynamicIdentificationOptions o;
  o.consistent = true;
  o.regularization = 1e-12;
  const DynamicIdentificationResult r = identifyDynamics(nominal, data, o);
  std::printf("palletizer consistent: rms before %.4g after %.4g, %d iterations\n",
              r.rms_tau_before, r.rms_tau_after, r.iterations);
  EXPECT_EQ(r.non_physical, "");
  // The truth is physical, so an exact fit exists; what is left is the tiny
  // regulariser's pull and the iteration limit.
  EXPECT_LT(r.rms_tau_after, 1e-6 * r.rms_tau_before);
}

// Fourier trajectories: analytic v and a against central differences of q.
TEST(DynamicIdentification, FourierDerivativesAreConsistent) {
  auto robot = ur5();
  std::mt19937_64 rng(101);
  const FourierTrajectory tr = randomExcitation(robot->model(), {}, rng);
  VectorX q, v, a, qp, vp, ap, qm, vm, am;
  // Central differences: truncation h^2/6 max|d3q/dt3|, |d3v/dt3| (about 1e-9
  // here), rounding 1e-16 |q| / h (1e-11).
  const double h = 1e-5;
  for (double t : {0.0, 1.3, 7.7}) {
    tr.evaluate(t, q, v, a);
    tr.evaluate(t + h, qp, vp, ap);
    tr.evaluate(t - h, qm, vm, am);
    EXPECT_LT((v - (qp - qm) / (2 * h)).norm(), 1e-8);
    EXPECT_LT((a - (vp - vm) / (2 * h)).norm(), 1e-8);
  }
  tr.evaluate(10.0, qp, vp, ap);  // one period later: the same state
  tr.evaluate(0.0, q, v, a);
  EXPECT_LT((qp - q).norm() + (vp - v).norm() + (ap - a).norm(), 1e-10);
}

// Savitzky-Golay: exact for polynomials up to its order (ends included).
TEST(DynamicIdentification, SavitzkyGolayIsExactForPolynomials) {
  const std::vector<double> t = uniformTimes(1.0, 101);
  MatrixX q(101, 1);
  for (int k = 0; k < 101; ++k) {
    const double x = t[static_cast<size_t>(k)];
    q(k, 0) = 0.3 - 1.2 * x + 2.0 * x * x - 0.7 * x * x * x + 0.4 * x * x * x * x;
  }
  MatrixX v, a;
  differentiatePositions(t, q, {.half_window = 7, .order = 4}, v, a);
  for (int k = 0; k < 101; ++k) {
    const double x = t[static_cast<size_t>(k)];
    EXPECT_NEAR(v(k, 0), -1.2 + 4.0 * x - 2.1 * x * x + 1.6 * x * x * x, 1e-9) << k;
    EXPECT_NEAR(a(k, 0), 4.0 - 4.2 * x + 4.8 * x * x, 1e-7) << k;
  }
}

// Savitzky-Golay on a Fourier trajectory against its analytic derivatives,
// within the Taylor-remainder bound of the header:
//   |error| <= M / (p+1)! * sum_i |w_i| |i - at|^(p+1) dt^(p+1-k)  (+ rounding),
// M >= max |q^(p+1)| = sum_l (|a_l| + |b_l|) (w l)^p per joint.
TEST(DynamicIdentification, SavitzkyGolayMeetsItsErrorBound) {
  auto robot = ur5();
  std::mt19937_64 rng(111);
  const FourierTrajectory tr = randomExcitation(robot->model(), {}, rng);
  const SavitzkyGolayOptions sg{.half_window = 10, .order = 4};
  const int p = sg.order, h = sg.half_window, N = 1000;
  const double dt = 10.0 / N;
  const std::vector<double> t = uniformTimes(10.0, N);
  MatrixX q(N, tr.a.rows()), v_true(N, tr.a.rows()), a_true(N, tr.a.rows());
  VectorX qi, vi, ai;
  for (int k = 0; k < N; ++k) {
    tr.evaluate(t[static_cast<size_t>(k)], qi, vi, ai);
    q.row(k) = qi.transpose();
    v_true.row(k) = vi.transpose();
    a_true.row(k) = ai.transpose();
  }
  MatrixX v, a;
  differentiatePositions(t, q, sg, v, a);
  const double w = 2 * 3.14159265358979323846 * tr.base_frequency;
  double factorial = 1;
  for (int k = 2; k <= p + 1; ++k) factorial *= k;
  double worst_v = 0, worst_a = 0;
  for (Eigen::Index j = 0; j < q.cols(); ++j) {
    double M = 0;
    for (int l = 1; l <= tr.harmonics(); ++l)
      M += (std::abs(tr.a(j, l - 1)) + std::abs(tr.b(j, l - 1))) * std::pow(w * l, p);
    for (int k = 0; k < N; ++k) {
      const int at = k < h ? k : (k >= N - h ? k - (N - 1 - 2 * h) : h);
      for (int d = 1; d <= 2; ++d) {
        const VectorX c = savitzkyGolayWeights(h, p, d, at);
        double s = 0;
        for (int i = 0; i <= 2 * h; ++i) s += std::abs(c(i)) * std::pow(std::abs(i - at), p + 1);
        const double bound =
            M / factorial * s * std::pow(dt, p + 1 - d) +
            1e-14 * c.cwiseAbs().sum() * (q.col(j).cwiseAbs().maxCoeff() + 1) / std::pow(dt, d);
        const double err =
            d == 1 ? std::abs(v(k, j) - v_true(k, j)) : std::abs(a(k, j) - a_true(k, j));
        EXPECT_LE(err, bound) << "joint " << j << " sample " << k << " derivative " << d;
        (d == 1 ? worst_v : worst_a) = std::max(d == 1 ? worst_v : worst_a, err);
      }
    }
  }
  std::printf("Savitzky-Golay (h %d, order %d, dt %.3g): worst |dv| %.3g, |da| %.3g\n", h, p, dt,
              worst_v, worst_a);
}

// Identification from t, q and tau only (v and a differentiated): the torques
// of a validation trajectory predicted to the accuracy the derivatives allow.
TEST(DynamicIdentification, IdentifiesFromPositionsOnly) {
  auto robot = ur5();
  const Model& nominal = robot->model();
  const Model truth = perturbedModel(nominal, 16);
  std::mt19937_64 rng(121);
  const FourierTrajectory tr = randomExcitation(truth, {}, rng);
  const std::vector<double> t = uniformTimes(20.0, 2000);
  const std::vector<TorqueSample> exact = sampleTrajectory(truth, tr, t);
  MatrixX q(2000, nominal.nq), tau(2000, nominal.nv);
  double a_scale = 0;
  for (int k = 0; k < 2000; ++k) {
    q.row(k) = exact[static_cast<size_t>(k)].q.transpose();
    tau.row(k) = exact[static_cast<size_t>(k)].tau.transpose();
    a_scale = std::max(a_scale, exact[static_cast<size_t>(k)].a.cwiseAbs().maxCoeff());
  }
  const std::vector<TorqueSample> samples = samplesFromPositions(t, q, tau);
  double worst_a = 0;
  for (int k = 0; k < 2000; ++k)
    worst_a =
        std::max(worst_a, (samples[static_cast<size_t>(k)].a - exact[static_cast<size_t>(k)].a)
                              .cwiseAbs()
                              .maxCoeff());
  const DynamicIdentificationResult r = identifyDynamics(nominal, samples);
  const Model identified = identifiedModel(nominal, r, {});
  const std::vector<TorqueSample> validation = randomTrajectorySamples(truth, 122);
  const double before = torqueRms(nominal, validation), after = torqueRms(identified, validation);
  std::printf("from t, q: worst |da| %.3g (of %.3g), validation rms %.3g -> %.3g\n", worst_a,
              a_scale, before, after);
  // The torque error is the accelerations' relative error, worst_a / a_scale,
  // times the torques (a few times that for the propagation into the parameters).
  EXPECT_LT(after, 10 * worst_a / a_scale * before + 1e-9);
  EXPECT_LT(after, 1e-3 * before);
}

// The optimised excitation: a lower condition number than the random start and
// every grid sample within the position, velocity and acceleration limits.
TEST(DynamicIdentification, ExcitationOptimisationLowersTheCondition) {
  auto robot = ur5();
  const Model& m = robot->model();
  ExcitationOptions o;
  o.evaluations = 300;
  o.samples = 100;
  o.seed = 131;
  o.acceleration = VectorX::Constant(m.nv, 4.0);
  const ExcitationResult r = optimizeExcitation(m, o);
  std::printf("excitation: condition %.4g -> %.4g in %d evaluations\n", r.initial_condition,
              r.condition, r.evaluations);
  EXPECT_LT(r.condition, r.initial_condition);
  EXPECT_NEAR(excitationCondition(m, r.trajectory, r.times, {}), r.condition, 1e-9 * r.condition);
  VectorX q, v, a;
  for (double t : r.times) {
    r.trajectory.evaluate(t, q, v, a);
    for (int i = 1; i < m.nbodies; ++i) {
      const int iv = m.idx_v[static_cast<size_t>(i)];
      const JointLimits& l = m.limits[static_cast<size_t>(i)];
      const double lower = std::isfinite(l.lower) ? l.lower : -o.default_range;
      const double upper = std::isfinite(l.upper) ? l.upper : o.default_range;
      const double vmax = std::isfinite(l.velocity) ? l.velocity : o.default_velocity;
      EXPECT_GE(q(iv), lower);
      EXPECT_LE(q(iv), upper);
      EXPECT_LE(std::abs(v(iv)), vmax);
      EXPECT_LE(std::abs(a(iv)), 4.0);
    }
  }
}

}  // namespace dynamic_identification_test
}  // namespace
