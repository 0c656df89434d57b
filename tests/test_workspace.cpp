// Workspace sampling (sampleWorkspace), checked against closed forms:
//  - a planar 2R arm reaches the annulus between |l1 - l2| and l1 + l2: its
//    area to 1 % at the default resolution, and closer as the resolution
//    doubles; its bounding box the annulus's square;
//  - a single revolute joint sweeps a circle (dimension 1), a prismatic
//    joint with limits a segment;
//  - the same seed gives bitwise the same result on 1 and 2 threads;
//  - bad input: unknown frame, a frame no joint moves, zero samples, a
//    prismatic joint without limits; an empty workspace is valid.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "modyn/analysis/workspace.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/load.hpp"
#include "modyn/io/yaml_model.hpp"
#include "support/sanitizers.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

const Model& loadTwoR() {
  static const std::unique_ptr<Manipulator> m =
      loadModel(test::sourcePath("tests/data/yaml/workspace_2r.yaml"));
  return m->model();
}

// A one-joint model: `joint` is the YAML of the joint, the tip 0.4 m along x.
std::unique_ptr<Manipulator> oneJoint(const std::string& joint) {
  return loadYamlString("name: one_joint\ncomponents:\n  - {name: base, type: base}\n  - " + joint +
                        "\n  - {name: l, type: link, placement: {xyz: [0.4, 0, 0]}, mass: 1,"
                        " inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}\n"
                        "connect:\n  - [base, j, l]\n");
}

constexpr double kTwoRArea = std::numbers::pi * (0.8 * 0.8 - 0.2 * 0.2);

}  // namespace

