// Kinematic calibration against the errors injected into simulated
// experiments: the calibrated model must predict held-out measurements of the
// perturbed model, and the identified values must equal the injected ones
// where the data sees them (a minimal set: the unidentifiable combinations'
// leading parameters fixed). UR5 (URDF), the modular 6-dof arm; position
// only; noise; poorly conditioned data; bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "modyn/calibration/kinematic_calibration.hpp"
#include "modyn/calibration/simulated_experiment.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {
// Named: the helpers share a unity batch with other test files' helpers.
namespace kinematic_calibration_test {

std::unique_ptr<Manipulator> ur5() {
  return loadUrdf(test::sharedPath("robots/ur5.urdf"));
}

std::unique_ptr<Manipulator> modular6dof() {
  return modular::assemble(
      modular::loadCatalogue(test::sourcePath("models/modules_catalog.yaml")),
      modular::loadAssembly(test::sourcePath("models/modular_6dof_assembly.yaml")));
}

void printStats(const char* what, const CalibrationResult& r) {
  std::printf(
      "%s: %d parameters, rank %d, condition %.3g, %d iterations\n"
      "  identification  before rms %.3e m max %.3e m, %.3e rad | after rms %.3e m max %.3e m, "
      "%.3e rad\n"
      "  validation      before rms %.3e m max %.3e m, %.3e rad | after rms %.3e m max %.3e m, "
      "%.3e rad\n",
      what, r.parameters, r.rank, r.condition_number, r.iterations, r.before.rms_position,
      r.before.max_position, r.before.max_orientation, r.after.rms_position, r.after.max_position,
      r.after.max_orientation, r.validation_before.rms_position, r.validation_before.max_position,
      r.validation_before.max_orientation, r.validation_after.rms_position,
      r.validation_after.max_position, r.validation_after.max_orientation);
}

// RMS of the position noise actually drawn on the validation set.
double validationNoiseRms(const SimulatedExperiment& ex) {
  double noise2 = 0;
  for (size_t k = 0; k < ex.validation.size(); ++k)
    noise2 += (ex.validation[k].pose.p - ex.validation_exact[k].pose.p).squaredNorm();
  return std::sqrt(noise2 / static_cast<double>(ex.validation.size()));
}

// Measurements of `frame` on nominal (+) x at the configurations of `like`.
std::vector<PoseMeasurement> measureAt(Manipulator& robot, const std::string& frame,
                                       const VectorX& x, const std::vector<PoseMeasurement>& like) {
  ComponentParameterEditor editor(robot);
  editor.apply(x);
  const Model& m = robot.model();
  Data d(m);
  std::vector<PoseMeasurement> out;
  for (const PoseMeasurement& s : like)
    out.push_back(
        {s.q, framePlacement(m, d, s.q, m.frameId(s.frame.empty() ? frame : s.frame)), s.frame});
  editor.restore();
  return out;
}

// Noise-free, errors of 2 mm / 0.5 deg on every parameter: validation to
// 1e-9 from millimetres; then with the leading parameters of what the data
// cannot see fixed, and errors injected on the others only, the identified
// values equal the injected ones.
// For a serial arm the rank is the count of independent kinematic parameters
// measured in full pose, 4 R + 2 P + 6 (Everett, Driels and Mooring 1987:
// four per revolute joint, two per prismatic one, six for the base and tool).
struct NoiseFreeCase {
  int rank = 4 * 6 + 6;  // six revolute joints; -1: no count known
  // Validation error after calibrating errors on every parameter (second-order
  // effects the first-order identifiable set cannot absorb; see the palletizer).
  double full_bound = 1e-9;
};
void checkNoiseFree(Manipulator& robot, const std::string& frame, const char* what,
                    SimulatedExperimentOptions so = {}, NoiseFreeCase c = {}) {
  const SimulatedExperiment ex = simulateCalibrationExperiment(robot, frame, so);
  const CalibrationResult r = calibrateKinematics(robot, frame, ex.identification, ex.validation);
  printStats(what, r);
  EXPECT_GT(r.validation_before.rms_position, 1e-3) << what;  // several mm before
  EXPECT_LT(r.validation_after.max_position, c.full_bound) << what;
  EXPECT_EQ(static_cast<int>(r.unidentifiable.size()), r.parameters - r.rank) << what;
  if (c.full_bound <= 1e-9) {
    if (c.rank >= 0) {
      EXPECT_EQ(r.rank, c.rank) << what;
    }
    EXPECT_TRUE(r.converged) << what;
    EXPECT_LT(r.validation_after.max_orientation, 1e-9) << what;
    EXPECT_TRUE(r.warning.empty()) << what << ": " << r.warning;
  }

  // The minimal set: what the nominal model's data cannot see fixed.
  CalibrationOptions at_nominal;
  at_nominal.max_iterations = 0;
  const CalibrationResult n =
      calibrateKinematics(robot, frame, ex.identification, ex.validation, at_nominal);
  if (c.rank >= 0) {
    EXPECT_EQ(n.rank, c.rank) << what;
  }
  VectorX x_true = ex.true_errors;
  for (const std::string& name : n.unidentifiable_leading)
    x_true(robot.model().componentParameterId(name)) = 0.0;
  CalibrationOptions o;
  o.fixed = n.unidentifiable_leading;
  const CalibrationResult m =
      calibrateKinematics(robot, frame, measureAt(robot, frame, x_true, ex.identification),
                          measureAt(robot, frame, x_true, ex.validation), o);
  EXPECT_EQ(m.rank, m.parameters) << what;
  EXPECT_TRUE(m.unidentifiable.empty()) << what;
  EXPECT_LT(m.validation_after.max_position, 1e-9) << what;
  const double err = (m.values - x_true).cwiseAbs().maxCoeff();
  std::printf(
      "  minimal set of %d parameters: identified - injected max %.2e (injected max %.2e)\n",
      m.parameters, err, x_true.cwiseAbs().maxCoeff());
  EXPECT_LT(err, 1e-8) << what;
}

TEST(KinematicCalibration, Ur5NoiseFree) {
  auto robot = ur5();
  checkNoiseFree(*robot, "tool0", "UR5");
}

TEST(KinematicCalibration, PandaNoiseFree) {
  auto robot = loadUrdf(test::sharedPath("robots/panda.urdf"));
  SimulatedExperimentOptions so;
  so.identification = 60;
  NoiseFreeCase c;
  c.rank = 4 * 7 + 6;  // seven revolute joints
  checkNoiseFree(*robot, "panda_hand_tcp", "Panda", so, c);
}

// A Gough-Stewart platform: each leg's base joint centre, platform joint
// centre and length offset, 6 x 7 = 42 parameters (Zhuang 1997); errors of
// the base and platform frames are those of their six joint centres moved
// together. Leg lengths within 4 cm of home, where the platform assembles.
TEST(KinematicCalibration, StewartNoiseFree) {
  auto robot = loadYaml(test::sourcePath("models/stewart.yaml"));
  SimulatedExperimentOptions so;
  so.identification = 60;
  so.q_low = 0.82;
  so.q_high = 0.90;
  NoiseFreeCase c;
  c.rank = 6 * 7;
  checkNoiseFree(*robot, "platform", "Stewart", so, c);
}

// The palletizer: two parallelograms closed by rods (spherical ends). An
// out-of-plane offset dy between a rod's two pivots changes the in-plane
// distance it holds only by dy^2 / (2 L): to first order at the nominal model
// (planar loops) it is unseen, and named so. With 2 mm errors on every
// parameter the offsets between pivots reach 4 mm, so each rod holds a
// distance off by up to (4 mm)^2 / (2 * 1.25 m) = 6.4 um that the identifiable
// set can only partly absorb; the flange moves by about that much per rod
// (its lever of 0.25 m below the wrist over the upper rod's pivot 0.25 m above
// it; the lower rod's through the plate likewise): at most 2 x 6.4 um. With
// errors on the identifiable set only, it is exact.
TEST(KinematicCalibration, PalletizerNoiseFree) {
  auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  SimulatedExperimentOptions so;
  so.identification = 60;
  so.q_low = -0.4;  // R2 + R3 within the R4 stop (1.3 rad) and away from folding
  so.q_high = 0.4;
  NoiseFreeCase c;
  c.rank = -1;
  c.full_bound = 2 * 6.4e-6;
  checkNoiseFree(*robot, "flange", "palletizer", so, c);
}

// A tree with its two tools measured together: a lift (P) carrying two arms
// of yaw (R), pitch (R) and slide (P). Each joint adds 4 (R) or 2 (P), each
// measured tool frame 6: 4 x 4 + 2 x 3 + 6 x 2 = 34. One tool alone sees its
// branch only.
TEST(KinematicCalibration, TreeWithTwoToolsNoiseFree) {
  auto robot = loadYaml(test::sourcePath("models/two_branch_tree.yaml"));
  SimulatedExperimentOptions so;
  so.other_frames = {"right/finger"};
  NoiseFreeCase c;
  c.rank = 4 * 4 + 2 * 3 + 6 * 2;
  checkNoiseFree(*robot, "left/finger", "tree, two tools", so, c);
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "left/finger", so);
  ASSERT_EQ(ex.identification.size(), 2u * 40u);
  std::vector<PoseMeasurement> left;
  for (const PoseMeasurement& m : ex.identification)
    if (m.frame.empty()) left.push_back(m);
  const CalibrationResult one = calibrateKinematics(*robot, "left/finger", left);
  EXPECT_EQ(one.rank, 4 * 2 + 2 * 2 + 6);  // lift, yaw, pitch, slide and the tool
  auto unknown = ex.validation;
  unknown[3].frame = "middle/finger";
  test::expectErrorContaining<ArgumentError>(
      [&] { calibrateKinematics(*robot, "left/finger", ex.identification, unknown); },
      {"measurement 3 of the validation set", "no frame 'middle/finger'"});
}

