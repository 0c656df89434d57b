// Parallel design (docs/design.md#parallel-robots): the problem reader, the
// closed-form evaluation of a Gough-Stewart design against the library's
// model of it (loop closure, SingularityAnalyzer), the search against brute
// force, infeasible and singular workspaces, and determinism across threads.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "modyn/analysis/singularity.hpp"
#include "modyn/design/parallel_design.hpp"
#include "modyn/design/parallel_problem.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/yaml_model.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using namespace modyn::design;

namespace {

constexpr double kPdtDeg = std::numbers::pi / 180.0;

// A problem of the models/stewart.yaml geometry (radii 0.5 and 0.3 m, pair
// separations 24 and 96 deg), every variable fixed unless replaced.
std::string pdtProblem(const std::string& design, const std::string& workspace,
                       const std::string& extra = "") {
  return "family: stewart\n"
         "design:\n" +
         design +
         "actuators:\n"
         "  - {name: LA, min: 0.65, max: 1.1}\n"
         "workspace:\n" +
         workspace + extra;
}

const char* const kPdtFixed =
    "  base_radius: 0.5\n  platform_radius: 0.3\n  base_separation: 24\n"
    "  platform_separation: 96\n";

void pdtExpectParseError(const std::string& text, const std::string& where,
                         const std::string& what) {
  try {
    (void)loadParallelProblemString(text, "p.yaml");
    ADD_FAILURE() << "no error for\n" << text;
  } catch (const ParseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(where), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

}  // namespace

TEST(ParallelDesign, ReadsTheExampleProblem) {
  const ParallelProblem p =
      loadParallelProblem(test::sourcePath("models/design/stewart_problem.yaml"));
  EXPECT_EQ(p.family, "stewart");
  EXPECT_DOUBLE_EQ(p.base_radius.lower, 0.35);
  EXPECT_DOUBLE_EQ(p.platform_separation.upper, 110 * kPdtDeg);
  ASSERT_EQ(p.actuators.size(), 2u);
  EXPECT_EQ(p.actuators[1].name, "LA400");
  EXPECT_EQ(p.sampleCount(), 729);
  const std::vector<WorkspaceSample> s = workspaceSamples(p);
  ASSERT_EQ(s.size(), 729u);
  // x fastest: the first two samples differ in x only, by the half extent.
  EXPECT_NEAR(s[1].pose.p.x() - s[0].pose.p.x(), 0.05, 1e-15);
  EXPECT_NEAR(s[0].pose.p.z(), 0.76, 1e-15);
  EXPECT_NEAR(s[0].rpy(2), -10 * kPdtDeg, 1e-15);
  EXPECT_NEAR(s.back().rpy(2), 10 * kPdtDeg, 1e-15);
}

TEST(ParallelDesign, BadInputNamesFileAndLine) {
  const std::string ws = "  center: [0, 0, 0.8]\n";
  pdtExpectParseError(pdtProblem(kPdtFixed, ws).replace(8, 7, "delta  "),
                      "p.yaml:1:", "must be 'stewart'");
  pdtExpectParseError(pdtProblem("  base_radius: [0.6, 0.3]\n  platform_radius: 0.3\n"
                                 "  base_separation: 24\n  platform_separation: 96\n",
                                 ws),
                      "p.yaml:3:", "lower <= upper");
  pdtExpectParseError(pdtProblem("  base_radius: [-0.2, 0.3]\n  platform_radius: 0.3\n"
                                 "  base_separation: 24\n  platform_separation: 96\n",
                                 ws),
                      "p.yaml:3:", "must be > 0 m");
  pdtExpectParseError(pdtProblem("  base_radius: .nan\n  platform_radius: 0.3\n"
                                 "  base_separation: 24\n  platform_separation: 96\n",
                                 ws),
                      "p.yaml:3:", "base_radius");
  pdtExpectParseError(pdtProblem("  base_radius: 0.5\n  platform_radius: 0.3\n"
                                 "  base_separation: [0, 130]\n  platform_separation: 96\n",
                                 ws),
                      "p.yaml:5:", "within 0 to 120 deg");
  pdtExpectParseError(pdtProblem(kPdtFixed, "  center: [0, .nan, 0.8]\n"), "p.yaml:10:", "center");
  pdtExpectParseError(pdtProblem(kPdtFixed, ws + "  half_extents: [0.1, -0.1, 0]\n"),
                      "p.yaml:11:", "lengths >= 0");
  pdtExpectParseError(
      pdtProblem(kPdtFixed, ws + "  half_extents: [0.1, 0, 0]\n  samples: [1, 1, 1]\n"),
      "p.yaml:10:", "at least 2");
  pdtExpectParseError(pdtProblem(kPdtFixed, ws + "  colour: red\n"), "p.yaml:11:", "colour");
  pdtExpectParseError(
      pdtProblem(kPdtFixed, ws + "  half_extents: [0.1, 0, 0]\n  samples: [3, 2, 1]\n"),
      "p.yaml:12:", "must be 1 where the half extent is 0");
  {
    // Without 'samples', an axis without a range has one point: no pose repeats.
    const ParallelProblem p = loadParallelProblemString(
        pdtProblem(kPdtFixed, ws + "  half_extents: [0.1, 0, 0]\n"
                                   "  orientation: {half_angles: [0, 0, 5]}\n"),
        "p.yaml");
    EXPECT_EQ(p.sampleCount(), 9);
  }
  pdtExpectParseError(pdtProblem(kPdtFixed, ws, "limits: {max_condition: 0.5}\n"),
                      "p.yaml:11:", "at least 1");
  std::string bad_actuator = pdtProblem(kPdtFixed, ws);
  bad_actuator.replace(bad_actuator.find("max: 1.1"), 8, "max: 0.6");
  pdtExpectParseError(bad_actuator, "p.yaml:8:", "above its 'min'");
  pdtExpectParseError("family: stewart\ndesign: {}\n", "p.yaml:2:", "base_radius");
  pdtExpectParseError("", "p.yaml", "must be a mapping");
}

TEST(ParallelDesign, ClosedFormAgreesWithTheModelsLoopClosureAndAnalyzer) {
  // The design of models/stewart.yaml: the written model's home is that
  // model's (leg length 0.8586587807083299 m), and at every sample of a box
  // the library's loop closure puts the platform at the sample's pose and the
  // SingularityAnalyzer's condition number equals the closed form's.
  const ParallelProblem p = loadParallelProblemString(
      pdtProblem(kPdtFixed,
                 "  center: [0, 0, 0.8]\n  half_extents: [0.04, 0.03, 0.05]\n"
                 "  samples: [3, 2, 3]\n"
                 "  orientation: {half_angles: [6, 4, 9], samples: [2, 3, 2]}\n",
                 "limits: {length_scale: 0.3}\n"),
      "p.yaml");
  const StewartDesign d{0.5, 0.3, 24 * kPdtDeg, 96 * kPdtDeg, 0};
  const std::string yaml = stewartModelYaml(p, d);
  const auto robot = loadYamlString(yaml, {}, "design.yaml");
  const Model& m = robot->model();
  EXPECT_EQ(m.nq, 6);
  EXPECT_NEAR(m.assembly_q_tree(m.idx_q[static_cast<size_t>(m.jointId("leg4"))]),
              0.8586587807083299, 1e-12);
  // The joint centres where models/stewart.yaml has them.
  const auto ref = loadYaml(test::sourcePath("models/stewart.yaml"));
  Data dr(ref->model()), dm(m);
  forwardKinematics(ref->model(), dr, ref->model().assembly_q_tree.head(6));
  updateFramePlacements(ref->model(), dr);
  forwardKinematics(m, dm, m.assembly_q_tree.head(6));
  updateFramePlacements(m, dm);
  for (const char* f : {"leg1.frame_a1", "leg3.frame_a2", "leg6.frame_a2", "platform"})
    EXPECT_LT((dr.oMf[static_cast<size_t>(ref->model().frameId(f))].p -
               dm.oMf[static_cast<size_t>(m.frameId(f))].p)
                  .norm(),
              1e-12)
        << f;

  const ParallelVerification v = verifyParallelDesign(p, d, yaml);
  EXPECT_EQ(v.samples, p.sampleCount());
  EXPECT_EQ(v.closed, v.samples);
  EXPECT_LT(v.position_error, 1e-9);
  EXPECT_LT(v.orientation_error, 1e-9);
  EXPECT_LT(v.condition_error, 1e-8);
  EXPECT_TRUE(v.parallel_sign_constant);
  EXPECT_EQ(v.type2, 0);
  const ParallelEvaluation e = evaluateStewart(p, workspaceSamples(p), d);
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_NEAR(e.worst_condition, v.worst_condition, 1e-8 * v.worst_condition);
}

TEST(ParallelDesign, SearchFindsTheBruteForceOptimum) {
  // Two free variables (platform radius and separation) at the home pose and
  // a small box: the search's worst condition number is the smallest of a
  // 101 x 101 brute-force grid over the same ranges, up to the change of the
  // objective within one grid cell.
  const std::string design =
      "  base_radius: 0.5\n  platform_radius: [0.15, 0.45]\n  base_separation: 24\n"
      "  platform_separation: [20, 110]\n";
  const ParallelProblem p = loadParallelProblemString(
      pdtProblem(design,
                 "  center: [0, 0, 0.8]\n  half_extents: [0.03, 0.03, 0.02]\n"
                 "  samples: [2, 2, 2]\n"
                 "  orientation: {half_angles: [0, 0, 6], samples: [1, 1, 2]}\n",
                 "limits: {length_scale: 0.3}\nsearch: {grid: 5, starts: 3, tolerance: 1e-6}\n"),
      "p.yaml");
  const ParallelDesignResult r = runParallelDesign(p);
  ASSERT_TRUE(r.ok()) << r.failureMessage(p);
  const std::vector<WorkspaceSample> s = workspaceSamples(p);
  double brute = std::numeric_limits<double>::infinity(), cell = 0.0;
  const int n = 101;
  std::vector<double> grid(static_cast<size_t>(n) * static_cast<size_t>(n));
  const auto at = [&](int i, int j) -> double& {
    return grid[static_cast<size_t>(i) * static_cast<size_t>(n) + static_cast<size_t>(j)];
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const StewartDesign d{0.5, 0.15 + 0.30 * i / (n - 1), 24 * kPdtDeg,
                            (20 + 90.0 * j / (n - 1)) * kPdtDeg, 0};
      const ParallelEvaluation e = evaluateStewart(p, s, d);
      const double w = e.feasible ? e.worst_condition : std::numeric_limits<double>::infinity();
      at(i, j) = w;
      brute = std::min(brute, w);
    }
  // The largest change of the objective between neighbouring grid points
  // near the brute-force minimum bounds how far the grid's minimum may be above
  // the true one.
  for (int i = 1; i < n; ++i)
    for (int j = 1; j < n; ++j) {
      const double w = at(i, j);
      if (!(w < brute * 1.05)) continue;
      for (const double o : {at(i - 1, j), at(i, j - 1)})
        if (std::isfinite(o)) cell = std::max(cell, std::abs(w - o));
    }
  ASSERT_TRUE(std::isfinite(brute));
  RecordProperty("search", std::to_string(r.evaluation.worst_condition));
  RecordProperty("brute_force", std::to_string(brute));
  RecordProperty("cell", std::to_string(cell));
  EXPECT_LE(r.evaluation.worst_condition, brute + 1e-9) << "the search misses the optimum";
  EXPECT_GE(r.evaluation.worst_condition, brute - cell)
      << "below the brute force by more than a cell";
  EXPECT_GT(r.evaluations, 25u);
  EXPECT_DOUBLE_EQ(r.best.base_radius, 0.5);
}

TEST(ParallelDesign, WorkspaceTooLargeForTheStrokesNamesThePose) {
  const ParallelProblem p = loadParallelProblemString(
      pdtProblem("  base_radius: [0.4, 0.6]\n  platform_radius: [0.2, 0.35]\n"
                 "  base_separation: [10, 50]\n  platform_separation: [20, 100]\n",
                 "  center: [0, 0, 0.8]\n  half_extents: [0.05, 0.05, 0.4]\n"
                 "  samples: [2, 2, 3]\n"),
      "p.yaml");
  const ParallelDesignResult r = runParallelDesign(p);
  EXPECT_FALSE(r.ok());
  const std::string m = r.failureMessage(p);
  EXPECT_NE(m.find("p.yaml:9: no design"), std::string::npos) << m;
  EXPECT_NE(m.find("pose "), std::string::npos) << m;
  EXPECT_NE(m.find("module 'LA'"), std::string::npos) << m;
  EXPECT_TRUE(m.find("longer than") != std::string::npos ||
              m.find("shorter than") != std::string::npos)
      << m;
  // The pose named is one of the box's: its leg length is outside the stroke.
  const std::vector<WorkspaceSample> s = workspaceSamples(p);
  ASSERT_GE(r.evaluation.failed_sample, 0);
  double L[6];
  stewartLegLengths(stewartGeometry(r.best),
                    s[static_cast<size_t>(r.evaluation.failed_sample)].pose, L);
  EXPECT_TRUE(*std::min_element(L, L + 6) < 0.65 || *std::max_element(L, L + 6) > 1.1);
}

TEST(ParallelDesign, BoxAcrossATypeTwoSingularityIsRejected) {
  // models/stewart.yaml's geometry turned about the vertical: singular at a
  // yaw of 90 deg (the determinant changes sign there). A yaw range of 65 to
  // 95 deg sampled at its two ends has no singular sample, yet the box
  // crosses the singular surface: rejected. 60 to 85 deg is accepted.
  const std::string strokes = "  - {name: LA, min: 0.3, max: 2.0}\n";
  auto problem = [&](double center_yaw, double half) {
    std::string t = pdtProblem(kPdtFixed,
                               "  center: [0, 0, 0.8]\n"
                               "  orientation: {center: [0, 0, " +
                                   std::to_string(center_yaw) + "], half_angles: [0, 0, " +
                                   std::to_string(half) + "], samples: [1, 1, 2]}\n",
                               "limits: {max_condition: 1e6, length_scale: 0.3}\n");
    t.replace(t.find("  - {name: LA, min: 0.65, max: 1.1}\n"), 36, strokes);
    return loadParallelProblemString(t, "p.yaml");
  };
  const StewartDesign d{0.5, 0.3, 24 * kPdtDeg, 96 * kPdtDeg, 0};
  const ParallelProblem crossing = problem(80, 15);
  const ParallelEvaluation e = evaluateStewart(crossing, workspaceSamples(crossing), d);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.det_sign, 0);
  EXPECT_LT(e.worst_condition, 1e6);  // no sample is singular itself
  EXPECT_NE(e.reason.find("type II singularity"), std::string::npos) << e.reason;
  const ParallelProblem before = problem(72.5, 12.5);
  const ParallelEvaluation ok = evaluateStewart(before, workspaceSamples(before), d);
  EXPECT_TRUE(ok.feasible) << ok.reason;

  // Independently, on the model: along the leg lengths from the 65 deg pose
  // to the 95 deg one the SingularityAnalyzer finds a type II singularity,
  // where the platform is turned by 90 deg.
  const std::string yaml = stewartModelYaml(crossing, d);
  const auto robot = loadYamlString(yaml, {}, "design.yaml");
  const Model& m = robot->model();
  SingularityOptions so;
  so.length_scale = 0.3;
  SingularityAnalyzer an(m, "platform", so);
  const StewartGeometry g = stewartGeometry(d);
  std::vector<VectorX> path;
  for (int k = 0; k <= 30; ++k) {
    const double yaw = (65.0 + k) * kPdtDeg;
    const Transform T = Transform::FromXyzRpy(Vector3(0, 0, 0.8), Vector3(0, 0, yaw));
    double L[6];
    stewartLegLengths(g, T, L);
    VectorX q(6);
    for (int j = 0; j < 6; ++j) {
      std::string leg = "leg";
      leg += std::to_string(j + 1);
      q(m.idx_q[static_cast<size_t>(m.jointId(leg))]) = L[j];
    }
    path.push_back(q);
  }
  const std::vector<SingularPoint> pts = findSingularitiesAlongPath(an, path);
  bool type2 = false;
  for (const SingularPoint& pt : pts) type2 = type2 || pt.type == SingularityType::Parallel;
  EXPECT_TRUE(type2) << pts.size() << " singular points";
}

TEST(ParallelDesign, BestDesignRecheckedOnTheWrittenModel) {
  ParallelProblem p = loadParallelProblem(test::sourcePath("models/design/stewart_problem.yaml"));
  p.position_samples = {{2, 2, 2}};
  p.orientation_samples = {{2, 2, 2}};
  p.grid = 3;
  const ParallelDesignResult r = runParallelDesign(p);
  ASSERT_TRUE(r.ok()) << r.failureMessage(p);
  EXPECT_LE(r.evaluation.worst_condition, p.max_condition);
  const ParallelVerification v = verifyParallelDesign(p, r.best, stewartModelYaml(p, r.best));
  EXPECT_EQ(v.closed, p.sampleCount());
  EXPECT_LT(v.position_error, 1e-9);
  EXPECT_LT(v.orientation_error, 1e-9);
  EXPECT_LT(v.condition_error, 1e-8);
  EXPECT_TRUE(v.parallel_sign_constant);
  EXPECT_EQ(v.type2, 0);
  // The written model's strokes hold every sample's leg lengths.
  const auto robot = loadYamlString(stewartModelYaml(p, r.best), {}, "best.yaml");
  const Model& m = robot->model();
  const StewartGeometry g = stewartGeometry(r.best);
  for (const WorkspaceSample& s : workspaceSamples(p)) {
    double L[6];
    stewartLegLengths(g, s.pose, L);
    for (int k = 0; k < 6; ++k) {
      std::string leg = "leg";
      leg += std::to_string(k + 1);
      const JointLimits& lim = m.limits[static_cast<size_t>(m.jointId(leg))];
      EXPECT_GE(L[k], lim.lower);
      EXPECT_LE(L[k], lim.upper);
    }
  }
}

TEST(ParallelDesign, SameAnswerForOneAndTwoThreads) {
  ParallelProblem p = loadParallelProblem(test::sourcePath("models/design/stewart_problem.yaml"));
  p.position_samples = {{2, 2, 2}};
  p.orientation_samples = {{2, 1, 2}};
  p.grid = 3;
  ParallelDesignOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const ParallelDesignResult a = runParallelDesign(p, one), b = runParallelDesign(p, two);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.best.actuator, b.best.actuator);
  EXPECT_EQ(a.best.base_radius, b.best.base_radius);
  EXPECT_EQ(a.best.platform_radius, b.best.platform_radius);
  EXPECT_EQ(a.best.base_separation, b.best.base_separation);
  EXPECT_EQ(a.best.platform_separation, b.best.platform_separation);
  EXPECT_EQ(a.evaluation.worst_condition, b.evaluation.worst_condition);
}

