// modyn_ik_bench: inverse kinematics success-rate study in the field's protocol
// (as in the TRAC-IK comparisons): N random joint vectors uniform within the
// limits, their forward-kinematics poses as targets, every solver seeded at
// the middle of the joint limits, tolerance 1e-5, 5 ms budget per target.
// modyn's numerical solver (POE and D-H formulations) runs next to KDL's
// ChainIkSolverPos_NR_JL and ChainIkSolverPos_LMA (default and unit weights),
// each with random restarts until it reports success or the budget is spent.
// Every answer is then checked here with modyn's forward kinematics: solved
// means |dp| <= 1e-5 m, rotation angle <= 1e-4 rad and q within the limits
// (revolute answers outside the limits are first shifted by multiples of 2 pi
// when that brings them inside, which KDL's LMA, having no limits, needs).
//
//   modyn_ik_bench [--targets N] [--budget-us B] [--robots ur5,panda,iiwa14]
//                  [--seed S] [--no-kdl]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "ik_bench.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modyn.hpp"

using namespace modyn;
using namespace modyn::ikbench;

namespace {

struct Robot {
  const char* name;
  const char* tip;
};
const Robot kRobots[] = {{"ur5", "tool0"}, {"panda", "panda_hand_tcp"}, {"iiwa14", "iiwa_link_ee"}};

struct Stats {
  std::string solver;
  int solved = 0, claimed = 0, claimed_but_wrong = 0, n = 0;
  std::vector<double> time_us;
  double cpu_us = 0.0;
  double solved_time = 0.0;
};

// CPU time of this thread, us: unlike wall time it does not count the time
// the thread waits for a core on a loaded machine.
double threadCpuUs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void printRow(const std::string& robot, const Stats& s) {
  double mean = 0.0;
  for (double t : s.time_us) mean += t;
  mean /= std::max<size_t>(1, s.time_us.size());
  std::printf("| %-7s | %-27s | %7.2f %% | %9.1f | %9.1f | %11.1f | %8.1f | %5d |\n", robot.c_str(),
              s.solver.c_str(), 100.0 * s.solved / s.n, mean, median(s.time_us),
              s.solved ? s.solved_time / s.solved : 0.0, s.cpu_us / s.n, s.claimed_but_wrong);
}

}  // namespace

