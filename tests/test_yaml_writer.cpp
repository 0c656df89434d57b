// toYaml / saveYaml: a model written as YAML and read back is the same model
// (joint names and order, the pose of every frame, inverse dynamics) for every
// model file shipped in models/, the YAML test models, the shipped URDF
// robots and every modular assembly in models/ (trees and cycles); a
// calibrated UR5 written as YAML (and as URDF) and re-read predicts the
// calibrated poses.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "modyn/calibration/kinematic_calibration.hpp"
#include "modyn/calibration/simulated_experiment.hpp"
#include "modyn/modular/assembly_file.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {
namespace yaml_writer_test {

// Joint names, every frame's pose and rnea of `b` equal `a`'s at random
// configurations (loop models: near the assembly, where the loops close).
void expectSameModel(const Model& a, const Model& b, const std::string& what) {
  ASSERT_EQ(a.joint_names, b.joint_names) << what;
  ASSERT_EQ(a.nq, b.nq) << what;
  ASSERT_EQ(a.nv, b.nv) << what;
  Data da(a), db(b);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int compared = 0;
  for (int sample = 0; sample < 12; ++sample) {
    VectorX q = randomConfiguration(a, rng);
    // Loops: near the assembly configuration, where they close (the
    // independent coordinates come first in the tree's).
    if (a.nq < a.nq_tree)
      q = a.assembly_q_tree.head(a.nq) +
          VectorX::NullaryExpr(a.nq, [&](Eigen::Index) { return 0.01 * u(rng); });
    VectorX v = VectorX::NullaryExpr(a.nv, [&](Eigen::Index) { return u(rng); });
    VectorX acc = VectorX::NullaryExpr(a.nv, [&](Eigen::Index) { return u(rng); });
    VectorX tau_a;
    try {
      tau_a = rnea(a, da, q, v, acc);
    } catch (const Error&) {
      continue;  // a loop that does not close there
    }
    const VectorX tau_b = rnea(b, db, q, v, acc);
    EXPECT_LT((tau_a - tau_b).cwiseAbs().maxCoeff(), 1e-12 * (1 + tau_a.cwiseAbs().maxCoeff()))
        << what;
    for (const Frame& f : a.frames) {
      const Transform ta = framePlacement(a, da, q, a.frameId(f.name));
      const Transform tb = framePlacement(b, db, q, b.frameId(f.name));
      EXPECT_TRUE(ta.isApprox(tb, 1e-12)) << what << " frame " << f.name;
    }
    ++compared;
  }
  EXPECT_GT(compared, 0) << what;
}

void roundTrip(Manipulator& robot, const std::string& what) {
  const std::string text = toYaml(robot);
  std::unique_ptr<Manipulator> back;
  try {
    back = loadYamlString(text, YamlOptions{.strict_inertia = false}, what + ".written.yaml");
  } catch (const Error& e) {
    FAIL() << what << ": " << e.what() << "\n" << text;
  }
  expectSameModel(robot.model(), back->model(), what);
  // Written again, the text is the same: nothing is lost on a second pass.
  EXPECT_EQ(toYaml(*back), text) << what;
}

}  // namespace yaml_writer_test
}  // namespace

using namespace yaml_writer_test;

TEST(YamlWriter, RoundTripsEveryShippedModelFile) {
  int models = 0;
  for (const std::string dir : {"models", "tests/data/yaml"}) {
    for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath(dir))) {
      if (entry.path().extension() != ".yaml") continue;
      const std::string name = entry.path().filename().string();
      // Catalogues and modular assembly files are not model files.
      if (name.find("catalog") != std::string::npos || name.find("assembly") != std::string::npos)
        continue;
      auto robot = loadYaml(entry.path().string(), YamlOptions{.strict_inertia = false});
      roundTrip(*robot, name);
      ++models;
    }
  }
  EXPECT_GE(models, 10);
}

TEST(YamlWriter, RoundTripsUrdfRobotsAndModularAssemblies) {
  for (const char* name : {"ur5", "panda", "iiwa14", "solo12", "romeo_small"}) {
    auto robot = loadUrdf(test::sharedPath(std::string("robots/") + name + ".urdf"));
    roundTrip(*robot, name);
  }
  // Every modular assembly shipped (trees and cycles), from its own catalogue.
  int assemblies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("models"))) {
    const std::string name = entry.path().filename().string();
    if (name.find("assembly.yaml") == std::string::npos) continue;
    const modular::AssemblySpec spec = modular::loadAssembly(entry.path().string());
    auto arm = modular::assemble(modular::loadCatalogue(spec.catalog), spec);
    roundTrip(*arm, name);
    ++assemblies;
  }
  EXPECT_GE(assemblies, 4);
}

TEST(YamlWriter, CalibratedUr5WrittenAndReReadPredictsTheCalibratedPoses) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "tool0");
  const CalibrationResult r =
      calibrateKinematics(*robot, "tool0", ex.identification, ex.validation);
  ASSERT_GT(r.validation_before.rms_position, 1e-3);
  applyCalibration(*robot, r);
  auto yaml =
      loadYamlString(toYaml(*robot), YamlOptions{.strict_inertia = false}, "calibrated.yaml");
  auto urdf = loadUrdfString(toUrdf(robot->model()), UrdfOptions{}, "calibrated.urdf");
  for (Manipulator* back : {yaml.get(), urdf.get()}) {
    const PoseErrorStatistics s = poseErrors(back->model(), "tool0", ex.validation);
    EXPECT_LT(s.max_position, 1e-9);
    EXPECT_LT(s.max_orientation, 1e-9);
  }
}

// A calibrated Stewart platform: its legs' length offsets are written too.
TEST(YamlWriter, CalibratedStewartKeepsItsLegOffsets) {
  auto robot = loadYaml(test::sourcePath("models/stewart.yaml"));
  SimulatedExperimentOptions so;
  so.identification = 60;
  so.q_low = 0.82;
  so.q_high = 0.90;
  const SimulatedExperiment ex = simulateCalibrationExperiment(*robot, "platform", so);
  const CalibrationResult r =
      calibrateKinematics(*robot, "platform", ex.identification, ex.validation);
  applyCalibration(*robot, r);
  EXPECT_NE(static_cast<ActuatedRod*>(robot->find("leg1"))->offset(), 0.0);
  const std::string text = toYaml(*robot);
  EXPECT_NE(text.find("offset: "), std::string::npos);
  auto back = loadYamlString(text, YamlOptions{.strict_inertia = false}, "stewart.yaml");
  const PoseErrorStatistics s = poseErrors(back->model(), "platform", ex.validation);
  EXPECT_LT(s.max_position, 1e-9);
  EXPECT_LT(s.max_orientation, 1e-9);
}

TEST(YamlWriter, NamesWhatTheFormatCannotExpress) {
  Manipulator robot("r");
  auto& base = robot.add<Base>("base");
  auto& j = robot.add<RevoluteJoint>(Axis::Z, "j.1");
  auto& l = robot.add<Link>(Transform::Translation({0, 0, 1}), 1.0, Vector3::Zero(),
                            Matrix3::Identity() * 0.01, "arm");
  connect(base.frame_b, j.frame_a);
  connect(j.frame_b, l.frame_a);
  connect(robot, base);
  robot.init();
  EXPECT_ERROR(toYaml(robot), Error, "revolute joint 'j.1': its name cannot be written");
}