TEST(KinematicCalibration, Modular6DofNoiseFree) {
  auto robot = modular6dof();
  SimulatedExperimentOptions so;
  so.identification = 80;  // 300 parameters (every module's ports)
  checkNoiseFree(*robot, "gripper", "modular 6-dof", so);
}

// A point measurement cannot see the rotation of the placement that carries
// the measured frame (the URDF's tool0 link, whose frame_b is the frame):
// named alone, held at nominal, and the positions still predicted exactly.
TEST(KinematicCalibration, PositionOnlyNamesTheToolOrientation) {
  auto robot = ur5();
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "tool0");
  CalibrationOptions o;
  o.position_only = true;
  const CalibrationResult r =
      calibrateKinematics(*robot, "tool0", ex.identification, ex.validation, o);
  printStats("UR5 position only", r);
  EXPECT_LT(r.validation_after.max_position, 1e-9);
  EXPECT_EQ(r.validation_after.max_orientation, 0.0);  // not evaluated
  for (const char* axis : {"rx", "ry", "rz"}) {
    const std::string name = std::string("tool0.") + axis;
    EXPECT_NE(std::find(r.unidentifiable.begin(), r.unidentifiable.end(), name),
              r.unidentifiable.end())
        << name << " should be named alone";
    EXPECT_EQ(r.values(robot->model().componentParameterId(name)), 0.0) << name;
  }
  // Position only sees the three tool rotations less than pose: 4 R + 2 P + 3.
  const CalibrationResult pose = calibrateKinematics(*robot, "tool0", ex.identification);
  EXPECT_EQ(r.rank, 4 * 6 + 3);
  EXPECT_EQ(pose.rank, 4 * 6 + 6);
}

