// The YAML model format: every component type and parameter form against the
// same robot built from C++ components; every error case with its file:line
// message; the example models against the URDF loader, the Pinocchio reference
// values and finite differences; closed-loop descriptions that parse.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "modyn/io/load.hpp"
#include "modyn/io/urdf.hpp"
#include "modyn/io/yaml_model.hpp"
#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

#define EXPECT_HAS(msg, part) \
  EXPECT_NE(std::string(msg).find(part), std::string::npos) << "message: " << (msg)

// The message of the ParseError that loading `text` as "t.yaml" throws ("" if none).
std::string parseError(const std::string& text, const YamlOptions& o = {}) {
  try {
    loadYamlString(text, o, "t.yaml");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

// Expect a ParseError at `line` whose message contains `part`.
void expectError(const std::string& text, int line, const std::string& part) {
  const std::string msg = parseError(text);
  SCOPED_TRACE(text);
  ASSERT_FALSE(msg.empty()) << "no error";
  const std::string where = line > 0 ? "t.yaml:" + std::to_string(line) + ": " : "t.yaml: ";
  EXPECT_EQ(msg.rfind(where, 0), 0u) << "expected it to start with '" << where << "': " << msg;
  EXPECT_HAS(msg, part);
}

// A small valid model to break in the error tests; line numbers are 1-based.
const char* kPendulum = R"(name: pendulum
components:
  - {name: base, type: base}
  - {name: r1, type: revolute, axis: y}
  - {name: arm, type: link, placement: {xyz: [0, 0, -1]}, mass: 1, com: [0, 0, -0.5], inertia: {ixx: 0.1, iyy: 0.1, izz: 0.01}}
connect:
  - [base, r1, arm]
)";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

MatrixX rowMajor(const nlohmann::json& a, int rows, int cols) {
  MatrixX m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = a.at(static_cast<size_t>(i * cols + j)).get<double>();
  return m;
}

// ---------------------------------------------------------------------------
// Parsing: the text twin of the C++ description

TEST(YamlModel, PendulumParses) {
  auto robot = loadYamlString(kPendulum);
  const Model& m = robot->model();
  EXPECT_EQ(m.name, "pendulum");
  EXPECT_EQ(m.nv, 1);
  EXPECT_EQ(m.joint_type[1], JointType::RevoluteY);
  EXPECT_DOUBLE_EQ(m.totalMass(), 1.0);
  Data d(m);
  // Hanging arm at q = pi/2 about y: the tip swings to -x.
  const Transform& T = framePlacement(m, d, VectorX::Constant(1, M_PI / 2), m.frameId("arm"));
  EXPECT_LT((T.p - Vector3(-1, 0, 0)).norm(), 1e-15);
}

// `offset:` is the joint's zero offset: the arm turns by q + offset.
TEST(YamlModel, JointOffset) {
  auto robot = loadYamlString(replaced(kPendulum, "axis: y", "axis: y, offset: 0.25"));
  const Model& m = robot->model();
  EXPECT_EQ(static_cast<Joint*>(robot->find("r1"))->offset(), 0.25);
  auto plain = loadYamlString(kPendulum);
  Data d(m), d0(plain->model());
  const Transform& T = framePlacement(m, d, VectorX::Constant(1, 0.5), m.frameId("arm"));
  EXPECT_TRUE(T.isApprox(
      framePlacement(plain->model(), d0, VectorX::Constant(1, 0.75), plain->model().frameId("arm")),
      1e-15));
  expectError(replaced(kPendulum, "axis: y", "axis: y, offset: left"), 4,
              "revolute 'r1' 'offset' must be a number, got 'left'");
}

// Every component type and parameter form, compared with the same robot written
// in C++ components: same frames at random configurations, same body inertias,
// joint kinds, axes, pitches and limits.
TEST(YamlModel, EveryComponentMatchesItsCppTwin) {
  const std::string text = R"(
name: everything
components:
  - {name: base, type: base, placement: {xyz: [0.1, 0.2, 0.3], rpy: [0.1, -0.2, 0.3]}}
  - {name: float, type: free_flyer}
  - {name: off, type: fixed, placement: {xyz: [0, 0, 0.5], quaternion: {x: 0, y: 0, z: 0.6, w: 0.8}}}
  - name: r1
    type: revolute
    axis: [1, 2, 2]
    limits: {lower: -1, upper: 1.5, velocity: 2, effort: 30}
  - name: l1
    type: link
    placement: {xyz: [0.3, 0, 0], rotation: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}
    mass: 2.0
    com: [0.1, 0.01, 0.02]
    inertia: [0.02, 0.001, 0.002, 0.03, 0.003, 0.025]
    ports:
      side: {xyz: [0.1, 0.2, 0], quaternion: [0.6, 0, 0, 0.8]}
      top: {rotation: [1, 0, 0, 0, 0, -1, 0, 1, 0]}
  - {name: p1, type: prismatic, axis: -z, limits: {lower: -0.2, upper: .inf}}
  - {name: s1, type: screw, axis: x, pitch: 0.01}
  - {name: ball, type: spherical, mode: driven}
  - {name: l2, type: link, placement: {xyz: [0, 0.2, 0]}, mass: 1.0, inertia: {ixx: 0.01, iyy: 0.02, izz: 0.015, ixy: 0.001}}
  - {name: tool, type: body, mass: 0.5, com: [0, 0, 0.05], inertia: {ixx: 0.001, iyy: 0.001, izz: 0.001}}
  - {name: r2, type: revolute, axis: -y, mode: driven}
  - {name: l3, type: link, placement: {xyz: [0.05, 0, 0]}}
connect:
  - [base, float, off, r1, l1, p1, s1, ball, l2, tool]
  - [l1.side, r2, l3]
  - [l1.top, l3.frame_a]
)";
  // l3 has two parents above (l1.side via r2 and l1.top): an error. Fix the text
  // to the intended tree by dropping the last chain.
  EXPECT_HAS(parseError(text), "frame_a is connected to 2 parents");
  auto robot = loadYamlString(replaced(text, "  - [l1.top, l3.frame_a]\n", ""));
  const Model& m = robot->model();

  Manipulator twin("everything");
  auto& base = twin.add<Base>(
      "base", Transform::FromXyzRpy(Vector3(0.1, 0.2, 0.3), Vector3(0.1, -0.2, 0.3)));
  auto& ff = twin.add<FreeFlyerJoint>("float");
  auto& off = twin.add<FixedJoint>(
      Transform(Eigen::Quaterniond(0.8, 0, 0, 0.6).toRotationMatrix(), Vector3(0, 0, 0.5)), "off");
  auto& r1 = twin.add<RevoluteJoint>(Vector3(1, 2, 2), DRIVEN, "r1");
  r1.setLimits({-1, 1.5, 2, 30});
  Matrix3 Rz;
  Rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  auto& l1 = twin.add<Link>(Transform(Rz, Vector3(0.3, 0, 0)), 2.0, Vector3(0.1, 0.01, 0.02),
                            Inertia::Tensor(0.02, 0.001, 0.002, 0.03, 0.003, 0.025), "l1");
  auto& side = l1.addPort("side", Transform(Eigen::Quaterniond(0.8, 0.6, 0, 0).toRotationMatrix(),
                                            Vector3(0.1, 0.2, 0)));
  Matrix3 Rx;
  Rx << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  l1.addPort("top", Transform::Rotation(Rx));
  auto& p1 = twin.add<PrismaticJoint>(Vector3(0, 0, -1), DRIVEN, "p1");
  p1.setLimits({-0.2, std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
  auto& s1 = twin.add<ScrewJoint>(Axis::X, 0.01, "s1");
  auto& ball = twin.add<SphericalJoint>("ball");
  auto& l2 = twin.add<Link>(Transform::Translation(Vector3(0, 0.2, 0)), 1.0, Vector3::Zero(),
                            Inertia::Tensor(0.01, 0.001, 0, 0.02, 0, 0.015), "l2");
  auto& tool = twin.add<Body>(0.5, Vector3(0, 0, 0.05), Matrix3::Identity() * 0.001, "tool");
  auto& r2 = twin.add<RevoluteJoint>(Vector3(0, -1, 0), DRIVEN, "r2");
  auto& l3 = twin.add<Link>(Transform::Translation(Vector3(0.05, 0, 0)), MassProperties{}, "l3");
  connect(base.frame_b, ff.frame_a);
  connect(ff.frame_b, off.frame_a);
  connect(off.frame_b, r1.frame_a);
  connect(r1.frame_b, l1.frame_a);
  connect(l1.frame_b, p1.frame_a);
  connect(p1.frame_b, s1.frame_a);
  connect(s1.frame_b, ball.frame_a);
  connect(ball.frame_b, l2.frame_a);
  connect(l2.frame_b, tool.frame_a);
  connect(side, r2.frame_a);
  connect(r2.frame_b, l3.frame_a);
  connect(twin, base);
  twin.init();
  const Model& t = twin.model();

  ASSERT_EQ(m.nq, t.nq);
  ASSERT_EQ(m.nv, t.nv);
  ASSERT_EQ(m.nbodies, t.nbodies);
  EXPECT_EQ(m.jointNamesInOrder(), t.jointNamesInOrder());
  for (int b = 1; b < m.nbodies; ++b) {
    EXPECT_EQ(m.joint_type[b], t.joint_type[b]) << b;
    EXPECT_LT((m.axis[b] - t.axis[b]).norm(), 1e-15) << b;
    EXPECT_EQ(m.pitch[b], t.pitch[b]) << b;
    EXPECT_EQ(m.limits[b].lower, t.limits[b].lower) << b;
    EXPECT_EQ(m.limits[b].upper, t.limits[b].upper) << b;
    EXPECT_EQ(m.limits[b].velocity, t.limits[b].velocity) << b;
    EXPECT_EQ(m.limits[b].effort, t.limits[b].effort) << b;
    EXPECT_NEAR(m.inertia[b].mass, t.inertia[b].mass, 1e-15) << b;
    EXPECT_LT((m.inertia[b].com - t.inertia[b].com).norm(), 1e-15) << b;
    EXPECT_LT((m.inertia[b].I_com - t.inertia[b].I_com).norm(), 1e-15) << b;
  }
  ASSERT_EQ(m.frames.size(), t.frames.size());
  std::mt19937_64 rng(5);
  Data dm(m), dt(t);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = randomConfiguration(m, rng);
    forwardKinematics(m, dm, q);
    updateFramePlacements(m, dm);
    forwardKinematics(t, dt, q);
    updateFramePlacements(t, dt);
    for (size_t f = 0; f < t.frames.size(); ++f)
      EXPECT_TRUE(dm.oMf[m.frameId(t.frames[f].name)].isApprox(dt.oMf[f], 1e-14))
          << t.frames[f].name;
  }
  EXPECT_TRUE(m.hasFrame("l1.side"));
  EXPECT_TRUE(m.hasFrame("l1.top"));
}

// `spherical` and `free_flyer` take `mode` as the one-coordinate joints do, and
// nothing else of theirs.
TEST(YamlModel, SphericalAndFreeFlyerJoints) {
  const std::string ball =
      replaced(kPendulum, "{name: r1, type: revolute, axis: y}", "{name: r1, type: spherical}");
  auto robot = loadYamlString(ball);
  const Model& m = robot->model();
  ASSERT_EQ(m.nbodies, 2);
  EXPECT_EQ(m.joint_type[1], JointType::Spherical);
  EXPECT_EQ(m.nq, 4);
  EXPECT_EQ(m.nv, 3);
  EXPECT_NO_THROW(loadYamlString(replaced(ball, "spherical}", "spherical, mode: driven}")));
  expectError(replaced(ball, "spherical}", "spherical, mode: dependent}"), 4,
              "joint 'r1' is DEPENDENT but lies on no loop closed by a connecting rod");
  expectError(replaced(ball, "spherical}", "spherical, mode: dependant}"), 4,
              "spherical 'r1' 'mode' must be 'driven' or 'dependent', got 'dependant'");
  expectError(replaced(ball, "spherical}", "spherical, axis: y}"), 4,
              "unknown key 'axis' in spherical 'r1'");
  expectError(replaced(ball, "spherical}", "spherical, limits: {lower: -1}}"), 4,
              "unknown key 'limits' in spherical 'r1'");
  expectError(replaced(ball, "spherical}", "spherical, gear: {ratio: 2}}"), 4,
              "unknown key 'gear' in spherical 'r1'");
  const std::string flyer =
      replaced(kPendulum, "{name: r1, type: revolute, axis: y}", "{name: r1, type: free_flyer}");
  EXPECT_EQ(loadYamlString(replaced(flyer, "free_flyer}", "free_flyer, mode: driven}"))
                ->model()
                .joint_type[1],
            JointType::FreeFlyer);
  expectError(replaced(flyer, "free_flyer}", "free_flyer, mode: dependent}"), 4,
              "joint 'r1' is DEPENDENT but lies on no loop closed by a connecting rod");
  expectError(replaced(flyer, "free_flyer}", "free_flyer, mode: fixed}"), 4,
              "free_flyer 'r1' 'mode' must be 'driven' or 'dependent', got 'fixed'");
  // A mimic of a ball joint is refused where it is written.
  const std::string mimic =
      replaced(ball, "  - [base, r1, arm]\n", "  - [base, r1, arm, r2, tip]\n");
  expectError(replaced(mimic, "components:\n",
                       "components:\n  - {name: r2, type: revolute, axis: z, mimic: {joint: r1}}\n"
                       "  - {name: tip, type: link, mass: 1, inertia: {ixx: 0.1, iyy: 0.1, izz: "
                       "0.1}}\n"),
              3, "'r1' is not a revolute, prismatic or screw joint");
}

TEST(YamlModel, PlacementFormsAgree) {
  // One rotation in four spellings: rpy, nested and flat matrix, quaternion map and list.
  const Transform T = Transform::FromXyzRpy(Vector3(1, 2, 3), Vector3(0.3, -0.4, 1.1));
  const Eigen::Quaterniond q(T.R);
  auto fixedWith = [](const std::string& placement) {
    const std::string text =
        "components:\n  - {name: base, type: base}\n  - {name: f, type: fixed, placement: " +
        placement + "}\nconnect:\n  - [base, f]\n";
    auto robot = loadYamlString(text);
    Data d(robot->model());
    return framePlacement(robot->model(), d, VectorX(0), robot->model().frameId("f"));
  };
  char buf[1024];
  std::snprintf(buf, sizeof buf, "{xyz: [1, 2, 3], rpy: [0.3, -0.4, 1.1]}");
  EXPECT_TRUE(fixedWith(buf).isApprox(T, 1e-15));
  std::snprintf(buf, sizeof buf,
                "{xyz: [1, 2, 3], rotation: [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g], [%.17g, "
                "%.17g, %.17g]]}",
                T.R(0, 0), T.R(0, 1), T.R(0, 2), T.R(1, 0), T.R(1, 1), T.R(1, 2), T.R(2, 0),
                T.R(2, 1), T.R(2, 2));
  EXPECT_TRUE(fixedWith(buf).isApprox(T, 1e-15));
  std::snprintf(
      buf, sizeof buf,
      "{xyz: [1, 2, 3], rotation: [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]}",
      T.R(0, 0), T.R(0, 1), T.R(0, 2), T.R(1, 0), T.R(1, 1), T.R(1, 2), T.R(2, 0), T.R(2, 1),
      T.R(2, 2));
  EXPECT_TRUE(fixedWith(buf).isApprox(T, 1e-15));
  std::snprintf(buf, sizeof buf,
                "{xyz: [1, 2, 3], quaternion: {x: %.17g, y: %.17g, z: %.17g, w: %.17g}}", q.x(),
                q.y(), q.z(), q.w());
  EXPECT_TRUE(fixedWith(buf).isApprox(T, 1e-15));
  std::snprintf(buf, sizeof buf, "{xyz: [1, 2, 3], quaternion: [%.17g, %.17g, %.17g, %.17g]}",
                q.x(), q.y(), q.z(), q.w());
  EXPECT_TRUE(fixedWith(buf).isApprox(T, 1e-15));
  // Defaults: no placement, or only a translation.
  EXPECT_TRUE(fixedWith("{}").isApprox(Transform::Identity(), 0.0));
  EXPECT_TRUE(
      fixedWith("{xyz: [1, 2, 3]}").isApprox(Transform::Translation(Vector3(1, 2, 3)), 0.0));
}

TEST(YamlModel, Gravity) {
  const std::string moon =
      replaced(kPendulum, "name: pendulum\n", "name: pendulum\ngravity: [0, 0, -1.62]\n");
  EXPECT_EQ(loadYamlString(moon)->model().gravity, Vector3(0, 0, -1.62));
  EXPECT_EQ(loadYamlString(kPendulum)->model().gravity, Vector3(0, 0, -9.81));  // the default
  expectError(replaced(kPendulum, "name: pendulum\n", "name: pendulum\ngravity: -9.81\n"), 2,
              "'gravity' must be a list of 3 numbers [x, y, z], got '-9.81'");
}

TEST(YamlModel, LenientInertiaOnRequest) {
  // Breaks the triangle inequality (izz > ixx + iyy): rejected by default, a warning otherwise.
  const std::string bad = replaced(kPendulum, "izz: 0.01", "izz: 0.5");
  expectError(bad, 5, "link 'arm'");
  auto robot = loadYamlString(bad, YamlOptions{.strict_inertia = false});
  ASSERT_EQ(robot->model().warnings.size(), 1u);
  EXPECT_HAS(robot->model().warnings[0], "link 'arm'");
}

TEST(YamlModel, LoadFromFileAndByExtension) {
  const std::string path = test::sourcePath("models/ur5.yaml");
  EXPECT_EQ(loadYaml(path)->model().nv, 6);
  EXPECT_EQ(loadModel(path)->model().nv, 6);
  try {
    loadYaml("/nonexistent/robot.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_HAS(e.what(), "/nonexistent/robot.yaml: cannot open the file");
  }
}

// A file path for a test's own scratch file, removed again by the test.
std::string scratchPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("modyn_test_yaml_" + name)).string();
}

