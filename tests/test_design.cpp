// Task-based design (docs/design.md): the task file's errors, the collision
// distances against sampling, the count of distinct assemblies against a
// brute-force count by the generated models' kinematics and dynamics, the
// static torques against the potential energy's gradient, and the designs
// the issue asks for (a 6-dof task, fewest dof, a heavy payload, the genetic
// search against the enumeration, no feasible assembly).
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "modyn/design/collision.hpp"
#include "modyn/design/design.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/sanitizers.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using namespace modyn::design;

namespace {

const modular::Catalogue& designCatalogue() {
  static const modular::Catalogue cat =
      modular::loadCatalogue(test::sourcePath("models/modules_catalog.yaml"));
  return cat;
}

int linkIndexOf(const std::string& name) {
  const auto& links = designCatalogue().links;
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

int jointIndexOf(const std::string& name) {
  const auto& joints = designCatalogue().joints;
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

// A task text: base plate, gripper, the inventory and pose lines given.
std::string designTaskText(const std::string& inventory, const std::string& poses,
                           const std::string& extra = "") {
  return "base: {module: BASE_PLATE}\ntool: {module: GRIPPER}\ninventory: " + inventory +
         "\nposes:\n" + poses + extra;
}

Task designTask(const std::string& text) {
  Task t = loadTaskString(text, "task.yaml");
  checkTask(t, designCatalogue());
  return t;
}

// The tool positions (and with `orientation` the poses) of a candidate at the given q.
std::string posesOf(const SearchSpace& space, const Candidate& c, const std::vector<VectorX>& qs,
                    bool orientation) {
  const std::unique_ptr<Manipulator> robot =
      modular::assemble(*space.catalogue, toAssembly(space, c));
  const Model& m = robot->model();
  Data d(m);
  std::ostringstream s;
  s.precision(17);
  for (const VectorX& q : qs) {
    const Transform& T = framePlacement(m, d, q, m.frameId("tool"));
    s << "  - {xyz: [" << T.p.x() << ", " << T.p.y() << ", " << T.p.z() << "]";
    if (orientation) {
      const Eigen::Quaterniond r(T.R);
      s << ", quaternion: [" << r.w() << ", " << r.x() << ", " << r.y() << ", " << r.z() << "]";
    }
    s << "}\n";
  }
  return s.str();
}

// The 3-dof arm the small tasks are made from: a yaw drive, a cube whose +y
// face carries a shoulder drive, the 300 mm tube, the linear axis (parallel
// to the shoulder's), the gripper: three position degrees of freedom.
Candidate threeDofArm(const std::string& shoulder = "RD60") {
  Candidate c;
  c.joints = {jointIndexOf("RD60"), jointIndexOf(shoulder), jointIndexOf("LA300")};
  c.links = {{linkIndexOf("CUBE100"), 1, 5}, {linkIndexOf("OFFSET300"), 1, 2}};
  return c;
}

const std::vector<VectorX>& threeDofConfigurations() {
  static const std::vector<VectorX> qs = {
      (VectorX(3) << 0.3, 0.5, 0.05).finished(), (VectorX(3) << -1.0, 0.9, 0.12).finished(),
      (VectorX(3) << 2.0, -0.4, 0.2).finished(), (VectorX(3) << 0.8, 1.1, 0.25).finished()};
  return qs;
}

// The position-only task of the 3-dof arm's tool at threeDofConfigurations().
std::string threeDofTask(const std::string& inventory, const std::string& extra = "",
                         const std::string& shoulder = "RD60") {
  Task probe = designTask(designTaskText(inventory, "  - {xyz: [0, 0, 1]}\n"));
  const SearchSpace space = makeSearchSpace(designCatalogue(), probe);
  return designTaskText(inventory,
                        posesOf(space, threeDofArm(shoulder), threeDofConfigurations(), false),
                        "ik: {restarts: 12}\n" + extra);
}

int countOf(const Candidate& c, const std::string& joint) {
  int n = 0;
  for (int j : c.joints) n += j == jointIndexOf(joint) ? 1 : 0;
  return n;
}

TEST(DesignTask, ReadsEveryKey) {
  const Task t = designTask(designTaskText(
      "{RD80: 2, CUBE100: 1}",
      "  - {xyz: [0.45, 0.10, 0.30], rpy: [3.14159, 0, 0]}\n  - {xyz: [0.30, -0.20, 0.20]}\n",
      "tolerance: {position: 1.0e-4, orientation: 1.0e-3}\npayload: {mass: 2, com: [0, 0, 0.05]}\n"
      "paths:\n  - {from: 1, to: 2, type: cartesian, samples: 5, duration: 2}\n"
      "obstacles:\n  - {center: [0.5, 0, 0.1], size: [0.1, 0.2, 0.3], rpy: [0, 0, 0.5]}\n"
      "limits: {max_modules: 9, max_dof: 3}\ncollision: {radius: 0.02, self: false}\nik: "
      "{restarts: 7, seed: 3}\n"));
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_FALSE(t.poses[0].position_only);
  EXPECT_TRUE(t.poses[1].position_only);
  EXPECT_EQ(t.poses[1].line, 6);
  EXPECT_NEAR(t.poses[0].pose.R(2, 2), -1.0, 1e-9);
  ASSERT_EQ(t.inventory.size(), 2u);
  EXPECT_EQ(t.inventory[0].module, "RD80");
  EXPECT_EQ(t.inventory[0].count, 2);
  EXPECT_EQ(t.payload_mass, 2.0);
  ASSERT_EQ(t.paths.size(), 1u);
  EXPECT_EQ(t.paths[0].kind, TaskPath::Kind::Cartesian);
  EXPECT_EQ(t.paths[0].to, 1);
  ASSERT_EQ(t.obstacles.size(), 1u);
  EXPECT_NEAR(t.obstacles[0].R(0, 0), std::cos(0.5), 1e-15);
  EXPECT_EQ(t.max_modules, 9);
  EXPECT_EQ(t.max_dof, 3);
  EXPECT_EQ(t.collision_radius, 0.02);
  EXPECT_FALSE(t.self_collision);
  EXPECT_EQ(t.ik_restarts, 7);
}

TEST(DesignTask, BadInputNamesFileAndLine) {
  using test::expectErrorContaining;
  const std::string pose = "  - {xyz: [0.3, 0, 0.3]}\n";
  expectErrorContaining<ParseError>(
      [&] { designTask(designTaskText("{RD60: 2}", "  - {xyz: [.nan, 0, 0.3]}\n")); },
      {"task.yaml:5:", "task pose 1 'xyz'", "finite"});
  expectErrorContaining<ParseError>(
      [&] { designTask(designTaskText("{RD61: 2}", pose)); },
      {"task.yaml:3:", "'RD61'", "not in catalogue 'modkit'", "did you mean 'RD60'"});
  expectErrorContaining<ParseError>([&] { designTask(designTaskText("{}", pose)); },
                                    {"task.yaml:3:", "non-empty mapping"});
  expectErrorContaining<ParseError>([&] { designTask(designTaskText("{CUBE100: 1}", pose)); },
                                    {"task.yaml:3:", "no joint module"});
  expectErrorContaining<ParseError>([&] { designTask(designTaskText("{RD60: 0}", pose)); },
                                    {"task.yaml:3:", "at least 1"});
  expectErrorContaining<ParseError>(
      [&] { designTask(designTaskText("{RD60: 1}", pose, "colour: red\n")); },
      {"task.yaml:6:", "colour"});
  expectErrorContaining<ParseError>([&] { designTask(designTaskText("{RD60: 1}", "")); },
                                    {"task.yaml:4:", "non-empty list"});
  expectErrorContaining<ParseError>(
      [&] { designTask(designTaskText("{RD60: 1}", pose, "paths:\n  - {from: 1, to: 3}\n")); },
      {"task.yaml:7:", "'to' must name a pose, 1 to 1"});
  expectErrorContaining<ParseError>(
      [&] {
        designTask(
            "base: {module: GRIPPER}\ntool: {module: GRIPPER}\ninventory: {RD60: 1}\nposes:\n" +
            pose);
      },
      {"task.yaml:1:", "not a base module"});
}

TEST(DesignObjective, WeightsAndScore) {
  const ObjectiveWeights w = parseObjective("mass=1,torque=0.01,manipulability=2");
  EXPECT_EQ(w.mass, 1.0);
  EXPECT_EQ(w.torque, 0.01);
  EXPECT_EQ(w.manipulability, 2.0);
  EXPECT_EQ(w.modules + w.dof, 0.0);
  Objectives o;
  o.mass = 12.5;
  o.torque = 30.0;
  o.manipulability = 0.25;
  EXPECT_DOUBLE_EQ(w.score(o), 12.5 + 0.3 - 0.5);
  EXPECT_EQ(parseObjective("dof").dof, 1.0);
  EXPECT_ERROR(parseObjective("speed"), ArgumentError, "unknown objective 'speed'");
  EXPECT_ERROR(parseObjective("mass=heavy"), ArgumentError, "the weight must be a number");
  EXPECT_ERROR(parseObjective("mass=-1"), ArgumentError, "finite and >= 0");
  EXPECT_ERROR(parseObjective(""), ArgumentError, "empty objective");
}

TEST(DesignCollision, DistancesAgreeWithSampling) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&] { return Vector3(u(rng), u(rng), u(rng)); };
  const int n = 400;
  for (int trial = 0; trial < 30; ++trial) {
    const Vector3 p0 = vec(), p1 = vec(), q0 = vec(), q1 = vec();
    double sampled = 1e9;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        sampled = std::min(sampled, (p0 + (p1 - p0) * i / n - q0 - (q1 - q0) * j / n).norm());
    const double d = segmentDistance(p0, p1, q0, q1);
    // The exact minimum is below every sample and within one sample step of the best.
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GE(d, sampled - ((p1 - p0).norm() + (q1 - q0).norm()) / n);

    ObstacleBox box;
    box.center = 0.3 * vec();
    box.size = Vector3(0.2 + 0.5 * std::abs(u(rng)), 0.2 + 0.5 * std::abs(u(rng)),
                       0.2 + 0.5 * std::abs(u(rng)));
    box.R = Eigen::AngleAxisd(u(rng) * M_PI, vec().normalized()).toRotationMatrix();
    double box_sampled = 1e9;
    for (int i = 0; i <= 20 * n; ++i) {
      // Point to box: the nearest point of the box is the point clamped into it.
      const Vector3 x = box.R.transpose() * (p0 + (p1 - p0) * i / (20 * n) - box.center);
      const Vector3 h = box.size / 2;
      box_sampled = std::min(box_sampled, (x - x.cwiseMax(-h).cwiseMin(h)).norm());
    }
    const double db = segmentBoxDistance(p0, p1, box);
    EXPECT_LE(db, box_sampled + 1e-9);
    EXPECT_GE(db, box_sampled - (p1 - p0).norm() / (20 * n) - 1e-9);
  }
  ObstacleBox unit;
  unit.size = Vector3::Ones();
  EXPECT_EQ(segmentBoxDistance(Vector3(-2, 0, 0), Vector3(2, 0.1, 0), unit), 0.0);
  EXPECT_NEAR(segmentBoxDistance(Vector3(1, 1, -3), Vector3(1, 1, 3), unit), std::sqrt(0.5), 1e-9);
}

// A brute-force count of the distinct robots of a small inventory: every
// labelled assembly (each module instance its own, every port pair), its
// generated model's tool pose at three random configurations and its inverse
// dynamics at a random state; equal robots give equal numbers.
TEST(DesignSearchSpace, DistinctCountMatchesBruteForce) {
  const int max_dof = test::releaseOr(3, 2);
  const Task task = designTask(designTaskText(
      "{RD60: 2, RD80: 1, CUBE100: 1, ELBOW90: 1, EXT150: 1}", "  - {xyz: [0.3, 0, 0.3]}\n",
      "limits: {max_dof: " + std::to_string(max_dof) + "}\n"));
  const SearchSpace space = makeSearchSpace(designCatalogue(), task);
  const Enumeration en = enumerateAssemblies(space);
  EXPECT_EQ(static_cast<double>(en.generated), countSequences(space));

  const std::vector<int> joint_instances = {jointIndexOf("RD60"), jointIndexOf("RD60"),
                                            jointIndexOf("RD80")};
  const std::vector<int> link_instances = {linkIndexOf("CUBE100"), linkIndexOf("ELBOW90"),
                                           linkIndexOf("EXT150")};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  std::vector<VectorX> qs(4 * 3);
  for (VectorX& q : qs) q = VectorX::NullaryExpr(max_dof, [&](Eigen::Index) { return u(rng); });
  std::set<std::vector<long long>> robots;
  size_t labelled = 0;
  // Ordered choices of distinct instances, then every port pair of each link.
  std::vector<int> ji, li;
  std::function<void(Candidate&, size_t)> ports = [&](Candidate& c, size_t k) {
    if (k == c.links.size()) {
      ++labelled;
      const std::unique_ptr<Manipulator> robot =
          modular::assemble(designCatalogue(), toAssembly(space, c));
      const Model& m = robot->model();
      Data d(m);
      std::vector<long long> key;
      const auto push = [&](double v) { key.push_back(std::llround(v * 1e6)); };
      for (int s = 0; s < 3; ++s) {
        const Transform& T =
            framePlacement(m, d, qs[static_cast<size_t>(s)].head(m.nq), m.frameId("tool"));
        for (int i = 0; i < 3; ++i) {
          push(T.p(i));
          for (int j = 0; j < 3; ++j) push(T.R(i, j));
        }
      }
      const VectorX& tau = rnea(m, d, qs[3].head(m.nq), qs[4].head(m.nv), qs[5].head(m.nv));
      for (Eigen::Index i = 0; i < tau.size(); ++i) push(tau(i));
      robots.insert(key);
      return;
    }
    const auto& lm = designCatalogue().links[static_cast<size_t>(c.links[k].module)];
    for (int i = 1; i <= static_cast<int>(lm.ports.size()); ++i)
      for (int o = 1; o <= static_cast<int>(lm.ports.size()); ++o) {
        if (i == o) continue;
        c.links[k].in_port = i;
        c.links[k].out_port = o;
        ports(c, k + 1);
      }
  };
  std::function<void(int, std::vector<bool>&, std::vector<bool>&)> choose =
      [&](int n, std::vector<bool>& jused, std::vector<bool>& lused) {
        if (static_cast<int>(ji.size()) < n) {
          for (size_t i = 0; i < joint_instances.size(); ++i)
            if (!jused[i]) {
              jused[i] = true;
              ji.push_back(joint_instances[i]);
              choose(n, jused, lused);
              ji.pop_back();
              jused[i] = false;
            }
          return;
        }
        if (static_cast<int>(li.size()) < n - 1) {
          for (size_t i = 0; i < link_instances.size(); ++i)
            if (!lused[i]) {
              lused[i] = true;
              li.push_back(link_instances[i]);
              choose(n, jused, lused);
              li.pop_back();
              lused[i] = false;
            }
          return;
        }
        Candidate c;
        c.joints = ji;
        for (int l : li) c.links.push_back({l, 1, 2});
        ports(c, 0);
      };
  for (int n = 1; n <= max_dof; ++n) {
    std::vector<bool> jused(joint_instances.size(), false), lused(link_instances.size(), false);
    choose(n, jused, lused);
  }
  EXPECT_EQ(en.candidates.size(), robots.size())
      << labelled << " labelled assemblies, " << en.generated << " sequences";
  EXPECT_LT(en.candidates.size(), en.generated);  // identical drives and port symmetries pruned
  EXPECT_LT(en.generated, labelled);
  std::cout << "distinct robots " << en.candidates.size() << " of " << en.generated
            << " sequences and " << labelled << " labelled assemblies\n";
}

// The static torque with the payload is the gradient of the potential energy
// (the model's and the payload's), by central differences.
TEST(DesignEvaluate, StaticTorqueIsPotentialGradient) {
  const std::string text = threeDofTask("{RD60: 1, RD80: 1, LA300: 1, CUBE100: 1, OFFSET300: 1}",
                                        "payload: {mass: 1.5, com: [0.01, -0.02, 0.04]}\n", "RD80");
  const Task task = designTask(text);
  const SearchSpace space = makeSearchSpace(designCatalogue(), task);
  const Candidate arm = threeDofArm("RD80");
  const Evaluator ev(space, task, parseObjective("torque"));
  const Evaluation e = ev.evaluate(arm);
  ASSERT_TRUE(e.feasible) << e.reason;
  const std::unique_ptr<Manipulator> robot =
      modular::assemble(designCatalogue(), toAssembly(space, arm));
  const Model& m = robot->model();
  Data d(m);
  const int tool = m.frameId("tool");
  const auto energy = [&](const VectorX& q) {
    const Transform& T = framePlacement(m, d, q, tool);
    return potentialEnergy(m, d, q) + task.payload_mass * 9.81 * (T.R * task.payload_com + T.p).z();
  };
  double peak = 0.0;
  for (const PoseResult& p : e.poses) {
    ASSERT_TRUE(p.reached);
    EXPECT_LT(p.position_error, task.position_tolerance);
    for (Eigen::Index i = 0; i < m.nv; ++i) {
      const double h = 1e-6;
      VectorX a = p.q, b = p.q;
      a(i) += h;
      b(i) -= h;
      peak = std::max(peak, std::abs((energy(a) - energy(b)) / (2 * h)));
    }
  }
  EXPECT_NEAR(e.objectives.torque, peak, 1e-5 * peak);
}

// Fewest dof: the task of the 3-dof arm, which no 2-dof chain reaches.
TEST(DesignRun, FewestDofIsThree) {
  const Task task =
      designTask(threeDofTask("{RD60: 2, LA300: 1, CUBE100: 1, OFFSET300: 1, ELBOW90: 1}"));
  DesignOptions o;
  o.objective = parseObjective("dof");
  const DesignResult r = runDesign(designCatalogue(), task, o);
  ASSERT_TRUE(r.ok()) << r.failureMessage(task);
  EXPECT_EQ(r.ranking.front().evaluation.objectives.dof, 3);
  EXPECT_EQ(r.evaluations, r.distinct);
  std::cout << r.distinct << " distinct of " << r.sequences << " chains, " << r.feasible
            << " feasible, " << r.seconds << " s; best " << r.ranking.front().description << "\n";
  // Every 2-dof chain was evaluated and fails.
  const SearchSpace space = makeSearchSpace(designCatalogue(), task, 0, 2);
  const Enumeration two = enumerateAssemblies(space);
  const Evaluator ev(space, task, o.objective);
  for (const Candidate& c : two.candidates)
    EXPECT_FALSE(ev.evaluate(c).feasible) << space.describe(c);
}

// A payload too heavy for the 60 mm drive's 40 N m at the shoulder: the
// lightest design then has the 80 mm drive there; without it, the 60 mm.
TEST(DesignRun, HeavyPayloadNeedsTheLargerDrive) {
  const std::string inventory = "{RD60: 2, RD80: 1, LA300: 1, CUBE100: 1, OFFSET300: 1}";
  DesignOptions o;
  o.objective = parseObjective("mass");
  o.max_dof = 3;
  const Task light = designTask(threeDofTask(inventory));
  const DesignResult rl = runDesign(designCatalogue(), light, o);
  ASSERT_TRUE(rl.ok()) << rl.failureMessage(light);
  EXPECT_EQ(countOf(rl.ranking.front().candidate, "RD80"), 0) << rl.ranking.front().description;

  const Task heavy =
      designTask(threeDofTask(inventory, "payload: {mass: 10, com: [0, 0, 0.05]}\n"));
  const DesignResult rh = runDesign(designCatalogue(), heavy, o);
  ASSERT_TRUE(rh.ok()) << rh.failureMessage(heavy);
  const RankedCandidate& best = rh.ranking.front();
  EXPECT_EQ(countOf(best.candidate, "RD80"), 1) << best.description;
  EXPECT_LE(best.evaluation.objectives.torque_ratio, 1.0);
  // The 60 mm arm that was best without the payload now exceeds a limit.
  const SearchSpace space = makeSearchSpace(designCatalogue(), heavy, 0, 3);
  const Evaluation e = Evaluator(space, heavy, o.objective).evaluate(rl.ranking.front().candidate);
  EXPECT_FALSE(e.feasible);
  EXPECT_NE(e.reason.find("more than its module's limit 40"), std::string::npos) << e.reason;
  std::cout << "light: " << rl.ranking.front().description << "\nheavy: " << best.description
            << ", peak " << best.evaluation.objectives.torque << " N m\n";
}

// The genetic search finds the enumerated optimum, the least mass (a sum of
// module masses: equal to rounding for the robots that have it), and the same
// seed gives the same answer on one thread and on two.
TEST(DesignRun, GeneticFindsTheEnumeratedOptimum) {
  const Task task =
      designTask(threeDofTask("{RD60: 2, LA300: 1, CUBE100: 1, OFFSET300: 1, ELBOW90: 1}"));
  DesignOptions o;
  o.objective = parseObjective("mass");
  const DesignResult en = runDesign(designCatalogue(), task, o);
  ASSERT_TRUE(en.ok());
  o.method = Method::Genetic;
  o.genetic.population = 24;
  o.genetic.generations = 15;
  o.threads = 1;
  const DesignResult g1 = runDesign(designCatalogue(), task, o);
  o.threads = 2;
  const DesignResult g2 = runDesign(designCatalogue(), task, o);
  ASSERT_TRUE(g1.ok());
  const double best = en.ranking.front().evaluation.score;
  EXPECT_NEAR(g1.ranking.front().evaluation.score, best, 1e-12 * best)
      << g1.ranking.front().description << " vs " << en.ranking.front().description;
  EXPECT_LE(g1.evaluations, 24u * 16u);
  EXPECT_LT(g1.evaluations, en.evaluations);
  ASSERT_EQ(g1.ranking.size(), g2.ranking.size());
  EXPECT_EQ(g1.evaluations, g2.evaluations);
  for (size_t i = 0; i < g1.ranking.size(); ++i) {
    EXPECT_EQ(g1.ranking[i].candidate, g2.ranking[i].candidate);
    EXPECT_EQ(g1.ranking[i].evaluation.score, g2.ranking[i].evaluation.score);
  }
  std::cout << "genetic: " << g1.evaluations << " evaluations of " << en.evaluations
            << " distinct; best " << g1.ranking.front().description << ", " << best << " kg\n";
}

TEST(DesignRun, NoFeasibleAssemblyNamesThePoseAndTheNearestMiss) {
  const Task task = designTask(designTaskText("{RD60: 2, OFFSET300: 1}",
                                              "  - {xyz: [0.3, 0, 0.3]}\n  - {xyz: [3, 0, 0.3]}\n",
                                              "ik: {restarts: 2}\n"));
  const DesignResult r = runDesign(designCatalogue(), task, DesignOptions{});
  EXPECT_FALSE(r.ok());
  const std::string msg = r.failureMessage(task);
  EXPECT_NE(
      msg.find("task.yaml:6: no assembly of this inventory reaches pose 2; the nearest miss is "),
      std::string::npos)
      << msg;
  EXPECT_NE(msg.find("m by BASE_PLATE - "), std::string::npos) << msg;
  EXPECT_GT(r.nearest[1].position_error, 2.0);
  // Limits that leave no chain at all.
  DesignOptions tight;
  tight.max_modules = 2;
  for (const Method m : {Method::Enumerate, Method::Genetic}) {
    tight.method = m;
    const DesignResult none = runDesign(designCatalogue(), task, tight);
    EXPECT_EQ(none.evaluations, 0u);
    EXPECT_NE(none.failureMessage(task).find(
                  "task.yaml: the inventory admits no assembly within the limits"),
              std::string::npos)
        << none.failureMessage(task);
  }
}

// The example: the inventory of models/modular_6dof_assembly.yaml and
// tool poses of that arm; the design reaches every pose (checked by forward
// kinematics of the assembly file it writes, read back) with no more modules.
TEST(DesignRun, SixDofTaskFromTheModularArm) {
  const modular::AssemblySpec arm =
      modular::loadAssembly(test::sourcePath("models/modular_6dof_assembly.yaml"));
  std::map<std::string, int> counts;
  for (const auto& l : arm.links)
    if (l.module != "BASE_PLATE" && l.module != "GRIPPER") ++counts[l.module];
  for (const auto& j : arm.joints) ++counts[j.module];
  std::string inventory = "{";
  for (const auto& [m, n] : counts)
    inventory += (inventory.size() > 1 ? ", " : "") + m + ": " + std::to_string(n);
  inventory += "}";
  const std::unique_ptr<Manipulator> robot = modular::assemble(designCatalogue(), arm);
  const Model& m = robot->model();
  Data d(m);
  std::ostringstream poses;
  poses.precision(17);
  const std::vector<std::vector<double>> qs = {{0.4, -0.6, 1.1, -0.5, 0.9, 0.3},
                                               {-1.2, -1.0, 0.7, 0.4, -0.8, 1.0}};
  for (const auto& qv : qs) {
    const Transform& T =
        framePlacement(m, d, Eigen::Map<const VectorX>(qv.data(), 6), m.frameId("gripper"));
    const Eigen::Quaterniond r(T.R);
    poses << "  - {xyz: [" << T.p.x() << ", " << T.p.y() << ", " << T.p.z() << "], quaternion: ["
          << r.w() << ", " << r.x() << ", " << r.y() << ", " << r.z() << "]}\n";
  }
  const Task task = designTask(designTaskText(inventory, poses.str(), "ik: {restarts: 6}\n"));
  DesignOptions o;
  o.method = Method::Genetic;
  o.genetic.population = test::releaseOr(100, 10);
  o.genetic.generations = test::releaseOr(100, 2);
  o.max_modules = static_cast<int>(arm.links.size() + arm.joints.size());
  const DesignResult r = runDesign(designCatalogue(), task, o);
  std::cout << r.evaluations << " evaluations, " << r.feasible << " feasible, " << r.seconds
            << " s\n";
  if (test::kUnderSanitizers) return;  // the load is too small to find one; the code ran
  ASSERT_TRUE(r.ok()) << r.failureMessage(task);
  const RankedCandidate& best = r.ranking.front();
  EXPECT_LE(best.evaluation.objectives.modules, o.max_modules);
  std::cout << "best " << best.description << "\n";
  // Read the written assembly back and check every pose by forward kinematics.
  const SearchSpace space = makeSearchSpace(designCatalogue(), task, o.max_modules);
  const modular::AssemblySpec back =
      modular::loadAssemblyString(assemblyYaml(space, best.candidate, "best", ""), "best.yaml");
  const std::unique_ptr<Manipulator> built = modular::assemble(designCatalogue(), back);
  Data bd(built->model());
  for (size_t k = 0; k < task.poses.size(); ++k) {
    const Transform& T = framePlacement(built->model(), bd, best.evaluation.poses[k].q,
                                        built->model().frameId("tool"));
    EXPECT_LT((T.p - task.poses[k].pose.p).norm(), task.position_tolerance);
    EXPECT_LT(Eigen::AngleAxisd(T.R * task.poses[k].pose.R.transpose()).angle(),
              task.orientation_tolerance);
  }
}

// An obstacle where the tool passes half-way along a joint path between two
// poses: the poses are still reached (their solutions stay clear of it) and
// the path's middle sample is the collision.
TEST(DesignEvaluate, ObstacleOnAJointPath) {
  const std::string inventory = "{RD60: 2, LA300: 1, CUBE100: 1, OFFSET300: 1}";
  const std::string path = "paths:\n  - {from: 1, to: 2, type: joint, samples: 3}\n";
  const Task free = designTask(threeDofTask(inventory, path));
  const SearchSpace space = makeSearchSpace(designCatalogue(), free);
  const Candidate arm = threeDofArm();
  const Evaluation e0 = Evaluator(space, free, parseObjective("modules")).evaluate(arm);
  ASSERT_TRUE(e0.feasible) << e0.reason;
  const std::unique_ptr<Manipulator> robot =
      modular::assemble(designCatalogue(), toAssembly(space, arm));
  Data d(robot->model());
  const VectorX mid = 0.5 * (e0.poses[0].q + e0.poses[1].q);
  const Vector3 p = framePlacement(robot->model(), d, mid, robot->model().frameId("tool")).p;
  std::ostringstream box;
  box.precision(17);
  box << path << "obstacles:\n  - {center: [" << p.x() << ", " << p.y() << ", " << p.z()
      << "], size: [0.02, 0.02, 0.02]}\n";
  const Task blocked = designTask(threeDofTask(inventory, box.str()));
  const Evaluation e1 = Evaluator(space, blocked, parseObjective("modules")).evaluate(arm);
  EXPECT_EQ(e1.reached, 4);
  EXPECT_FALSE(e1.feasible);
  EXPECT_NE(e1.reason.find("path 1-2: sample 2 collides: module 6 hits obstacle 1"),
            std::string::npos)
      << e1.reason;
}

}  // namespace