// Noise of 0.05 mm and 0.01 deg: the calibrated model's validation errors
// are within twice the measurement noise, and its predictions are closer to
// the true (noise-free) poses than one measurement is.
TEST(KinematicCalibration, Ur5WithNoise) {
  auto robot = ur5();
  SimulatedExperimentOptions so;
  so.identification = 80;
  so.validation = 40;
  so.position_noise = 0.05e-3;
  so.orientation_noise = 0.01 * 3.14159265358979323846 / 180;
  so.seed = 7;
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "tool0", so);
  const CalibrationResult r =
      calibrateKinematics(*robot, "tool0", ex.identification, ex.validation);
  printStats("UR5 with noise", r);
  const double noise_rms = validationNoiseRms(ex);
  EXPECT_LT(r.validation_after.rms_position, 2 * noise_rms);
  applyCalibration(*robot, r);
  const PoseErrorStatistics exact = poseErrors(robot->model(), "tool0", ex.validation_exact);
  std::printf(
      "  validation noise rms %.3e m; calibrated model vs true poses rms %.3e m, %.3e rad\n",
      noise_rms, exact.rms_position, exact.rms_orientation);
  EXPECT_LT(exact.rms_position, so.position_noise);
  EXPECT_LT(exact.rms_orientation, so.orientation_noise);
  // The identified parameters' standard deviations are of the noise's order.
  double worst_sigma = 0;
  for (Eigen::Index i = 0; i < r.standard_deviations.size(); ++i)
    worst_sigma = std::max(worst_sigma, r.standard_deviations(i));
  EXPECT_GT(worst_sigma, 0.0);
}