std::string loadFileError(const std::string& path) {
  try {
    loadModel(path);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlModel, FileReadingErrorsSayWhatThePathIs) {
  EXPECT_EQ(loadFileError("/nonexistent/robot.yaml"),
            "/nonexistent/robot.yaml: cannot open the file: it does not exist");
  const std::string dir = scratchPath("dir.yaml");
  std::filesystem::create_directories(dir);
  EXPECT_EQ(loadFileError(dir), dir + ": is a directory; give the path of a model file inside it");
  // Without a model-file extension, too (it was "unknown model file type").
  const std::string plain_dir = scratchPath("plain_dir");
  std::filesystem::create_directories(plain_dir);
  EXPECT_EQ(loadFileError(plain_dir),
            plain_dir + ": is a directory; give the path of a model file inside it");
  // A binary file was read as YAML up to its first NUL byte: "the file is empty".
  const std::string bin = scratchPath("binary.yaml");
  {
    std::ofstream out(bin, std::ios::binary);
    out << std::string("\0\x01\x02ELF", 6) << "name: x\n";
  }
  EXPECT_EQ(loadFileError(bin),
            bin + ": is a binary file, not text (byte 0 is NUL); give a YAML or URDF model file");
  std::filesystem::remove(bin);
  std::filesystem::remove(dir);
  std::filesystem::remove(plain_dir);
}

// ---------------------------------------------------------------------------
// Errors: each with its file:line and what would be valid

TEST(YamlErrors, SyntaxError) {
  expectError("components:\n  - {name: base, type: base\n  - [a, b]\n", 3, "YAML error");
  expectError("name: x\ncomponents: [\n", 3, "YAML error");
  expectError("", 0, "the file is empty");
  expectError("- just\n- a list\n", 1, "the model must be a mapping");
}

// One rule per value (src/io/yaml_values.cpp), the same in the module catalogue
// (tests/test_modular_errors.cpp, SharedValueRules).
TEST(YamlErrors, ValueRules) {
  // A zero axis: anything not longer than 1e-9.
  expectError(replaced(kPendulum, "axis: y", "axis: [1e-10, 0, 0]"), 4,
              "revolute 'r1' 'axis' has zero length");
  EXPECT_EQ(parseError(replaced(kPendulum, "axis: y", "axis: [1e-8, 0, 0]")), "");
  expectError(replaced(kPendulum, "mass: 1,", "mass: -0.5,"), 5,
              "link 'arm' 'mass' must be >= 0 kg, got '-0.5'");
  EXPECT_EQ(parseError(replaced(
                kPendulum, "mass: 1, com: [0, 0, -0.5], inertia: {ixx: 0.1, iyy: 0.1, izz: 0.01}",
                "mass: 0")),
            "");
}

// A quoted scalar is text: where a number is expected it is refused, not read
// as the number it spells.
TEST(YamlErrors, QuotedNumbersAreRefused) {
  expectError(
      replaced(kPendulum, "mass: 1,", "mass: \"1\","), 5,
      "link 'arm' 'mass' must be a number, got the quoted text '1'; write numbers without quotes");
  expectError(replaced(kPendulum, "mass: 1,", "mass: '1',"), 5,
              "link 'arm' 'mass' must be a number, got the quoted text '1'");
  expectError(replaced(kPendulum, "{xyz: [0, 0, -1]}", "{xyz: [0, 0, \"-1\"]}"), 5,
              "link 'arm' 'placement' 'xyz' entry must be a number, got the quoted text '-1'");
  expectError(replaced(kPendulum, "axis: y", "axis: y, limits: {lower: \"-1\", upper: 1}"), 4,
              "revolute 'r1' 'limits' 'lower' must be a number, got the quoted text '-1'");
  // Quoted words stay words.
  EXPECT_EQ(parseError(replaced(kPendulum, "axis: y", "axis: \"y\"")), "");
}

// yaml-cpp 0.7 stops at about 500 levels with "bad file"; the reader checks
// first (kMaxYamlDepth = 400) and says what is wrong.
TEST(YamlErrors, DeepNestingIsRefusedWithItsDepth) {
  const auto flow = [](int levels) {
    return "name: x\ngravity: " + std::string(static_cast<size_t>(levels) - 1, '[') +
           std::string(static_cast<size_t>(levels) - 1, ']') + "\n";
  };
  // gravity: at depth 2 in the top mapping; levels counts the mapping too.
  expectError(
      flow(401), 2,
      "lists and mappings are nested more than 400 levels deep here; at most 400 levels are read");
  expectError(
      flow(1500), 2,
      "lists and mappings are nested more than 400 levels deep here; at most 400 levels are read");
  expectError(flow(400), 2,
              "'gravity' must be a list of 3 numbers");  // read, then refused as a gravity
  std::string block;
  for (int i = 0; i < 450; ++i) block += std::string(static_cast<size_t>(i), ' ') + "k:\n";
  expectError(block, 401, "nested more than 400 levels deep here");
  std::string seq = "components:\n";
  for (int i = 0; i < 420; ++i) seq += "- ";
  seq += "1\n";
  expectError(seq, 2, "nested more than 400 levels deep here");
  // Brackets in quotes and comments do not count.
  expectError("name: x # " + std::string(500, '[') + "\ngravity: '" + std::string(500, '{') + "'\n",
              2, "'gravity' must be a list of 3 numbers");
}

TEST(YamlErrors, UnknownTopLevelKey) {
  expectError(replaced(kPendulum, "connect:", "conect:"), 6,
              "unknown key 'conect' in the model; did you mean 'connect'? valid keys: name, "
              "gravity, assemblies, "
              "components, connect");
}

TEST(YamlErrors, UnknownComponentType) {
  expectError(
      replaced(kPendulum, "type: revolute", "type: revolut"), 4,
      "component 'r1' has unknown type 'revolut'; did you mean 'revolute'? valid types: base, "
      "revolute, prismatic, screw, spherical, universal, free_flyer, fixed, link, body, "
      "connecting_rod, cut_joint, actuated_rod, spring, external_load");
}

TEST(YamlErrors, UnknownParameter) {
  expectError(replaced(kPendulum, "mass: 1,", "mas: 1,"), 5,
              "unknown key 'mas' in link 'arm'; did you mean 'mass'? valid keys: name, type, "
              "placement, mass, com, "
              "inertia, ports");
  expectError(replaced(kPendulum, "axis: y}", "axis: y, pitch: 0.1}"), 4,
              "unknown key 'pitch' in revolute 'r1'");
  expectError(replaced(kPendulum, "{xyz: [0, 0, -1]}", "{xyz: [0, 0, -1], rpz: [0, 0, 0]}"), 5,
              "unknown key 'rpz' in link 'arm' 'placement'; did you mean 'rpy'?");
  expectError(replaced(kPendulum, "ixx: 0.1,", "ixx: 0.1, jxy: 0,"), 5,
              "unknown key 'jxy' in link 'arm' 'inertia'");
}

TEST(YamlErrors, MissingRequiredParameter) {
  expectError(
      replaced(kPendulum, "{name: r1, type: revolute, axis: y}", "{name: r1, type: revolute}"), 4,
      "revolute 'r1': missing required key 'axis'");
  expectError(replaced(kPendulum, "{name: r1, type: revolute, axis: y}",
                       "{name: r1, type: screw, axis: y}"),
              4, "screw 'r1': missing required key 'pitch'");
  expectError(
      replaced(kPendulum, "{name: r1, type: revolute, axis: y}", "{type: revolute, axis: y}"), 4,
      "missing required key 'name'");
  expectError(replaced(kPendulum, "{name: r1, type: revolute, axis: y}", "{name: r1, axis: y}"), 4,
              "component 'r1': missing required key 'type'");
  expectError("name: x\n", 1, "the model: missing required key 'components'");
  expectError(replaced(kPendulum, "inertia: {ixx: 0.1,", "inertia: {"), 5,
              "missing required key 'ixx'");
}

TEST(YamlErrors, WrongValueTypes) {
  expectError(replaced(kPendulum, "mass: 1,", "mass: heavy,"), 5,
              "link 'arm' 'mass' must be a number, got 'heavy'");
  expectError(replaced(kPendulum, "mass: 1,", "mass: [1],"), 5,
              "must be a number, got a list of 1 item");
  expectError(replaced(kPendulum, "mass: 1,", "mass: .nan,"), 5, "'mass' must be a finite number");
  expectError(replaced(kPendulum, "mass: 1,", "mass: -1,"), 5, "'mass' must be >= 0 kg");
  expectError(replaced(kPendulum, "axis: y", "axis: w"), 4,
              "'axis' must be one of x, y, z, -x, -y, -z or a list");
  expectError(replaced(kPendulum, "axis: y", "axis: [0, 0, 0]"), 4, "'axis' has zero length");
  expectError(replaced(kPendulum, "axis: y", "axis: y, mode: passive"), 4,
              "'mode' must be 'driven' or 'dependent', got 'passive'");
  expectError(replaced(kPendulum, "axis: y", "axis: y, limits: {lower: 1, upper: -1}"), 4,
              "lower limit '1' is above upper limit '-1'");
  expectError(replaced(kPendulum, "axis: y", "axis: y, limits: [1, 2]"), 4,
              "revolute 'r1' 'limits' must be a mapping");
  expectError(replaced(kPendulum, "name: r1,", "name: r.1,"), 4,
              "component name 'r.1' is not a valid name");
  expectError(replaced(kPendulum, "name: r1,", "name: [r1],"), 4,
              "component name must be a word or string");
}

TEST(YamlErrors, WrongVectorLengths) {
  expectError(
      replaced(kPendulum, "xyz: [0, 0, -1]", "xyz: [0, -1]"), 5,
      "link 'arm' 'placement' 'xyz' must be a list of 3 numbers [x, y, z], got a list of 2 items");
  expectError(replaced(kPendulum, "com: [0, 0, -0.5]", "com: 0.5"), 5,
              "'com' must be a list of 3 numbers");
  expectError(
      replaced(kPendulum, "inertia: {ixx: 0.1, iyy: 0.1, izz: 0.01}", "inertia: [0.1, 0.1, 0.01]"),
      5, "as a list must have 6 numbers [ixx, ixy, ixz, iyy, iyz, izz], got a list of 3 items");
  expectError(replaced(kPendulum, "axis: y", "axis: [0, 1]"), 4,
              "'axis' must be a list of 3 numbers");
  expectError(replaced(kPendulum, "{xyz: [0, 0, -1]}", "{rotation: [[1, 0], [0, 1]]}"), 5,
              "'rotation' must be a 3x3 matrix");
  expectError(
      replaced(kPendulum, "{xyz: [0, 0, -1]}", "{rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}"), 5,
      "'rotation' is not a rotation matrix");
  expectError(
      replaced(kPendulum, "{xyz: [0, 0, -1]}", "{rotation: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}"), 5,
      "'rotation' is not a rotation matrix: it is orthonormal, but its determinant is -1 (a "
      "mirror)");
  expectError(replaced(kPendulum, "{xyz: [0, 0, -1]}", "{quaternion: [0, 0, 1, 1]}"), 5,
              "'quaternion' must have unit norm");
  expectError(
      replaced(kPendulum, "{xyz: [0, 0, -1]}", "{rpy: [0, 0, 1], quaternion: [0, 0, 0, 1]}"), 5,
      "give at most one of 'rpy', 'rotation' and 'quaternion'");
}

TEST(YamlErrors, MultiLineEntriesReportTheValueLine) {
  const std::string text = R"(components:
  - {name: base, type: base}
  - name: arm
    type: link
    mass: 1
    com: [0, 0]
connect:
  - [base, arm]
)";
  expectError(text, 6, "link 'arm' 'com' must be a list of 3 numbers");
  expectError(replaced(text, "    com: [0, 0]\n", "    comm: [0, 0, 0]\n"), 6,
              "did you mean 'com'?");
  // An init() error (a non-physical inertia) mapped back to the component's line.
  expectError(replaced(text, "    com: [0, 0]\n", "    inertia: {ixx: 1, iyy: 1, izz: 3}\n"), 3,
              "link 'arm': principal moments 1, 1, 3 break the triangle inequality");
}