TEST(ParallelDesign, VerticalLegsAreSingular) {
  // Equal radii and separations: at home every leg is vertical, the six leg
  // lines meet the line at infinity of the horizontal plane and the platform
  // can turn about z and move in x-y at fixed leg lengths (rank 3): the
  // closed form's condition number is unbounded and the design infeasible,
  // and the library refuses the written model: its loops are singular at the
  // assembly configuration (home).
  const ParallelProblem p = loadParallelProblemString(
      pdtProblem("  base_radius: 0.4\n  platform_radius: 0.4\n  base_separation: 30\n"
                 "  platform_separation: 30\n",
                 "  center: [0, 0, 0.8]\n", "limits: {length_scale: 0.3}\n"),
      "p.yaml");
  const StewartDesign d{0.4, 0.4, 30 * kPdtDeg, 30 * kPdtDeg, 0};
  const ParallelEvaluation e = evaluateStewart(p, workspaceSamples(p), d);
  EXPECT_FALSE(e.feasible);
  EXPECT_GT(e.worst_condition, 1e12);
  EXPECT_NE(e.reason.find("pose 1"), std::string::npos) << e.reason;
  try {
    (void)loadYamlString(stewartModelYaml(p, d), {}, "vertical.yaml");
    ADD_FAILURE() << "the vertical-leg model loaded";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("is singular at this configuration"), std::string::npos)
        << err.what();
  }
}
