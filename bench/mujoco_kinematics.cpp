// MuJoCo's side of the kinematics benchmarks. MuJoCo has no partial FK:
// mj_kinematics computes every body (plus sites and geoms, of which these
// models have none); mj_jac needs mj_comPos (cdof, subtree centres of mass).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench_common.hpp"
#include "mujoco_model.hpp"

namespace modyn::bench {

namespace {

struct MujocoCase {
  std::unique_ptr<MujocoRobot> robot;
  MujocoRobot::LinkFrame tool;
  std::vector<std::vector<mjtNum>> qpos;  // the shared configurations as qpos
  std::vector<int> dof;                   // dof of each BenchRobot joint
  std::vector<mjtNum> jacp, jacr;         // 3 x nv each
};

MujocoCase& mujocoCase(const BenchRobot& r) {
  static std::map<std::string, MujocoCase> cases;
  auto it = cases.find(r.name);
  if (it != cases.end()) return it->second;
  MujocoCase& c = cases[r.name];
  c.robot = std::make_unique<MujocoRobot>(r.urdf);
  const mjModel* m = c.robot->model();
  if (static_cast<size_t>(m->nv) != r.joints.size())
    throw std::runtime_error(r.name + ": MuJoCo has " + std::to_string(m->nv) + " dofs");
  c.tool = c.robot->linkFrame(r.tool);
  for (const std::string& j : r.joints) c.dof.push_back(c.robot->dofOf(j));
  for (const auto& qs : r.q) {
    std::vector<mjtNum> qpos(m->qpos0, m->qpos0 + m->nq);
    for (size_t k = 0; k < r.joints.size(); ++k) qpos[c.robot->qposOf(r.joints[k])] = qs[k];
    c.qpos.push_back(qpos);
  }
  c.jacp.assign(3 * m->nv, 0.0);
  c.jacr.assign(3 * m->nv, 0.0);
  return c;
}

// Tool pose: all bodies, then the tool frame on its (fused) body.
void toolPose(benchmark::State& state, const BenchRobot* r) {
  MujocoCase& c = mujocoCase(*r);
  const mjModel* m = c.robot->model();
  mjData* d = c.robot->data();
  mjtNum R[9], p[3];
  int k = 0;
  for (auto _ : state) {
    mju_copy(d->qpos, c.qpos[k].data(), m->nq);
    mj_kinematics(m, d);
    linkPose(d, c.tool, R, p);
    benchmark::DoNotOptimize(R);
    benchmark::DoNotOptimize(p);
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void kinematicsComPos(benchmark::State& state, const BenchRobot* r) {
  MujocoCase& c = mujocoCase(*r);
  const mjModel* m = c.robot->model();
  mjData* d = c.robot->data();
  int k = 0;
  for (auto _ : state) {
    mju_copy(d->qpos, c.qpos[k].data(), m->nq);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    benchmark::DoNotOptimize(d->cdof);
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

// Tool Jacobian from q: mj_kinematics + mj_comPos + mj_jac at the tool origin.
void jacobian(benchmark::State& state, const BenchRobot* r) {
  MujocoCase& c = mujocoCase(*r);
  const mjModel* m = c.robot->model();
  mjData* d = c.robot->data();
  mjtNum R[9], p[3];
  int k = 0;
  for (auto _ : state) {
    mju_copy(d->qpos, c.qpos[k].data(), m->nq);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    linkPose(d, c.tool, R, p);
    mj_jac(m, d, c.jacp.data(), c.jacr.data(), p, c.tool.body);
    benchmark::DoNotOptimize(c.jacp.data());
    benchmark::DoNotOptimize(c.jacr.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

}  // namespace

ToolResult mujocoTool(const BenchRobot& r, int config) {
  MujocoCase& c = mujocoCase(r);
  const mjModel* m = c.robot->model();
  mjData* d = c.robot->data();
  mju_copy(d->qpos, c.qpos[config].data(), m->nq);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  ToolResult out;
  mjtNum R[9], p[3];
  linkPose(d, c.tool, R, p);
  for (int i = 0; i < 9; ++i) out.pose[i] = R[i];
  for (int i = 0; i < 3; ++i) out.pose[9 + i] = p[i];
  mj_jac(m, d, c.jacp.data(), c.jacr.data(), p, c.tool.body);
  const size_t n = r.joints.size();
  out.jacobian.assign(6 * n, 0.0);
  for (size_t k = 0; k < n; ++k)
    for (int row = 0; row < 3; ++row) {
      out.jacobian[row * n + k] = c.jacp[row * m->nv + c.dof[k]];
      out.jacobian[(row + 3) * n + k] = c.jacr[row * m->nv + c.dof[k]];
    }
  return out;
}

void registerMujocoKinematics() {
  for (const BenchRobot& r : benchRobots()) {
    benchmark::RegisterBenchmark(("ToolPose/" + r.name + "/mujoco_mj_kinematics+tool").c_str(), toolPose, &r);
    benchmark::RegisterBenchmark(("ToolPose/" + r.name + "/mujoco_mj_kinematics+mj_comPos").c_str(),
                                 kinematicsComPos, &r);
    benchmark::RegisterBenchmark(("Jacobian/" + r.name + "/mujoco_mj_kinematics+mj_comPos+mj_jac").c_str(),
                                 jacobian, &r);
  }
}

}  // namespace modyn::bench