TEST(YamlErrors, DuplicateNamesAndKeys) {
  expectError(replaced(kPendulum, "name: arm,", "name: r1,"), 5,
              "duplicate component name 'r1' in the model (first defined at line 4)");
  expectError(replaced(kPendulum, "axis: y}", "axis: y, axis: z}"), 4, "duplicate key 'axis'");
  expectError(replaced(kPendulum, "components:", "components:\n  - {name: base2, type: base}"), 4,
              "component 'base' is a second base; a model has exactly one");
  expectError(replaced(kPendulum, "{name: base, type: base}", "{name: base, type: fixed}"), 3,
              "the model has no component of type 'base'");
}

TEST(YamlErrors, UnknownComponentOrConnectorInConnect) {
  expectError(replaced(kPendulum, "[base, r1, arm]", "[base, r2, arm]"), 7,
              "unknown component 'r2' in the model; did you mean 'r1'? components: base, r1, arm");
  expectError(
      replaced(kPendulum, "[base, r1, arm]", "[base.frame_c, r1, arm]"), 7,
      "base 'base' has no connector 'frame_c'; did you mean 'frame_b'? its connectors: frame_b");
  expectError(replaced(kPendulum, "[base, r1, arm]", "[base, r1, arm.tip]"), 7,
              "link 'arm' has no connector 'tip'; its connectors: frame_a, frame_b");
  expectError(
      replaced(kPendulum, "[base, r1, arm]", "[r1, base]"), 7,
      "the chain enters base 'base' through its default connector frame_a, which it does not have");
  expectError(replaced(kPendulum, "[base, r1, arm]", "[base]"), 7, "at least two connectors");
  expectError(replaced(kPendulum, "[base, r1, arm]", "[base, [r1], arm]"), 7,
              "a 'connect' end must be a word");
}

