#include "bench_dynamics.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

namespace modyn::bench {

namespace {

// solo12's moving joints depth-first from the root (urdfdom's child order, as
// bench_common does for the arms) and their limits clamped to [-pi, pi].
void collect(const urdf::Link& link, std::vector<std::string>& names, std::vector<std::array<double, 2>>& ranges) {
  for (const urdf::JointSharedPtr& j : link.child_joints) {
    if (j->type != urdf::Joint::FIXED) {
      if (j->type != urdf::Joint::REVOLUTE || !j->limits)
        throw std::runtime_error("solo12: expected revolute joints with limits only, '" + j->name + "' is not");
      names.push_back(j->name);
      ranges.push_back({std::max(-M_PI, j->limits->lower), std::min(M_PI, j->limits->upper)});
    }
    for (const urdf::LinkSharedPtr& c : link.child_links)
      if (c->name == j->child_link_name) collect(*c, names, ranges);
  }
}

BenchRobot makeSolo12() {
  BenchRobot r;
  r.name = "solo12";
  r.urdf = std::string(MODYN_SHARED_DIR) + "/robots/solo12.urdf";
  r.tool = "FL_FOOT";  // unused by the dynamics benchmarks
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(r.urdf);
  if (!model) throw std::runtime_error(r.urdf + ": urdfdom could not parse it");
  std::vector<std::array<double, 2>> ranges;
  collect(*model->getRoot(), r.joints, ranges);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < kConfigurations; ++k) {
    std::vector<double> q;
    for (const auto& [lo, hi] : ranges) q.push_back(lo + (hi - lo) * u(rng));
    r.q.push_back(std::move(q));
  }
  return r;
}

double relDiff(const std::vector<double>& x, const std::vector<double>& ref) {
  if (x.size() != ref.size()) return INFINITY;
  double d = 0.0, s = 0.0;
  for (size_t i = 0; i < x.size(); ++i) d = std::max(d, std::abs(x[i] - ref[i])), s = std::max(s, std::abs(ref[i]));
  return s > 0.0 ? d / s : d;
}

}  // namespace

const std::vector<const BenchRobot*>& dynamicsRobots() {
  static const BenchRobot solo12 = makeSolo12();
  static const std::vector<const BenchRobot*> robots = {&benchRobot("ur5"), &benchRobot("panda"), &solo12};
  return robots;
}

const BenchRobot& dynamicsRobot(const std::string& name) {
  for (const BenchRobot* r : dynamicsRobots())
    if (r->name == name) return *r;
  throw std::runtime_error("no dynamics benchmark robot '" + name + "'");
}

const DynamicsState& dynamicsState(const BenchRobot& robot, int config) {
  static std::map<std::string, std::vector<DynamicsState>> states;
  auto it = states.find(robot.name);
  if (it == states.end()) {
    std::mt19937_64 rng(robot.joints.size() * 1000 + 17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<DynamicsState> s(kConfigurations);
    for (DynamicsState& st : s)
      for (size_t j = 0; j < robot.joints.size(); ++j) {
        st.v.push_back(u(rng));
        st.a.push_back(u(rng));
        st.tau.push_back(u(rng));
      }
    it = states.emplace(robot.name, std::move(s)).first;
  }
  return it->second.at(config);
}

// KDL runs the same recursions on the same parameters: 1e-9 relative. MuJoCo
// diagonalises each body inertia when it compiles the URDF, which perturbs
// Panda's and solo12's links by up to ~1e-7 relative (tests/test_dynamics_compare.cpp
// measures it precisely); 1e-6 here only guards against timing different problems.
bool dynamicsAgree() {
  static const bool ok = [] {
    bool good = true;
    for (const BenchRobot* r : dynamicsRobots()) {
      double k[3] = {0, 0, 0}, m[3] = {0, 0, 0};
      for (int c = 0; c < kConfigurations; ++c) {
        const DynamicsResult mo = modynDynamics(*r, c), kd = kdlDynamics(*r, c), mj = mujocoDynamics(*r, c);
        k[0] = std::max(k[0], relDiff(mo.tau, kd.tau));
        if (!kd.M.empty()) k[1] = std::max(k[1], relDiff(mo.M, kd.M));
        if (!kd.ddq.empty()) k[2] = std::max(k[2], relDiff(mo.ddq, kd.ddq));
        m[0] = std::max(m[0], relDiff(mo.tau, mj.tau));
        m[1] = std::max(m[1], relDiff(mo.M, mj.M));
        m[2] = std::max(m[2], relDiff(mo.ddq, mj.ddq));
      }
      std::printf("dynamics cross-check %-6s (%d states), max relative difference tau / M / ddq: "
                  "KDL %.1e / %.1e / %.1e, MuJoCo %.1e / %.1e / %.1e\n",
                  r->name.c_str(), kConfigurations, k[0], k[1], k[2], m[0], m[1], m[2]);
      good = good && k[0] < 1e-9 && k[1] < 1e-9 && k[2] < 1e-9 && m[0] < 1e-6 && m[1] < 1e-6 && m[2] < 1e-6;
    }
    if (!good) std::fprintf(stderr, "modyn_bench: the libraries disagree on the dynamics; not timing them\n");
    return good;
  }();
  return ok;
}

}  // namespace modyn::bench