TEST(Workspace, TwoRArmAreaIsTheAnnulus) {
  const Model& model = loadTwoR();
  // The default samples (5 times fewer under the sanitizers).
  WorkspaceOptions o;
  o.samples = test::releaseOr<std::size_t>(o.samples, 200'000);
  const WorkspaceResult r = sampleWorkspace(model, "tip", o);
  EXPECT_EQ(r.dimension, 2);
  EXPECT_EQ(r.samples, o.samples);
  EXPECT_EQ(r.reached, r.samples);
  EXPECT_EQ(r.volume, 0.0);
  EXPECT_NEAR(r.area, kTwoRArea, 0.01 * kTwoRArea)
      << "coarse " << r.measure_coarse << " fine " << r.measure_fine;
  // The estimate's stated uncertainty covers its actual error.
  EXPECT_LE(std::abs(r.area - kTwoRArea), r.uncertainty);
  // The annulus's square, to the sampling's resolution of its edge.
  EXPECT_NEAR(r.bounding_box_min.x(), -0.8, 1e-3);
  EXPECT_NEAR(r.bounding_box_max.y(), 0.8, 1e-3);
  EXPECT_NEAR(r.bounding_box_min.z(), 0.0, 1e-12);
  EXPECT_NEAR(r.bounding_box_max.z(), 0.0, 1e-12);
  // The grid lies in the xy plane, 64 cells along x and y and two of margin
  // on each side.
  EXPECT_EQ(r.grid.nz, 1);
  EXPECT_EQ(r.grid.nx, 68);
  EXPECT_EQ(r.grid.ny, 68);
  EXPECT_NEAR(r.grid.center(0, 0, 0).z(), 0.0, 1e-12);
  EXPECT_NEAR(r.grid.axes.col(2).cwiseAbs().z(), 1.0, 1e-12);
  // The annulus's hole is not reached: the cell at the centre is empty, one
  // at r = 0.5 is.
  const Vector3 centre_local =
      r.grid.axes.transpose() * (Vector3::Zero() - r.grid.origin) / r.grid.cell;
  EXPECT_FALSE(
      r.grid.reached(static_cast<int>(centre_local.x()), static_cast<int>(centre_local.y()), 0));
  EXPECT_TRUE(r.grid.reached(static_cast<int>(centre_local.x() + 0.5 / r.grid.cell),
                             static_cast<int>(centre_local.y()), 0));
}

TEST(Workspace, TwoRArmCellsCarryTheClosedFormManipulability) {
  // The tip's position Jacobian has |det| = l1 l2 |sin q2|, and at radius r
  // cos q2 = (r^2 - l1^2 - l2^2) / (2 l1 l2): the manipulability at a cell's
  // centre, up to its change across the cell (|dm/dr| < 0.45 m for
  // 0.3 <= r <= 0.7, over a half diagonal of 0.018 m).
  const Model& model = loadTwoR();
  WorkspaceOptions o;
  o.samples = 200'000;
  const WorkspaceResult r = sampleWorkspace(model, "tip", o);
  ASSERT_EQ(r.cell_manipulability.size(), r.grid.count.size());
  int checked = 0;
  for (int j = 0; j < r.grid.ny; ++j)
    for (int i = 0; i < r.grid.nx; ++i) {
      const double radius = r.grid.center(i, j, 0).norm();
      const double value = r.cell_manipulability[r.grid.index(i, j, 0)];
      if (!r.grid.reached(i, j, 0)) {
        EXPECT_TRUE(std::isnan(value));
        continue;
      }
      if (radius < 0.3 || radius > 0.7) continue;
      const double c2 = (radius * radius - 0.25 - 0.09) / 0.3;
      EXPECT_NEAR(value, 0.15 * std::sqrt(1.0 - c2 * c2), 0.45 * 0.018) << "cell at r = " << radius;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  EXPECT_NEAR(r.manipulability.max, 0.15, 1e-3);  // where q2 = pi/2
  EXPECT_LT(r.manipulability.min, 0.01);          // near the boundary circles
  EXPECT_GT(r.manipulability.count, 10'000u);
}

TEST(Workspace, TwoRArmAreaConvergesAsTheResolutionDoubles) {
  const Model& model = loadTwoR();
  double last = std::numeric_limits<double>::infinity();
  for (int m : {16, 32, 64}) {
    WorkspaceOptions o;
    o.resolution = m;
    o.samples = test::releaseOr<std::size_t>(o.samples, 200'000);
    const WorkspaceResult r = sampleWorkspace(model, "tip", o);
    const double error = std::abs(r.area - kTwoRArea);
    std::printf(
        "2R arm, M = %d: %.6f m^2 (annulus %.6f, relative error %.1e), cells %.6f at M and %.6f at "
        "2M\n",
        m, r.area, kTwoRArea, error / kTwoRArea, r.measure_coarse, r.measure_fine);
    EXPECT_LT(error, last) << "resolution " << m;
    // The raw cell counts overestimate (partly filled boundary cells) and the
    // finer one less.
    EXPECT_GT(r.measure_coarse, r.measure_fine);
    EXPECT_GT(r.measure_fine, kTwoRArea);
    last = error;
  }
}

TEST(Workspace, SameSeedSameResultOnOneAndTwoThreads) {
  const Model& model = loadTwoR();
  WorkspaceOptions o;
  o.samples = 100'000;
  o.threads = 1;
  const WorkspaceResult a = sampleWorkspace(model, "tip", o);
  o.threads = 2;
  const WorkspaceResult b = sampleWorkspace(model, "tip", o);
  EXPECT_EQ(a.threads, 1);
  EXPECT_EQ(b.threads, 2);
  EXPECT_EQ(a.area, b.area);
  EXPECT_EQ(a.grid.count, b.grid.count);
  EXPECT_EQ(a.bounding_box_min, b.bounding_box_min);
  EXPECT_EQ(a.bounding_box_max, b.bounding_box_max);
  // The phases' wall times are each part of the whole.
  for (const WorkspaceResult* w : {&a, &b}) {
    const WorkspaceResult::PhaseSeconds& ph = w->phase_seconds;
    EXPECT_GT(ph.sampling, 0.0);
    EXPECT_GT(ph.manipulability, 0.0);
    EXPECT_GE(ph.binning, 0.0);
    EXPECT_GE(ph.expansion, 0.0);
    EXPECT_LE(ph.sampling + ph.binning + ph.expansion + ph.manipulability, w->seconds);
  }
  o.seed = 2;  // and another seed gives other samples
  const WorkspaceResult c = sampleWorkspace(model, "tip", o);
  EXPECT_NE(a.grid.count, c.grid.count);
}

TEST(Workspace, OneJointSweepsACurveOrASegment) {
  // A revolute joint with limits [0, pi/2]: a quarter circle of radius 0.4.
  const auto arc =
      oneJoint("{name: j, type: revolute, axis: z, limits: {lower: 0, upper: 1.5707963267948966}}");
  WorkspaceOptions o;
  o.samples = 20'000;
  const WorkspaceResult r = sampleWorkspace(arc->model(), "l", o);
  EXPECT_EQ(r.dimension, 2);  // a curve spans a plane ...
  EXPECT_NEAR(r.bounding_box_min.x(), 0.0, 1e-4);
  EXPECT_NEAR(r.bounding_box_max.x(), 0.4, 1e-8);
  EXPECT_NEAR(r.bounding_box_max.y(), 0.4, 1e-4);
  // ... and has no area: the cells along it cover a band a cell wide, which
  // the extrapolation halves with each doubling, to nearly nothing.
  EXPECT_LT(r.area, 0.1 * r.measure_fine);
  // A prismatic joint along x from -0.1 to 0.2 m: a segment, dimension 1.
  const auto slide =
      oneJoint("{name: j, type: prismatic, axis: x, limits: {lower: -0.1, upper: 0.2}}");
  const WorkspaceResult s = sampleWorkspace(slide->model(), "l", o);
  EXPECT_EQ(s.dimension, 1);
  EXPECT_EQ(s.volume, 0.0);
  EXPECT_EQ(s.area, 0.0);
  EXPECT_NEAR(s.bounding_box_min.x(), 0.3, 1e-4);
  EXPECT_NEAR(s.bounding_box_max.x(), 0.6, 1e-4);
  EXPECT_EQ(s.bounding_box_min.y(), 0.0);
}

TEST(Workspace, PrismaticJointWithoutLimitsAsksForLimits) {
  const auto slide = oneJoint("{name: j, type: prismatic, axis: x}");
  try {
    sampleWorkspace(slide->model(), "l");
    ADD_FAILURE() << "no error";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'j'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("give it lower and upper limits"), std::string::npos)
        << e.what();
  }
}

TEST(Workspace, EverySampleBeyondAPassiveLimitIsAnEmptyWorkspace) {
  // The slider-crank's slider stays within [-0.4, -0.2] m; limits of
  // [0.5, 0.6] m leave nothing reachable.
  std::string text = R"(name: limited_slider_crank
components:
  - {name: base, type: base}
  - {name: crank_joint, type: revolute, axis: y}
  - {name: crank, type: link, placement: {xyz: [0.1, 0, 0]}, mass: 0.5, com: [0.05, 0, 0],
     inertia: {ixx: 0.0001, iyy: 0.0005, izz: 0.0005}}
  - {name: guide, type: fixed}
  - {name: slider_joint, type: prismatic, axis: x, mode: dependent, limits: {lower: LOWER, upper: UPPER}}
  - {name: slider, type: link, mass: 0.3, inertia: {ixx: 0.0002, iyy: 0.0002, izz: 0.0002}}
  - {name: rod, type: connecting_rod, length: 0.3}
connect:
  - [base, crank_joint, crank, rod.frame_a1]
  - [base, guide, slider_joint, slider, rod.frame_a2]
)";
  auto model_with = [&](const std::string& lower, const std::string& upper) {
    std::string t = text;
    t.replace(t.find("LOWER"), 5, lower);
    t.replace(t.find("UPPER"), 5, upper);
    return loadYamlString(t, {}, "slider_crank");
  };
  WorkspaceOptions o;
  o.samples = 10'000;
  const auto wide = model_with("-1", "1");
  const WorkspaceResult all = sampleWorkspace(wide->model(), "slider", o);
  EXPECT_EQ(all.reached, o.samples);
  EXPECT_EQ(all.dimension, 1);
  EXPECT_NEAR(all.bounding_box_min.x(), -0.4, 1e-4);
  EXPECT_NEAR(all.bounding_box_max.x(), -0.2, 1e-4);
  // Half the crank's turn puts the slider beyond -0.3 m.
  const auto half = model_with("-1", "-0.3");
  const WorkspaceResult h = sampleWorkspace(half->model(), "slider", o);
  EXPECT_GT(h.limit_violations, 0u);
  EXPECT_EQ(h.reached + h.limit_violations, o.samples);
  EXPECT_LE(h.bounding_box_max.x(), -0.3);
  const auto none = model_with("0.5", "0.6");
  const WorkspaceResult e = sampleWorkspace(none->model(), "slider", o);
  EXPECT_EQ(e.reached, 0u);
  EXPECT_EQ(e.limit_violations, o.samples);
  EXPECT_EQ(e.dimension, 0);
  EXPECT_EQ(e.volume, 0.0);
  EXPECT_EQ(e.area, 0.0);
  EXPECT_TRUE(e.bounding_box_min.allFinite());
}

TEST(Workspace, BadInput) {
  const Model& model = loadTwoR();
  EXPECT_THROW(sampleWorkspace(model, "no_such_frame"), ArgumentError);
  WorkspaceOptions zero;
  zero.samples = 0;
  EXPECT_THROW(sampleWorkspace(model, "tip", zero), ArgumentError);
  WorkspaceOptions coarse;
  coarse.resolution = 0;
  EXPECT_THROW(sampleWorkspace(model, "tip", coarse), ArgumentError);
  // The base frame: no joint moves it.
  try {
    sampleWorkspace(model, "base");
    ADD_FAILURE() << "no error";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("no joint moves frame 'base'"), std::string::npos)
        << e.what();
  }
}