// A large model's "unknown component" message lists the first kMaxListed
// names and says how many more there are, instead of all 60.
TEST(YamlErrors, UnknownComponentListIsCapped) {
  std::string text = "name: many\ncomponents:\n  - {name: base, type: base}\n";
  for (int k = 0; k < 59; ++k) text += "  - {name: f" + std::to_string(k) + ", type: fixed}\n";
  text += "connect:\n  - [base, nothere]\n";
  expectError(text, 64,
              "components: base, f0, f1, f2, f3, f4, f5, f6, f7, f8, f9, f10, f11, "
              "f12, f13, f14, f15, f16, f17, f18, ... (40 more)");
}

TEST(YamlErrors, ConnectErrorsFromTheModel) {
  // Two A connectors, and a connection made twice: connect()'s ModelError at the entry's line.
  expectError(replaced(kPendulum, "  - [base, r1, arm]\n",
                       "  - [base, r1, arm]\n  - [r1.frame_a, arm.frame_a]\n"),
              8, "are both A connectors");
  expectError(replaced(kPendulum, "  - [base, r1, arm]\n", "  - [base, r1, arm]\n  - [r1, arm]\n"),
              8, "are already connected");
}

TEST(YamlErrors, InitErrorsMapToTheComponentLine) {
  // A component left unconnected.
  expectError(replaced(kPendulum, "[base, r1, arm]", "[base, r1]"), 5,
              "link 'arm' is not connected to base 'base'");
  // A joint whose frame_a is free (hanging by its frame_b).
  expectError(replaced(kPendulum, "[base, r1, arm]", "[base, arm]\n  - [r1.frame_b, arm.frame_a]"),
              4, "revolute joint 'r1': frame_a is not connected");
}

TEST(YamlErrors, Assemblies) {
  const std::string text = R"(assemblies:
  arm:
    components:
      - {name: r1, type: revolute, axis: z}
      - {name: l1, type: link, placement: {xyz: [1, 0, 0]}}
    connect:
      - [r1, l1]
    expose: {frame_a: r1.frame_a, frame_b: l1.frame_b}
components:
  - {name: base, type: base}
  - {name: a, type: arm}
connect:
  - [base, a]
)";
  EXPECT_EQ(loadYamlString(text)->model().nv, 1);
  expectError(replaced(text, "l1.frame_b}", "l1.frame_c}"), 8,
              "link 'l1' has no connector 'frame_c'; did you mean 'frame_a'? its connectors: "
              "frame_a, frame_b");
  expectError(
      replaced(text, "frame_b: l1.frame_b}", "frame_b: r1.frame_a}"), 8,
      "port 'frame_b' is an B port but 'a/r1.frame_a' is not");  // Assembly::expose's message
  expectError(replaced(text, ", frame_b: l1.frame_b}", "}") + "  - [a, base]\n", 14,
              "the chain leaves assembly 'arm' instance 'a' through its default connector frame_b, "
              "which it does "
              "not have; name one of its connectors (frame_a)");
  expectError(replaced(text, "{name: a, type: arm}", "{name: a, type: arm, mass: 1}"), 11,
              "unknown key 'mass' in component 'a' (an instance of assembly 'arm'); valid keys: "
              "name, type");
  expectError(
      replaced(text, "      - {name: r1, type: revolute, axis: z}\n",
               "      - {name: r1, type: revolute, axis: z}\n      - {name: inner, type: arm}\n"),
      5, "assembly 'arm' contains itself");
  expectError(replaced(text, "  arm:\n", "  link:\n"), 2,
              "assembly name 'link' is a built-in component type");
  expectError(
      replaced(text, "      - {name: r1, type: revolute, axis: z}\n",
               "      - {name: r1, type: revolute, axis: z}\n      - {name: b, type: base}\n"),
      5, "an assembly cannot contain a base");
  expectError(replaced(text, "    expose: {frame_a: r1.frame_a, frame_b: l1.frame_b}\n", ""), 3,
              "assembly 'arm': missing required key 'expose'");
  expectError(replaced(text, "frame_a: r1.frame_a", "frame_a: r1"), 8,
              "port 'frame_a' must name a connector as component.connector");
  // An error inside an instance is reported at the part's line in the template.
  expectError(replaced(text, "{xyz: [1, 0, 0]}}",
                       "{xyz: [1, 0, 0]}, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 3}}"),
              5, "link 'a/l1'");
}

TEST(YamlErrors, UnusedBrokenTemplateIsReported) {
  const std::string text = R"(assemblies:
  arm:
    components:
      - {name: r1, type: revolute, axis: z}
      - {name: l1, type: link}
    connect:
      - [r1, l1]
      - [r1, l1]
    expose: {frame_a: r1.frame_a}
components:
  - {name: base, type: base}
)";
  expectError(text, 8, "are already connected");
}

TEST(YamlErrors, DeeplyNestedAndHugeInputs) {
  // yaml-cpp's own depth guard, reported as a ParseError.
  EXPECT_HAS(parseError("components: " + std::string(5000, '[')), "t.yaml:");
  // Exponential expansion of assemblies is bounded.
  std::string text =
      "assemblies:\n  t0:\n    components: [{name: l, type: link}]\n    expose: {frame_a: "
      "l.frame_a}\n";
  for (int k = 1; k <= 8; ++k) {
    text += "  t" + std::to_string(k) + ":\n    components: [";
    for (int i = 0; i < 10; ++i)
      text += (i ? ", " : "") + std::string("{name: c") + std::to_string(i) + ", type: t" +
              std::to_string(k - 1) + "}";
    text += "]\n    expose: {frame_a: c0.frame_a}\n";
  }
  text += "components:\n  - {name: base, type: base}\n";
  EXPECT_HAS(parseError(text), "expands to more than 100000 components");
  EXPECT_HAS(parseError(std::string(9u << 20, ' ')), "t.yaml: the file has");
}

// ---------------------------------------------------------------------------
// Closed loops

TEST(YamlClosedLoops, SliderCrankLoadsAndCloses) {
  auto robot = loadYaml(test::sourcePath("tests/data/yaml/slider_crank.yaml"));
  const Model& m = robot->model();
  ASSERT_EQ(m.nq, 1);
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.joint_names[m.loops[0].joint], "slider_joint");
  Data d(m);
  const int slider = m.frameId("slider");
  for (double t : {-2.0, -0.3, 0.0, 0.9, 3.0}) {
    // Crank pin at (0.1 cos t, 0, -0.1 sin t) (rotation about y); slider on x.
    const double s = 0.1 * std::cos(t) - std::sqrt(0.09 - 0.01 * std::sin(t) * std::sin(t));
    EXPECT_NEAR(framePlacement(m, d, VectorX::Constant(1, t), slider).p.x(), s, 1e-13);
  }
}

TEST(YamlClosedLoops, DependentJointWithoutLoopIsReported) {
  expectError(replaced(kPendulum, "axis: y}", "axis: y, mode: dependent}"), 4,
              "joint 'r1' is DEPENDENT but lies on no loop closed by a connecting rod");
}

TEST(YamlClosedLoops, RodWithMassPutsAThirdOnItsEnds) {
  const std::string text = R"(name: t
components:
  - {name: base, type: base}
  - {name: j, type: revolute, axis: z}
  - {name: l, type: link, placement: {xyz: [0.1, 0, 0]}, mass: 1, inertia: {ixx: 1e-3, iyy: 1e-3, izz: 1e-3}}
  - {name: off, type: fixed, placement: {xyz: [0.3, 0, 0]}}
  - {name: k, type: revolute, axis: z, mode: dependent}
  - {name: l2, type: link, placement: {xyz: [0.1, 0.1, 0]}, mass: 1, inertia: {ixx: 1e-3, iyy: 1e-3, izz: 1e-3}}
  - {name: rod, type: connecting_rod, mass: 0.5}
connect:
  - [base, j, l, rod.frame_a1]
  - [base, off, k, l2, rod.frame_a2]
)";
  auto robot = loadYamlString(text);
  const Model& m = robot->model();
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.loops[0].mass, 0.5);
  // A sixth of the rod at each end, on the end bodies; the middle two thirds
  // are a term of their own in the algorithms.
  EXPECT_NEAR(m.inertia[m.jointId("j")].mass, 1.0 + 0.5 / 6.0, 1e-15);
  EXPECT_NEAR(m.inertia[m.jointId("k")].mass, 1.0 + 0.5 / 6.0, 1e-15);
  expectError(replaced(text, "mass: 0.5}", "mass: -1}"), 9,
              "connecting_rod 'rod' 'mass' must be >= 0 kg");
  // Two dependent joints for one rod: the rod takes the first on its path (j),
  // the error is about the other (k), at its line; the message lists both.
  expectError(replaced(text, "{name: j, type: revolute, axis: z}",
                       "{name: j, type: revolute, axis: z, mode: dependent}"),
              7,
              "the model has 2 dependent coordinate(s) (DEPENDENT joints 'j', 'k') but 1 loop "
              "constraint(s)");
}

// ---------------------------------------------------------------------------
// models/ur5.yaml

