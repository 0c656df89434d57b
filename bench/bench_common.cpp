#include "bench_common.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

namespace modyn::bench {

namespace {

// Moving joints depth-first from the root, with the range q is drawn from:
// the URDF limits clamped to [-pi, pi] (continuous joints: [-pi, pi]).
void collect(const urdf::Link& link, std::vector<std::string>& names, std::vector<std::array<double, 2>>& ranges) {
  for (const urdf::JointSharedPtr& j : link.child_joints) {
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS ||
        j->type == urdf::Joint::PRISMATIC) {
      double lo = -M_PI, hi = M_PI;
      if (j->type != urdf::Joint::CONTINUOUS && j->limits) {
        lo = std::max(lo, j->limits->lower);
        hi = std::min(hi, j->limits->upper);
      }
      names.push_back(j->name);
      ranges.push_back({lo, hi});
    } else if (j->type != urdf::Joint::FIXED) {
      throw std::runtime_error("benchmark robots may only have revolute, prismatic and fixed joints");
    }
    for (const urdf::LinkSharedPtr& c : link.child_links)
      if (c->name == j->child_link_name) collect(*c, names, ranges);
  }
}

BenchRobot makeRobot(const std::string& name, const std::string& tool, unsigned seed) {
  BenchRobot r;
  r.name = name;
  r.urdf = std::string(MODYN_SHARED_DIR) + "/robots/" + name + ".urdf";
  r.tool = tool;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(r.urdf);
  if (!model) throw std::runtime_error(r.urdf + ": urdfdom could not parse it");
  std::vector<std::array<double, 2>> ranges;
  collect(*model->getRoot(), r.joints, ranges);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < kConfigurations; ++k) {
    std::vector<double> q;
    for (const auto& [lo, hi] : ranges) q.push_back(lo + (hi - lo) * u(rng));
    r.q.push_back(std::move(q));
  }
  return r;
}

}  // namespace

const std::vector<BenchRobot>& benchRobots() {
  static const std::vector<BenchRobot> robots = {makeRobot("ur5", "tool0", 1), makeRobot("panda", "panda_hand_tcp", 2)};
  return robots;
}

const BenchRobot& benchRobot(const std::string& name) {
  for (const BenchRobot& r : benchRobots())
    if (r.name == name) return r;
  throw std::runtime_error("no benchmark robot '" + name + "'");
}

}  // namespace modyn::bench