// The closed-loop cases with the same noise: within twice the noise too.
TEST(KinematicCalibration, ClosedLoopsWithNoise) {
  struct Case {
    const char* file;
    const char* frame;
    double lo, hi;
  };
  for (const Case& c : {Case{"models/palletizer.yaml", "flange", -0.4, 0.4},
                        Case{"models/stewart.yaml", "platform", 0.82, 0.90}}) {
    auto robot = loadYaml(test::sourcePath(c.file));
    SimulatedExperimentOptions so;
    so.identification = 100;
    so.validation = 40;
    so.position_noise = 0.05e-3;
    so.orientation_noise = 0.01 * 3.14159265358979323846 / 180;
    so.q_low = c.lo;
    so.q_high = c.hi;
    so.seed = 8;
    const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, c.frame, so);
    const CalibrationResult r =
        calibrateKinematics(*robot, c.frame, ex.identification, ex.validation);
    printStats(c.file, r);
    const double noise_rms = validationNoiseRms(ex);
    std::printf("  validation noise rms %.3e m\n", noise_rms);
    EXPECT_GT(r.validation_before.rms_position, 1e-3) << c.file;
    EXPECT_LT(r.validation_after.rms_position, 2 * noise_rms) << c.file;
  }
}

// Measurements all near one configuration: poorly conditioned, and said so.
TEST(KinematicCalibration, WarnsOnPoorlyConditionedData) {
  auto robot = ur5();
  SimulatedExperimentOptions so;
  so.q_low = 0.3;
  so.q_high = 0.31;
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "tool0", so);
  const CalibrationResult r = calibrateKinematics(*robot, "tool0", ex.identification);
  std::printf("clustered configurations: rank %d of %d, condition %.3g\n", r.rank, r.parameters,
              r.condition_number);
  EXPECT_FALSE(r.warning.empty());
  EXPECT_NE(r.warning.find("condition number"), std::string::npos);
}

TEST(KinematicCalibration, BadInput) {
  auto robot = ur5();
  SimulatedExperimentOptions so;
  so.identification = 12;
  so.validation = 2;
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "tool0", so);
  auto nan_q = ex.identification;
  nan_q[3].q(2) = std::nan("");
  test::expectErrorContaining<ArgumentError>(
      [&] { calibrateKinematics(*robot, "tool0", nan_q); },
      {"measurement 3 of the identification set", "q[2]", "not finite"});
  auto nan_p = ex.identification;
  nan_p[1].pose.p.y() = std::nan("");
  test::expectErrorContaining<ArgumentError>([&] { calibrateKinematics(*robot, "tool0", nan_p); },
                                             {"measurement 1", "coordinate y", "not finite"});
  auto short_q = ex.validation;
  short_q[1].q = VectorX::Zero(5);
  test::expectErrorContaining<ArgumentError>(
      [&] { calibrateKinematics(*robot, "tool0", ex.identification, short_q); },
      {"measurement 1 of the validation set", "5 entries", "6 independent joints"});
  auto bad_r = ex.identification;
  bad_r[0].pose.R(0, 0) += 0.1;
  test::expectErrorContaining<ArgumentError>([&] { calibrateKinematics(*robot, "tool0", bad_r); },
                                             {"measurement 0", "not a rotation"});
  const std::vector<PoseMeasurement> few(ex.identification.begin(), ex.identification.begin() + 2);
  test::expectErrorContaining<ArgumentError>(
      [&] { calibrateKinematics(*robot, "tool0", few); },
      {"2 measurements", "12 equations", "parameters", "at least"});
  test::expectErrorContaining<ArgumentError>(
      [&] { calibrateKinematics(*robot, "no_such_frame", ex.identification); }, {"no_such_frame"});
  // The robot is left at nominal by all of it.
  auto fresh = ur5();
  Data a(robot->model()), b(fresh->model());
  const VectorX q = ex.identification[0].q;
  EXPECT_TRUE(
      framePlacement(robot->model(), a, q, robot->model().frameId("tool0"))
          .isApprox(framePlacement(fresh->model(), b, q, fresh->model().frameId("tool0")), 1e-14));
}

}  // namespace kinematic_calibration_test
}  // namespace