TEST(YamlUr5, MatchesPinocchioReference) {
  auto robot = loadYaml(test::sourcePath("models/ur5.yaml"));
  const Model& m = robot->model();
  const nlohmann::json ref = readJson(test::sharedPath("robots/reference/ur5.json"));
  ASSERT_EQ(m.nv, 6);
  EXPECT_EQ(m.jointNamesInOrder(), ref.at("joint_names").get<std::vector<std::string>>());
  Data d(m);
  const int tool = m.frameId("tool0");
  int states = 0;
  for (const auto& s : ref.at("states")) {
    const std::vector<double> qv = s.at("q").get<std::vector<double>>();
    const VectorX q = Eigen::Map<const VectorX>(qv.data(), 6);
    const Matrix6X J = computeFrameJacobian(m, d, q, tool);
    EXPECT_LT(test::maxAbsDiff(d.oMf[tool].matrix(), rowMajor(s.at("ee_pose"), 4, 4)), 1e-9);
    EXPECT_LT(test::maxAbsDiff(J, rowMajor(s.at("ee_jacobian"), 6, 6)), 1e-9);
    // The mass model: M(q) = sum over bodies of J_b^T I_b J_b (body Jacobians at
    // the body origins, in body axes), against Pinocchio's CRBA on the URDF.
    forwardKinematics(m, d, q);
    MatrixX M = MatrixX::Zero(6, 6);
    for (int b = 1; b < m.nbodies; ++b) {
      int origin = -1;
      for (size_t f = 0; f < m.frames.size(); ++f)
        if (m.frames[f].body == b && m.frames[f].placement.isApprox(Transform::Identity(), 0.0))
          origin = static_cast<int>(f);
      ASSERT_GE(origin, 0);
      const Matrix6X Jb = frameJacobian(m, d, origin, ReferenceFrame::Local);
      Matrix6X IJ(6, 6);
      for (int k = 0; k < 6; ++k) {
        const Force f = m.inertia[b] * Motion::FromVector(Jb.col(k));
        IJ.col(k) << f.f, f.n;
      }
      M += Jb.transpose() * IJ;
    }
    EXPECT_LT(test::maxAbsDiff(M, rowMajor(s.at("mass_matrix"), 6, 6)), 1e-9);
    ++states;
  }
  EXPECT_EQ(states, 20);
  // The base housing's mass (4 kg) sits on the world, the rest is the arm's.
  EXPECT_NEAR(m.totalMass(), 3.7 + 8.393 + 2.275 + 1.219 + 1.219 + 0.1879 + 4.0, 1e-12);
}

TEST(YamlUr5, MatchesTheUrdfLoader) {
  std::unique_ptr<Manipulator> urdf;
  try {
    urdf = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  } catch (const ParseError& e) {
    if (std::string(e.what()).find("not built yet") != std::string::npos) GTEST_SKIP() << e.what();
    throw;
  }
  auto yaml = loadYaml(test::sourcePath("models/ur5.yaml"));
  const Model& mu = urdf->model();
  const Model& my = yaml->model();
  ASSERT_EQ(mu.nv, my.nv);
  EXPECT_EQ(mu.jointNamesInOrder(), my.jointNamesInOrder());
  Data du(mu), dy(my);
  std::mt19937_64 rng(2024);
  const int fu = mu.frameId("tool0"), fy = my.frameId("tool0");
  for (int trial = 0; trial < 100; ++trial) {
    const VectorX q = randomConfiguration(mu, rng);
    const Matrix6X Ju = computeFrameJacobian(mu, du, q, fu);
    const Matrix6X Jy = computeFrameJacobian(my, dy, q, fy);
    EXPECT_TRUE(du.oMf[fu].isApprox(dy.oMf[fy], 1e-12)) << "q = " << q.transpose();
    EXPECT_LT(test::maxAbsDiff(Ju, Jy), 1e-12) << "q = " << q.transpose();
  }
  for (int i = 1; i < my.nbodies; ++i) {
    const int j = mu.jointId(my.joint_names[i]);
    EXPECT_EQ(mu.limits[j].lower, my.limits[i].lower);
    EXPECT_EQ(mu.limits[j].upper, my.limits[i].upper);
    EXPECT_EQ(mu.limits[j].velocity, my.limits[i].velocity);
    EXPECT_EQ(mu.limits[j].effort, my.limits[i].effort);
  }
  EXPECT_NEAR(mu.totalMass(), my.totalMass(), 1e-12);
}

// ---------------------------------------------------------------------------
// models/two_branch_tree.yaml

Transform mirrored(const Transform& T) {
  const Matrix3 M = Vector3(1, -1, 1).asDiagonal();
  return Transform(M * T.R * M, M * T.p);
}

TEST(YamlTwoBranchTree, Structure) {
  auto robot = loadYaml(test::sourcePath("models/two_branch_tree.yaml"));
  const Model& m = robot->model();
  EXPECT_EQ(m.nv, 7);
  EXPECT_EQ(m.nq, 7);
  EXPECT_EQ(m.jointNamesInOrder(),
            (std::vector<std::string>{"lift", "left/yaw", "left/pitch", "left/slide", "right/yaw",
                                      "right/pitch", "right/slide"}));
  // Both branches hang from the body of the lift joint, and are chains.
  EXPECT_EQ(m.parent[m.jointId("left/yaw")], m.jointId("lift"));
  EXPECT_EQ(m.parent[m.jointId("right/yaw")], m.jointId("lift"));
  EXPECT_EQ(m.parent[m.jointId("right/slide")], m.jointId("right/pitch"));
  EXPECT_EQ(m.joint_type[m.jointId("left/slide")], JointType::PrismaticX);
  // The instances are Assemblies owned by the robot, owning their parts.
  Component* left = robot->find("left");
  ASSERT_NE(left, nullptr);
  ASSERT_EQ(left->kind(), ComponentKind::Assembly);
  EXPECT_EQ(static_cast<Assembly*>(left)->parts().size(), 6u);
  EXPECT_EQ(robot->ownedComponents().size(), 5u);
  EXPECT_TRUE(m.hasFrame("left/finger.tip"));
  EXPECT_TRUE(m.hasFrame("right/finger.tip"));
  EXPECT_NEAR(m.totalMass(), 12.0 + 2 * (1.6 + 1.1 + 0.3), 1e-12);
}

TEST(YamlTwoBranchTree, MirroredBranchesGiveMirroredPoses) {
  // The right shoulder is the left one mirrored in the xz-plane (M = diag(1, -1, 1)),
  // and the branch geometry is symmetric in its own xz-plane, so with the yaw
  // mirrored (right yaw = -left yaw) every right frame is the mirror image
  // M T M of its left twin.
  auto robot = loadYaml(test::sourcePath("models/two_branch_tree.yaml"));
  const Model& m = robot->model();
  Data d(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 50; ++trial) {
    VectorX q = randomConfiguration(m, rng);
    q(4) = -q(1);
    q(5) = q(2);
    q(6) = q(3);
    forwardKinematics(m, d, q);
    updateFramePlacements(m, d);
    for (const Frame& f : m.frames) {
      if (f.name.rfind("left/", 0) != 0) continue;
      const int r = m.frameId("right/" + f.name.substr(5));
      EXPECT_TRUE(d.oMf[r].isApprox(mirrored(d.oMf[m.frameId(f.name)]), 1e-14)) << f.name;
      ++compared;
    }
    // Not a tautology: without mirroring the yaw, the tips differ.
    q(4) = q(1) + 0.3;
    forwardKinematics(m, d, q);
    updateFramePlacements(m, d);
    EXPECT_FALSE(d.oMf[m.frameId("right/finger.tip")].isApprox(
        mirrored(d.oMf[m.frameId("left/finger.tip")]), 1e-6));
  }
  EXPECT_EQ(compared, 50 * 7);  // yaw, upper, pitch, fore, slide, finger, finger.tip
}