int main(int argc, char** argv) {
  int ntargets = 10000;
  double budget_us = 5000.0;
  const double tol = 1e-5;
  std::uint64_t seed = 2024;
  bool kdl = true;
  std::string robots = "ur5,panda,iiwa14";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "modyn_ik_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--targets") ntargets = std::atoi(next());
    else if (a == "--budget-us") budget_us = std::atof(next());
    else if (a == "--seed") seed = std::strtoull(next(), nullptr, 10);
    else if (a == "--robots") robots = next();
    else if (a == "--no-kdl") kdl = false;
    else {
      std::fprintf(stderr, "usage: modyn_ik_bench [--targets N] [--budget-us B] [--robots a,b] [--seed S] [--no-kdl]\n");
      return 2;
    }
  }
  if (ntargets <= 0 || budget_us <= 0) {
    std::fprintf(stderr, "modyn_ik_bench: --targets and --budget-us must be positive\n");
    return 2;
  }
  std::printf("IK study: %d targets per robot, budget %.0f us, solver tolerance %g, seed %llu\n",
              ntargets, budget_us, tol, static_cast<unsigned long long>(seed));
  std::printf("solved = checked by modyn FK: |dp| <= 1e-5 m, angle <= 1e-4 rad, within limits\n\n");
  std::printf("| robot   | solver                      | solved    | mean [us] | median    | mean solved | cpu mean | wrong |\n");
  std::printf("|---------|-----------------------------|-----------|-----------|-----------|-------------|----------|-------|\n");

  std::stringstream list(robots);
  std::string want;
  while (std::getline(list, want, ',')) {
    const Robot* rb = nullptr;
    for (const Robot& r : kRobots)
      if (want == r.name) rb = &r;
    if (!rb) {
      std::fprintf(stderr, "modyn_ik_bench: unknown robot '%s' (ur5, panda, iiwa14)\n", want.c_str());
      return 2;
    }
    const std::string urdf = std::string(MODYN_SHARED_DIR) + "/robots/" + rb->name + ".urdf";
    const auto manip = loadUrdf(urdf);
    const Model& model = manip->model();
    const int frame = model.frameId(rb->tip);
    const std::vector<int> bodies = chainJoints(model, frame);
    IkCase c{rb->name, urdf, rb->tip, {}, {}, {}};
    for (int b : bodies) {
      c.joints.push_back(model.joint_names[b]);
      c.lower.push_back(model.limits[b].lower);
      c.upper.push_back(model.limits[b].upper);
    }
    const int n = static_cast<int>(bodies.size());

    // Targets and the seed configuration.
    std::mt19937_64 rng(seed);
    Data data(model);
    std::vector<Transform> targets;
    targets.reserve(ntargets);
    for (int t = 0; t < ntargets; ++t)
      targets.push_back(framePlacement(model, data, randomConfiguration(model, rng), frame));
    VectorX q0 = VectorX::Zero(model.nq);
    std::vector<double> q0c(n);
    for (int k = 0; k < n; ++k) {
      q0(model.idx_q[bodies[k]]) = 0.5 * (c.lower[k] + c.upper[k]);
      q0c[k] = q0(model.idx_q[bodies[k]]);
    }

    // The independent check: modyn FK on its own Data (revolute joints may be
    // shifted by 2 pi into the limits first).
    Data check(model);
    auto solvedCheck = [&](VectorX& q, const Transform& target) {
      for (int k = 0; k < n; ++k) {
        const int b = bodies[k];
        double& x = q(model.idx_q[b]);
        if (!std::isfinite(x)) return false;
        if (isRevolute(model.joint_type[b])) {
          while (x > c.upper[k] && x - 2 * M_PI >= c.lower[k]) x -= 2 * M_PI;
          while (x < c.lower[k] && x + 2 * M_PI <= c.upper[k]) x += 2 * M_PI;
        }
        if (x < c.lower[k] || x > c.upper[k]) return false;
      }
      const Transform& T = framePlacement(model, check, q, frame);
      const double dp = (T.p - target.p).norm();
      const double angle = Eigen::AngleAxisd(target.R * T.R.transpose()).angle();
      return dp <= 1e-5 && angle <= 1e-4;
    };

    // modyn, POE and D-H formulations.
    for (Formulation f : {Formulation::Poe, Formulation::DenavitHartenberg}) {
      IkOptions o;
      o.formulation = f;
      o.position_tolerance = tol;
      o.orientation_tolerance = tol;
      o.time_budget = std::chrono::microseconds(static_cast<long>(budget_us));
      o.seed = seed + 1;
      NumericalIk ik(model, frame, o);
      Stats s;
      s.solver = f == Formulation::Poe ? "modyn (POE)" : "modyn (D-H)";
      s.n = ntargets;
      IkResult r;
      r.q = q0;
      VectorX q = q0;
      for (const Transform& target : targets) {
        const double c0 = threadCpuUs();
        const auto t0 = std::chrono::steady_clock::now();
        const bool claimed = ik.solve(target, q0, r);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        s.cpu_us += threadCpuUs() - c0;
        s.time_us.push_back(us);
        q = r.q;
        const bool ok = claimed && solvedCheck(q, target);
        s.claimed += claimed;
        s.claimed_but_wrong += claimed && !ok;
        if (ok) {
          ++s.solved;
          s.solved_time += us;
        }
      }
      printRow(rb->name, s);
      std::fflush(stdout);
    }

    if (!kdl) continue;
    for (KdlSolver ks : {KdlSolver::NrJl, KdlSolver::LmaDefault, KdlSolver::LmaUnit}) {
      KdlIk ik(c, ks, tol, seed + 1);
      Stats s;
      s.solver = toString(ks);
      s.n = ntargets;
      std::vector<double> qc;
      VectorX q = q0;
      for (const Transform& target : targets) {
        std::array<double, 12> tg;
        for (int r = 0; r < 3; ++r)
          for (int col = 0; col < 3; ++col) tg[3 * r + col] = target.R(r, col);
        for (int r = 0; r < 3; ++r) tg[9 + r] = target.p(r);
        const double c0 = threadCpuUs();
        const auto t0 = std::chrono::steady_clock::now();
        const bool claimed = ik.solve(tg, q0c, budget_us, qc);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        s.cpu_us += threadCpuUs() - c0;
        s.time_us.push_back(us);
        q = q0;
        for (int k = 0; k < n; ++k) q(model.idx_q[bodies[k]]) = qc[k];
        const bool ok = claimed && solvedCheck(q, target);
        s.claimed += claimed;
        s.claimed_but_wrong += claimed && !ok;
        if (ok) {
          ++s.solved;
          s.solved_time += us;
        }
      }
      printRow(rb->name, s);
      std::fflush(stdout);
    }
  }
  std::printf("\nmean/median over all targets (failures count with the time they took); "
              "'mean solved' over solved targets; 'cpu mean': thread CPU time per target (all targets); 'wrong': reported success that failed the check\n");
  return 0;
}
