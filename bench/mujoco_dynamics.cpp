// MuJoCo's side of the dynamics benchmarks, every pipeline starting from qpos
// (and qvel, qacc or the joint force) as a user calls it:
//   RNEA: mj_kinematics, mj_comPos, mj_comVel, mj_rne(flg_acc = 1)
//         (what mj_rne reads: cinert and cdof from mj_comPos, cvel and cdof_dot
//         from mj_comVel, qacc; gravity enters as the world's acceleration);
//   CRBA: mj_kinematics, mj_comPos, mj_crb (qM, MuJoCo's sparse factor-friendly
//         storage), mj_fullM (the dense n x n matrix, which is what modyn returns);
//   FD:   mj_kinematics, mj_comPos, mj_crb, mj_factorM, mj_comVel,
//         mj_rne(flg_acc = 0) for the bias forces, qfrc = tau - bias,
//         mj_solveM: the smooth part of mj_forward (no actuators, tendons,
//         sensors, collision or constraints, which these models do not have).
#include <benchmark/benchmark.h>

#include <exception>
#include <map>
#include <memory>

#include "bench_dynamics.hpp"
#include "mujoco_model.hpp"

namespace modyn::bench {

namespace {

struct MujocoDynCase {
  std::unique_ptr<MujocoRobot> robot;
  std::vector<int> dof;  // dof of BenchRobot joint k
  std::vector<std::vector<mjtNum>> qpos, qvel, qacc, tau;
  std::vector<mjtNum> out, M, qfrc;  // results / scratch
};

MujocoDynCase& mujocoDynCase(const BenchRobot& r) {
  static std::map<std::string, MujocoDynCase> cases;
  auto it = cases.find(r.name);
  if (it != cases.end()) return it->second;
  MujocoDynCase& c = cases[r.name];
  c.robot = std::make_unique<MujocoRobot>(r.urdf);
  const mjModel* m = c.robot->model();
  if (static_cast<size_t>(m->nv) != r.joints.size() || m->nq != m->nv)
    throw std::runtime_error(r.name + ": MuJoCo has " + std::to_string(m->nv) + " dofs");
  for (const std::string& j : r.joints) {
    if (c.robot->qposOf(j) != c.robot->dofOf(j)) throw std::runtime_error(r.name + ": qpos and dof differ");
    c.dof.push_back(c.robot->dofOf(j));
  }
  auto toMujoco = [&](const std::vector<double>& x) {
    std::vector<mjtNum> y(m->nv, 0.0);
    for (size_t k = 0; k < x.size(); ++k) y[c.dof[k]] = x[k];
    return y;
  };
  for (int k = 0; k < kConfigurations; ++k) {
    const DynamicsState& s = dynamicsState(r, k);
    c.qpos.push_back(toMujoco(r.q[k]));
    c.qvel.push_back(toMujoco(s.v));
    c.qacc.push_back(toMujoco(s.a));
    c.tau.push_back(toMujoco(s.tau));
  }
  c.out.assign(m->nv, 0.0);
  c.qfrc.assign(m->nv, 0.0);
  c.M.assign(m->nv * m->nv, 0.0);
  return c;
}

void rnea(const mjModel* m, mjData* d, MujocoDynCase& c, int k) {
  mju_copy(d->qpos, c.qpos[k].data(), m->nq);
  mju_copy(d->qvel, c.qvel[k].data(), m->nv);
  mju_copy(d->qacc, c.qacc[k].data(), m->nv);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 1, c.out.data());
}

void crba(const mjModel* m, mjData* d, MujocoDynCase& c, int k) {
  mju_copy(d->qpos, c.qpos[k].data(), m->nq);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_fullM(m, c.M.data(), d->qM);
}

void forwardDynamics(const mjModel* m, mjData* d, MujocoDynCase& c, int k) {
  mju_copy(d->qpos, c.qpos[k].data(), m->nq);
  mju_copy(d->qvel, c.qvel[k].data(), m->nv);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_factorM(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 0, d->qfrc_bias);
  mju_sub(c.qfrc.data(), c.tau[k].data(), d->qfrc_bias, m->nv);
  mj_solveM(m, d, d->qacc, c.qfrc.data(), 1);
}

MujocoDynCase* setUp(benchmark::State& state, const char* robot) {
  try {
    if (!dynamicsAgree()) {
      state.SkipWithError("libraries disagree on the dynamics (see the cross-check)");
      return nullptr;
    }
    return &mujocoDynCase(dynamicsRobot(robot));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

template <void (*F)(const mjModel*, mjData*, MujocoDynCase&, int)>
void bench(benchmark::State& state, const char* robot) {
  MujocoDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  const mjModel* m = c->robot->model();
  mjData* d = c->robot->data();
  int k = 0;
  for (auto _ : state) {
    F(m, d, *c, k);
    benchmark::DoNotOptimize(c->out.data());
    benchmark::DoNotOptimize(c->M.data());
    benchmark::DoNotOptimize(d->qacc);
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

const bool registered = [] {
  for (const char* r : kDynamicsRobotNames) {
    const std::string n = r;
    benchmark::RegisterBenchmark(("RNEA/" + n + "/mujoco_kinematics+comPos+comVel+rne").c_str(), bench<rnea>, r);
    benchmark::RegisterBenchmark(("CRBA/" + n + "/mujoco_kinematics+comPos+crb+fullM").c_str(), bench<crba>, r);
    benchmark::RegisterBenchmark(("ABA/" + n + "/mujoco_kinematics+comPos+crb+factorM+comVel+rne+solveM").c_str(),
                                 bench<forwardDynamics>, r);
  }
  return true;
}();

}  // namespace

DynamicsResult mujocoDynamics(const BenchRobot& r, int config) {
  MujocoDynCase& c = mujocoDynCase(r);
  const mjModel* m = c.robot->model();
  mjData* d = c.robot->data();
  const size_t n = r.joints.size();
  DynamicsResult out;
  rnea(m, d, c, config);
  crba(m, d, c, config);
  forwardDynamics(m, d, c, config);
  out.M.resize(n * n);
  for (size_t i = 0; i < n; ++i) {
    out.tau.push_back(c.out[c.dof[i]]);
    out.ddq.push_back(d->qacc[c.dof[i]]);
    for (size_t j = 0; j < n; ++j) out.M[i * n + j] = c.M[c.dof[i] * m->nv + c.dof[j]];
  }
  return out;
}

}  // namespace modyn::bench