TEST(YamlTwoBranchTree, JacobiansMatchFiniteDifferences) {
  auto robot = loadYaml(test::sourcePath("models/two_branch_tree.yaml"));
  const Model& m = robot->model();
  Data d(m), d2(m);
  std::mt19937_64 rng(9);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = randomConfiguration(m, rng);
    for (size_t f = 0; f < m.frames.size(); ++f) {
      const int fid = static_cast<int>(f);
      const Matrix6X J = computeFrameJacobian(m, d, q, fid);
      MatrixX Jfd(6, m.nv);
      for (int k = 0; k < m.nv; ++k) {
        VectorX dq = VectorX::Zero(m.nv);
        dq(k) = h;
        const Transform Tp = framePlacement(m, d2, q + dq, fid);
        const Transform Tm = framePlacement(m, d2, q - dq, fid);
        Jfd.col(k).head<3>() = (Tp.p - Tm.p) / (2 * h);
        Jfd.col(k).tail<3>() = logSO3(Tp.R * Tm.R.transpose()) / (2 * h);
      }
      EXPECT_LT(test::maxAbsDiff(J, Jfd), 1e-8) << m.frames[f].name;
      // A branch's joints do not move the other branch.
      const std::string& name = m.frames[f].name;
      const int other = name.rfind("left/", 0) == 0 ? 4 : name.rfind("right/", 0) == 0 ? 1 : -1;
      if (other > 0) {
        EXPECT_EQ(J.middleCols(other, 3).norm(), 0.0) << name;
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Force elements: joint gears and springs, linear springs, external loads

using test::vec1;

// Two per-body arrays of Model, entry by entry.
void expectSameVector(const std::vector<double>& a, const std::vector<double>& b,
                      const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << what << "[" << i << "]";
}

// rnea() and potentialEnergy() of two models at random states.
void expectSameDynamics(const Model& m, const Model& t, uint64_t seed) {
  ASSERT_EQ(m.nq, t.nq);
  ASSERT_EQ(m.nv, t.nv);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Data dm(m), dt(t);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorX q = randomConfiguration(m, rng);
    const VectorX v = VectorX::NullaryExpr(m.nv, [&] { return u(rng); });
    const VectorX a = VectorX::NullaryExpr(m.nv, [&] { return u(rng); });
    const VectorX tm = rnea(m, dm, q, v, a), tt = rnea(t, dt, q, v, a);
    EXPECT_LT((tm - tt).norm(), 1e-12)
        << "rnea at trial " << trial << ": " << tm.transpose() << " vs " << tt.transpose();
    EXPECT_NEAR(potentialEnergy(m, dm, q), potentialEnergy(t, dt, q), 1e-12) << trial;
  }
}

TEST(YamlForceElements, EveryElementMatchesItsCppTwin) {
  const std::string text = R"(name: elements
components:
  - {name: base, type: base}
  - name: j1
    type: revolute
    axis: z
    gear: {ratio: 50, rotor_inertia: 2.0e-5, viscous: 0.3, coulomb: 1.5}
    spring: {stiffness: 12, rest: 0.25, damping: 0.4}
  - {name: l1, type: link, placement: {xyz: [0, 0, 0.3]}, mass: 2, com: [0, 0, 0.15], inertia: {ixx: 0.02, iyy: 0.02, izz: 0.004}}
  - {name: j2, type: prismatic, axis: [1, 0, 1], spring: {stiffness: 150}, gear: {viscous: 3}}
  - {name: l2, type: link, placement: {xyz: [0.4, 0, 0]}, mass: 1, com: [0.2, 0, 0],
     inertia: {ixx: 0.001, iyy: 0.013, izz: 0.013}, ports: {tip: {xyz: [0.4, 0.05, 0], rpy: [0.3, 0, 0.2]}}}
  - {name: j3, type: screw, axis: -y, pitch: 0.02, gear: {ratio: -3, rotor_inertia: 0.001}, spring: {rest: -0.5, damping: 0.1}}
  - {name: l3, type: link, placement: {xyz: [0.2, 0, 0]}, mass: 0.5, com: [0.1, 0, 0], inertia: {ixx: 0.0005, iyy: 0.002, izz: 0.002}}
  - {name: j4, type: revolute, axis: x, gear: {}, spring: {}}
  - {name: l4, type: link, placement: {xyz: [0.1, 0, 0]}, mass: 0.2, com: [0.05, 0, 0], inertia: {ixx: 0.0001, iyy: 0.0002, izz: 0.0002}}
  - {name: tie, type: spring, stiffness: 40, rest_length: 0.1, damping: 0.7}
  - {name: tie2, type: spring, stiffness: 5, rest_length: 0}
  - {name: push, type: external_load, force: [1, -2, 3], torque: [0.1, 0.2, -0.3]}
  - {name: thrust, type: external_load, force: [0, 0, 4], axes: local}
  - {name: twist, type: external_load, torque: [0, 0.5, 0], axes: world}
connect:
  - [base, j1, l1, j2, l2, j3, l3, j4, l4]
  - [l1, tie.frame_a1]
  - [l3.frame_b, tie.frame_a2]
  - [tie2.frame_a1, base.frame_b]
  - [l2.tip, tie2.frame_a2]
  - [l3, push]
  - [l2.tip, thrust]
  - [l1.frame_b, twist.frame_a]
)";
  auto robot = loadYamlString(text);
  const Model& m = robot->model();

  Manipulator twin("elements");
  auto& base = twin.add<Base>("base");
  auto& j1 = twin.add<RevoluteJoint>(Axis::Z, "j1");
  j1.setGear({.ratio = 50, .rotor_inertia = 2.0e-5, .viscous = 0.3, .coulomb = 1.5})
      .setSpring({.stiffness = 12, .rest = 0.25, .damping = 0.4});
  auto& l1 = twin.add<Link>(Transform::Translation(Vector3(0, 0, 0.3)), 2.0, Vector3(0, 0, 0.15),
                            Inertia::Tensor(0.02, 0, 0, 0.02, 0, 0.004), "l1");
  auto& j2 = twin.add<PrismaticJoint>(Vector3(1, 0, 1), DRIVEN, "j2");
  j2.setSpring({.stiffness = 150}).setGear({.viscous = 3});
  auto& l2 = twin.add<Link>(Transform::Translation(Vector3(0.4, 0, 0)), 1.0, Vector3(0.2, 0, 0),
                            Inertia::Tensor(0.001, 0, 0, 0.013, 0, 0.013), "l2");
  auto& tip = l2.addPort("tip", Transform::FromXyzRpy(Vector3(0.4, 0.05, 0), Vector3(0.3, 0, 0.2)));
  auto& j3 = twin.add<ScrewJoint>(Vector3(0, -1, 0), 0.02, DRIVEN, "j3");
  j3.setGear({.ratio = -3, .rotor_inertia = 0.001}).setSpring({.rest = -0.5, .damping = 0.1});
  auto& l3 = twin.add<Link>(Transform::Translation(Vector3(0.2, 0, 0)), 0.5, Vector3(0.1, 0, 0),
                            Inertia::Tensor(0.0005, 0, 0, 0.002, 0, 0.002), "l3");
  auto& j4 = twin.add<RevoluteJoint>(Axis::X, "j4");
  auto& l4 = twin.add<Link>(Transform::Translation(Vector3(0.1, 0, 0)), 0.2, Vector3(0.05, 0, 0),
                            Inertia::Tensor(0.0001, 0, 0, 0.0002, 0, 0.0002), "l4");
  auto& tie = twin.add<Spring>(40.0, 0.1, 0.7, "tie");
  auto& tie2 = twin.add<Spring>(5.0, 0.0, 0.0, "tie2");
  auto& push = twin.add<ExternalLoad>(Vector3(1, -2, 3), Vector3(0.1, 0.2, -0.3),
                                      ExternalLoad::Axes::World, "push");
  auto& thrust = twin.add<ExtForce>(Vector3(0, 0, 4), ExternalLoad::Axes::Local, "thrust");
  auto& twist = twin.add<ExtTorque>(Vector3(0, 0.5, 0), ExternalLoad::Axes::World, "twist");
  connect(base.frame_b, j1.frame_a);
  connect(j1.frame_b, l1.frame_a);
  connect(l1.frame_b, j2.frame_a);
  connect(j2.frame_b, l2.frame_a);
  connect(l2.frame_b, j3.frame_a);
  connect(j3.frame_b, l3.frame_a);
  connect(l3.frame_b, j4.frame_a);
  connect(j4.frame_b, l4.frame_a);
  connect(l1.frame_b, tie.frame_a1);
  connect(l3.frame_b, tie.frame_a2);
  connect(base.frame_b, tie2.frame_a1);
  connect(tip, tie2.frame_a2);
  connect(l3.frame_b, push.frame_a);
  connect(tip, thrust.frame_a);
  connect(l1.frame_b, twist.frame_a);
  connect(twin, base);
  twin.init();
  const Model& t = twin.model();

  ASSERT_EQ(m.nbodies, t.nbodies);
  EXPECT_EQ(m.jointNamesInOrder(), t.jointNamesInOrder());
  expectSameVector(m.armature, t.armature, "armature");
  expectSameVector(m.gear_ratio, t.gear_ratio, "gear_ratio");
  expectSameVector(m.damping, t.damping, "damping");
  expectSameVector(m.coulomb, t.coulomb, "coulomb");
  expectSameVector(m.stiffness, t.stiffness, "stiffness");
  expectSameVector(m.rest, t.rest, "rest");
  // The values themselves, so that a reader and a twin that both dropped a key would not pass.
  const int b1 = m.frames[m.frameId("j1")].body, b3 = m.frames[m.frameId("j3")].body;
  const int b4 = m.frames[m.frameId("j4")].body;
  EXPECT_EQ(m.armature[b1], 50.0 * 50.0 * 2.0e-5);
  EXPECT_EQ(m.damping[b1], 0.3 + 0.4);
  EXPECT_EQ(m.coulomb[b1], 1.5);
  EXPECT_EQ(m.stiffness[b1], 12.0);
  EXPECT_EQ(m.rest[b1], 0.25);
  EXPECT_EQ(m.gear_ratio[b3], -3.0);
  EXPECT_EQ(m.armature[b3], 9.0 * 0.001);
  EXPECT_EQ(m.rest[b3], -0.5);
  // `gear: {}` and `spring: {}` are the struct defaults.
  EXPECT_EQ(m.gear_ratio[b4], 1.0);
  EXPECT_EQ(m.armature[b4] + m.damping[b4] + m.coulomb[b4] + m.stiffness[b4] + m.rest[b4], 0.0);

  ASSERT_EQ(m.springs.size(), 2u);
  ASSERT_EQ(m.springs.size(), t.springs.size());
  for (size_t i = 0; i < t.springs.size(); ++i) {
    const SpringElement &a = m.springs[i], &b = t.springs[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.body_a, b.body_a) << a.name;
    EXPECT_EQ(a.body_b, b.body_b) << a.name;
    EXPECT_EQ(a.point_a, b.point_a) << a.name;
    EXPECT_EQ(a.point_b, b.point_b) << a.name;
    EXPECT_EQ(a.stiffness, b.stiffness) << a.name;
    EXPECT_EQ(a.rest_length, b.rest_length) << a.name;
    EXPECT_EQ(a.damping, b.damping) << a.name;
  }
  // tie2 runs from the world (frame_a1 given first in its chain) to the tip port of l2.
  EXPECT_EQ(m.springs[1].name, "tie2");
  EXPECT_EQ(m.springs[1].body_a, 0);
  EXPECT_EQ(m.springs[1].body_b, m.frames[m.frameId("l2.tip")].body);

  ASSERT_EQ(m.loads.size(), 3u);
  ASSERT_EQ(m.loads.size(), t.loads.size());
  for (size_t i = 0; i < t.loads.size(); ++i) {
    const LoadElement &a = m.loads[i], &b = t.loads[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.body, b.body) << a.name;
    EXPECT_TRUE(a.placement.isApprox(b.placement, 0.0)) << a.name;
    EXPECT_EQ(a.force, b.force) << a.name;
    EXPECT_EQ(a.torque, b.torque) << a.name;
    EXPECT_EQ(a.world_axes, b.world_axes) << a.name;
  }
  for (const char* name : {"push", "thrust", "twist"}) EXPECT_TRUE(m.hasFrame(name)) << name;
  expectSameDynamics(m, t, 21);

  // The elements do act: without them the torques differ.
  auto bare = loadYamlString(R"(name: bare
components:
  - {name: base, type: base}
  - {name: j1, type: revolute, axis: z}
  - {name: l1, type: link, placement: {xyz: [0, 0, 0.3]}, mass: 2, com: [0, 0, 0.15], inertia: {ixx: 0.02, iyy: 0.02, izz: 0.004}}
connect:
  - [base, j1, l1]
)");
  EXPECT_EQ(bare->model().springs.size() + bare->model().loads.size(), 0u);
  EXPECT_EQ(bare->model().armature[1], 0.0);
}

// The example of docs/model-format.md against the closed form of a one-joint
// pendulum: geared hinge with a torsional spring, a linear spring to a fixed
// anchor and a constant world force at the tip.
const char* kSprungPendulum = R"(name: sprung_pendulum
components:
  - {name: base, type: base}
  - name: hinge
    type: revolute
    axis: y
    gear: {ratio: 40, rotor_inertia: 1.5e-5, viscous: 0.2, coulomb: 0.5}
    spring: {stiffness: 8, rest: 0.3, damping: 0.05}
  - {name: arm, type: link, placement: {xyz: [0.5, 0, 0]}, mass: 1.2, com: [0.25, 0, 0],
     inertia: {ixx: 0.001, iyy: 0.025, izz: 0.025}}
  - {name: anchor, type: fixed, placement: {xyz: [0.5, 0, 0.4]}}
  - {name: cord, type: spring, stiffness: 30, rest_length: 0.2, damping: 0.5}
  - {name: wind, type: external_load, force: [2, 0, 0]}
connect:
  - [base, hinge, arm]
  - [base, anchor]
  - [anchor, cord.frame_a1]
  - [arm, cord.frame_a2]
  - [arm, wind]
)";

TEST(YamlForceElements, SprungPendulumMatchesTheClosedForm) {
  auto robot = loadYamlString(kSprungPendulum);
  const Model& m = robot->model();
  ASSERT_EQ(m.nv, 1);
  Data d(m);
  const double mass = 1.2, l = 0.5, lc = 0.25, Iyy = 0.025, g = 9.81;
  const double ratio = 40, J = 1.5e-5, b = 0.2, fc = 0.5, kj = 8, q0 = 0.3, cj = 0.05;
  const double k = 30, L0 = 0.2, c = 0.5, Fx = 2.0;
  const Vector3 anchor(0.5, 0, 0.4);
  for (double q : {-1.2, 0.0, 0.3, 0.9, 2.4}) {
    for (double qd : {-0.8, 0.6}) {
      const double qdd = 1.1;
      // Rotation q about y: the tip (l, 0, 0) goes to (l cos q, 0, -l sin q).
      const Vector3 p(l * std::cos(q), 0, -l * std::sin(q)),
          dp(-l * std::sin(q), 0, -l * std::cos(q));
      const Vector3 delta = p - anchor;
      const double L = delta.norm(), dL = delta.dot(dp) / L;
      const double tension = k * (L - L0) + c * dL * qd;
      const double sign = qd > 0 ? 1.0 : -1.0;
      const double expected =
          (Iyy + mass * lc * lc + ratio * ratio * J) * qdd  // inertia and reflected rotor
          - mass * g * lc * std::cos(q)                     // gravity: V = -m g lc sin q
          + kj * (q - q0) + (b + cj) * qd + fc * sign       // joint spring, friction
          + tension * dL                                    // linear spring
          - dp.x() * Fx;                                    // -J^T F of the wind
      EXPECT_NEAR(rnea(m, d, vec1(q), vec1(qd), vec1(qdd))(0), expected, 1e-12) << q << " " << qd;
    }
  }
}

TEST(YamlForceElements, SpringsAndLoadsInsideAssemblies) {
  // A spring within an assembly, and a load on its exposed port.
  const std::string text = R"(assemblies:
  leg:
    components:
      - {name: hip, type: revolute, axis: y, spring: {stiffness: 3, rest: 0.1}}
      - {name: thigh, type: link, placement: {xyz: [0, 0, -0.4]}, mass: 1, com: [0, 0, -0.2], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.001}}
      - {name: strap, type: spring, stiffness: 50, rest_length: 0.3}
      - {name: mount, type: fixed, placement: {xyz: [0.1, 0, 0]}}
    connect:
      - [hip, thigh]
      - [mount, strap.frame_a1]
      - [thigh, strap.frame_a2]
    expose: {frame_a: hip.frame_a, mount: mount.frame_a, foot: thigh.frame_b}
components:
  - {name: base, type: base}
  - {name: left, type: leg}
  - {name: kick, type: external_load, force: [0, 0, 10], axes: local}
connect:
  - [base, left]
  - [base, left.mount]
  - [left.foot, kick]
)";
  auto robot = loadYamlString(text);
  const Model& m = robot->model();
  Manipulator twin;
  auto& base = twin.add<Base>("base");
  auto& left = twin.add<Assembly>("left");
  auto& hip = left.make<RevoluteJoint>(Axis::Y, "hip");
  hip.setSpring({.stiffness = 3, .rest = 0.1});
  auto& thigh =
      left.make<Link>(Transform::Translation(Vector3(0, 0, -0.4)), 1.0, Vector3(0, 0, -0.2),
                      Inertia::Tensor(0.01, 0, 0, 0.01, 0, 0.001), "thigh");
  auto& strap = left.make<Spring>(50.0, 0.3, 0.0, "strap");
  auto& mount = left.make<FixedJoint>(Transform::Translation(Vector3(0.1, 0, 0)), "mount");
  auto& kick = twin.add<ExtForce>(Vector3(0, 0, 10), ExternalLoad::Axes::Local, "kick");
  connect(hip.frame_b, thigh.frame_a);
  connect(mount.frame_b, strap.frame_a1);
  connect(thigh.frame_b, strap.frame_a2);
  left.expose(left.frame_a, hip.frame_a);
  Connector& mount_port = left.addPort("mount", ConnectorSide::A);
  left.expose(mount_port, mount.frame_a);
  Connector& foot = left.addPort("foot", ConnectorSide::B);
  left.expose(foot, thigh.frame_b);
  connect(base.frame_b, left.frame_a);
  connect(base.frame_b, mount_port);
  connect(foot, kick.frame_a);
  connect(twin, base);
  twin.init();
  const Model& t = twin.model();
  ASSERT_EQ(m.springs.size(), 1u);
  EXPECT_EQ(m.springs[0].name, "left/strap");
  EXPECT_EQ(m.springs[0].name, t.springs[0].name);
  EXPECT_EQ(m.springs[0].point_a, t.springs[0].point_a);
  EXPECT_EQ(m.springs[0].point_b, t.springs[0].point_b);
  ASSERT_EQ(m.loads.size(), 1u);
  EXPECT_EQ(m.loads[0].name, "kick");
  EXPECT_EQ(m.loads[0].body, t.loads[0].body);
  expectSameVector(m.stiffness, t.stiffness, "stiffness");
  expectSameVector(m.rest, t.rest, "rest");
  expectSameDynamics(m, t, 22);
  // An init() error of a part: the part's line inside the assembly.
  expectError(replaced(text, "stiffness: 50,", "stiffness: -50,"), 6,
              "spring 'left/strap': stiffness, rest length and damping must be finite and >= 0");
}

// A small model with every new element, to break in the error tests.
const char* kElements = R"(name: elements
components:
  - {name: base, type: base}
  - {name: r1, type: revolute, axis: y, gear: {ratio: 10}, spring: {stiffness: 5}}
  - {name: arm, type: link, placement: {xyz: [0, 0, -1]}, mass: 1, com: [0, 0, -0.5], inertia: {ixx: 0.1, iyy: 0.1, izz: 0.01}}
  - {name: tie, type: spring, stiffness: 20, rest_length: 0.5}
  - {name: push, type: external_load, force: [1, 0, 0]}
connect:
  - [base, r1, arm]
  - [base, tie.frame_a1]
  - [arm, tie.frame_a2]
  - [arm, push]
)";

TEST(YamlForceElementErrors, TheBaseModelLoads) {
  auto robot = loadYamlString(kElements);
  EXPECT_EQ(robot->model().springs.size(), 1u);
  EXPECT_EQ(robot->model().loads.size(), 1u);
  EXPECT_EQ(robot->model().armature[1], 0.0);  // ratio 10, no rotor inertia
  EXPECT_EQ(robot->model().gear_ratio[1], 10.0);
  EXPECT_EQ(robot->model().stiffness[1], 5.0);
}

TEST(YamlForceElementErrors, UnknownKeys) {
  expectError(replaced(kElements, "gear: {ratio: 10}", "gear: {ration: 10}"), 4,
              "unknown key 'ration' in revolute 'r1' 'gear'; did you mean 'ratio'? valid keys: "
              "ratio, rotor_inertia, "
              "viscous, coulomb");
  expectError(replaced(kElements, "spring: {stiffness: 5}", "spring: {stifness: 5}"), 4,
              "unknown key 'stifness' in revolute 'r1' 'spring'; did you mean 'stiffness'? valid "
              "keys: stiffness, "
              "rest, damping");
  expectError(replaced(kElements, "gear: {ratio: 10}", "gears: {ratio: 10}"), 4,
              "unknown key 'gears' in revolute 'r1'; did you mean 'gear'? valid keys: name, type, "
              "axis, mode, limits, "
              "gear, spring");
  expectError(replaced(kElements, "rest_length: 0.5}", "rest_lenght: 0.5}"), 6,
              "unknown key 'rest_lenght' in spring 'tie'; did you mean 'rest_length'? valid keys: "
              "name, type, "
              "stiffness, rest_length, damping");
  expectError(replaced(kElements, "force: [1, 0, 0]}", "forces: [1, 0, 0]}"), 7,
              "unknown key 'forces' in external_load 'push'; did you mean 'force'? valid keys: "
              "name, type, force, "
              "torque, axes");
  // Only the 1-coordinate joints take a gear.
  expectError(
      replaced(kElements,
               "{name: r1, type: revolute, axis: y, gear: {ratio: 10}, spring: {stiffness: 5}}",
               "{name: r1, type: free_flyer, gear: {ratio: 10}}"),
      4, "unknown key 'gear' in free_flyer 'r1'");
  expectError(replaced(kElements, "type: revolute", "type: sprng"), 4,
              "component 'r1' has unknown type 'sprng'; did you mean 'spring'? valid types: base, "
              "revolute, prismatic, screw, spherical, universal, free_flyer, fixed, link, body, "
              "connecting_rod, cut_joint, actuated_rod, spring, external_load");
  expectError(replaced(kElements, "rest_length: 0.5}", "rest_length: 0.5, length: 1}"), 6,
              "unknown key 'length' in spring 'tie'");
}

TEST(YamlForceElementErrors, WrongTypesAndVectorLengths) {
  expectError(replaced(kElements, "ratio: 10", "ratio: fast"), 4,
              "revolute 'r1' 'gear' 'ratio' must be a number, got 'fast'");
  expectError(replaced(kElements, "stiffness: 5}", "stiffness: .inf}"), 4,
              "revolute 'r1' 'spring' 'stiffness' must be a finite number");
  expectError(replaced(kElements, "gear: {ratio: 10}", "gear: 10"), 4,
              "revolute 'r1' 'gear' must be a mapping {key: value, ...}, got '10'");
  expectError(replaced(kElements, "spring: {stiffness: 5}", "spring: [5, 0, 0]"), 4,
              "revolute 'r1' 'spring' must be a mapping");
  expectError(replaced(kElements, "gear: {ratio: 10}", "gear: {ratio: 10, ratio: 5}"), 4,
              "duplicate key 'ratio'");
  expectError(replaced(kElements, "stiffness: 20,", "stiffness: stiff,"), 6,
              "spring 'tie' 'stiffness' must be a number, got 'stiff'");
  expectError(replaced(kElements, "stiffness: 20, rest_length: 0.5", "stiffness: 20"), 6,
              "spring 'tie': missing required key 'rest_length'");
  expectError(replaced(kElements, "stiffness: 20, rest_length: 0.5", "rest_length: 0.5"), 6,
              "spring 'tie': missing required key 'stiffness'");
  expectError(
      replaced(kElements, "force: [1, 0, 0]", "force: [1, 0]"), 7,
      "external_load 'push' 'force' must be a list of 3 numbers [x, y, z], got a list of 2 items");
  expectError(
      replaced(kElements, "force: [1, 0, 0]", "force: [1, 0, 0], torque: [0, 0, 0, 1]"), 7,
      "external_load 'push' 'torque' must be a list of 3 numbers [x, y, z], got a list of 4 items");
  expectError(replaced(kElements, "force: [1, 0, 0]", "force: [1, .nan, 0]"), 7,
              "external_load 'push' 'force' entry must be a finite number");
  expectError(
      replaced(kElements, "force: [1, 0, 0]", "force: [1, 0, 0], axes: wrld"), 7,
      "external_load 'push' 'axes' must be 'world' or 'local', got 'wrld'; did you mean 'world'?");
  expectError(replaced(kElements, "force: [1, 0, 0]", "force: [1, 0, 0], axes: [local]"), 7,
              "external_load 'push' 'axes' must be a word or string");
}

// A gear is read by the rule the module catalogue uses too (src/io/yaml_values.cpp):
// refused where it is written, not later by init().
TEST(YamlForceElementErrors, GearRangesAreCheckedWhereWritten) {
  expectError(replaced(kElements, "ratio: 10", "ratio: 0"), 4,
              "revolute 'r1' 'gear' 'ratio' must be non-zero");
  expectError(replaced(kElements, "ratio: 10", "ratio: 10, coulomb: -0.1"), 4,
              "revolute 'r1' 'gear' 'coulomb' must be >= 0, got '-0.1'");
  expectError(replaced(kElements, "ratio: 10", "ratio: 10, viscous: -1"), 4,
              "revolute 'r1' 'gear' 'viscous' must be >= 0, got '-1'");
  expectError(replaced(kElements, "gear: {ratio: 10}",
                       "gear: {\n    ratio: 10,\n    rotor_inertia: -1e-5}"),
              6, "revolute 'r1' 'gear' 'rotor_inertia' must be >= 0, got '-1e-5'");
}

// init()'s ModelError names the component it is about (component(), kind());
// the reader reports the line that component was written on, also inside an
// assembly, where the name is "instance/part".
TEST(YamlErrors, CompileTimeErrorsReportTheComponentLine) {
  // A non-physical inertia (strict by default).
  expectError(replaced(kPendulum, "izz: 0.01}", "izz: 0.3}"), 5,
              "link 'arm': principal moments 0.1, 0.1, 0.3 break the triangle inequality");
  // A cycle: l2's frame_b leads back into r1.
  const std::string cycle = R"(components:
  - {name: base, type: base}
  - {name: r1, type: revolute, axis: z}
  - {name: l1, type: link}
  - {name: r2, type: revolute, axis: z}
  - {name: l2, type: link}
connect:
  - [l1, r2, l2, r1]
)";
  // (Not reached from the base, the cycle is reported as its first part.)
  expectError(cycle, 3, "revolute joint 'r1' is not connected to base 'base'");
  // A part not connected to the rest: its own line, not the first name in the message.
  expectError(replaced(kPendulum, "connect:", "  - {name: loose, type: body, mass: 1}\nconnect:"),
              6, "body 'loose' is not connected to base 'base'");
  // Inside an assembly: the part's line.
  const std::string nested = R"(assemblies:
  arm:
    components:
      - {name: r1, type: revolute, axis: z}
      - {name: l1, type: link, mass: 1, inertia: {ixx: 1, iyy: 1, izz: 5}}
    connect:
      - [r1, l1]
    expose: {frame_a: r1.frame_a, frame_b: l1.frame_b}
components:
  - {name: base, type: base}
  - {name: a, type: arm}
connect:
  - [base, a]
)";
  expectError(nested, 5, "link 'a/l1': principal moments 1, 1, 5 break the triangle inequality");
}

// The element an error is about, for errors from C++ components (no file).
TEST(YamlErrors, ModelErrorNamesItsComponent) {
  Manipulator robot("r");
  auto& base = robot.add<Base>("base");
  auto& j = robot.add<RevoluteJoint>(Vector3::UnitZ(), DRIVEN, "j");
  auto& l =
      robot.add<Link>(Transform::Identity(),
                      MassProperties{1.0, Vector3::Zero(), Vector3(1, 1, 5).asDiagonal()}, "l");
  connect(robot, base);
  connect(base.frame_b, j.frame_a);
  connect(j.frame_b, l.frame_a);
  robot.options().inertia = InertiaCheck::Reject;
  try {
    robot.init();
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.component(), "l");
    EXPECT_EQ(e.kind(), ElementKind::Link);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(toString(e.kind())), "link");
  }
  j.setGear({.ratio = 0.0});
  robot.options().inertia = InertiaCheck::Warn;
  try {
    robot.init();
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.component(), "j");
    EXPECT_EQ(e.kind(), ElementKind::Joint);
  }
}

TEST(YamlForceElementErrors, InitErrorsMapToTheComponentLine) {
  // Ranges are checked by init(); its ModelError names the component, reported at its line.
  expectError(replaced(kElements, "stiffness: 20,", "stiffness: -20,"), 6,
              "spring 'tie': stiffness, rest length and damping must be finite and >= 0");
  expectError(replaced(kElements, "rest_length: 0.5", "rest_length: 0.5, damping: -1"), 6,
              "spring 'tie': stiffness, rest length and damping must be finite and >= 0");
  expectError(replaced(kElements, "spring: {stiffness: 5}", "spring: {stiffness: -5}"), 4,
              "revolute joint 'r1': spring stiffness and damping must be finite and >= 0");
  // A block-style entry: the component's line, not the value's.
  const std::string block =
      replaced(kElements, "  - {name: tie, type: spring, stiffness: 20, rest_length: 0.5}\n",
               "  - name: tie\n    type: spring\n    stiffness: -20\n    rest_length: 0.5\n");
  expectError(block, 6, "spring 'tie': stiffness, rest length");
  // A spring with a loose end.
  expectError(replaced(kElements, "  - [arm, tie.frame_a2]\n", ""), 6,
              "spring 'tie': frame_a2 is not connected");
  expectError(replaced(kElements, "  - [arm, push]\n", ""), 7,
              "external load 'push' is not connected to base 'base'");
}

TEST(YamlForceElementErrors, ConnectWithTheirConnectors) {
  expectError(
      replaced(kElements, "[arm, tie.frame_a2]", "[arm, tie]"), 11,
      "the chain enters spring 'tie' through its default connector frame_a, which it does not "
      "have; name "
      "one of its connectors (frame_a1, frame_a2) as tie.<connector> at the end of a chain");
  expectError(replaced(kElements, "[arm, tie.frame_a2]", "[arm, tie.frame_a3]"), 11,
              "spring 'tie' has no connector 'frame_a3'; did you mean 'frame_a1'? its connectors: "
              "frame_a1, frame_a2");
  expectError(replaced(kElements, "[arm, push]", "[push, arm]"), 12,
              "the chain leaves external_load 'push' through its default connector frame_b, which "
              "it does not have");
  // Two A connectors, and a spring end taken twice.
  expectError(replaced(kElements, "[arm, tie.frame_a2]", "[tie.frame_a2, arm]"), 11,
              "are both A connectors");
  expectError(
      replaced(kElements, "  - [arm, push]\n", "  - [arm, push]\n  - [arm, tie.frame_a1]\n"), 6,
      "spring 'tie': frame_a1 is connected to 2 parents");
  // Either order, connectors spelled out.
  auto robot =
      loadYamlString(replaced(kElements, "[arm, tie.frame_a2]", "[tie.frame_a2, arm.frame_b]"));
  auto ref = loadYamlString(kElements);
  ASSERT_EQ(robot->model().springs.size(), 1u);
  EXPECT_EQ(robot->model().springs[0].body_b, ref->model().springs[0].body_b);
  EXPECT_EQ(robot->model().springs[0].point_b, ref->model().springs[0].point_b);
}

// `assembly:` on a joint: where init() closes the loops, and the dependent
// joint's guess that picks the branch. The parallelogram drawn flat closes on
// its parallelogram branch with it, and warns without it.
TEST(YamlClosedLoops, AssemblyPicksTheBranch) {
  const std::string text = R"(name: parallelogram
components:
  - {name: base, type: base}
  - {name: crank, type: revolute, axis: z, assembly: 0.3}
  - {name: l1, type: link, placement: {xyz: [0.2, 0, 0]}, mass: 1, inertia: {ixx: 1e-3, iyy: 1e-3, izz: 1e-3}}
  - {name: off, type: fixed, placement: {xyz: [0.5, 0, 0]}}
  - {name: rocker, type: revolute, axis: z, mode: dependent, assembly: 0.3}
  - {name: l2, type: link, placement: {xyz: [0.2, 0, 0]}, mass: 1, inertia: {ixx: 1e-3, iyy: 1e-3, izz: 1e-3}}
  - {name: coupler, type: connecting_rod}
connect:
  - [base, crank, l1, coupler.frame_a1]
  - [base, off, rocker, l2, coupler.frame_a2]
)";
  auto robot = loadYamlString(text);
  const Model& m = robot->model();
  EXPECT_TRUE(m.warnings.empty());
  Data d(m);
  forwardKinematics(m, d, VectorX::Constant(1, 1.1));
  EXPECT_NEAR(d.q_tree(m.idx_q[m.jointId("rocker")]), 1.1, 1e-12);
  auto flat =
      loadYamlString(replaced(replaced(text, ", assembly: 0.3}", "}"), ", assembly: 0.3}", "}"));
  ASSERT_EQ(flat->model().warnings.size(), 1u);
  EXPECT_NE(flat->model().warnings[0].find("near a singular configuration"), std::string::npos);
  expectError(replaced(text, "assembly: 0.3}", "assembly: up}"), 4,
              "revolute 'crank' 'assembly' must be a number");
}

}  // namespace
