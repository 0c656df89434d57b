// The two-branch tree robot of models/two_branch_tree.yaml (a prismatic lifting
// column and two identical revolute-revolute-prismatic arms) released from rest
// under gravity. The prismatic joints (column, telescopic fingers) are held by
// PD drives at their start positions; the revolute joints swing freely. Writes
// the trajectory as CSV and plots q, v and a of every joint as SVG files.
//
//   two_branch_release [model.yaml] [output-directory] [seconds]
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "modyn/io/plot.hpp"
#include "modyn/io/trajectory_csv.hpp"
#include "modyn/modyn.hpp"

#ifndef MODYN_EXAMPLE_MODEL
#define MODYN_EXAMPLE_MODEL "models/two_branch_tree.yaml"
#endif

int main(int argc, char** argv) {
  using namespace modyn;
  const std::string model_path = argc > 1 ? argv[1] : MODYN_EXAMPLE_MODEL;
  const std::filesystem::path out_dir = argc > 2 ? argv[2] : "two_branch_release";
  const double seconds = argc > 3 ? std::stod(argv[3]) : 2.0;
  try {
    auto robot = loadYaml(model_path);
    const Model& m = robot->model();
    std::filesystem::create_directories(out_dir);

    Simulator sim(m, Integrator::RK4, 1e-3);
    VectorX q0 = neutralConfiguration(m);
    q0(m.idx_q[m.jointId("lift")]) = 0.3;  // mid-stroke
    q0(m.idx_q[m.jointId("left/pitch")]) = -0.4;
    q0(m.idx_q[m.jointId("right/pitch")]) = 0.6;
    sim.setState(q0, VectorX::Zero(m.nv));
    std::vector<int> held;  // velocity index of every prismatic joint
    for (int i = 1; i < m.nbodies; ++i)
      if (isPrismatic(m.joint_type[i])) held.push_back(m.idx_v[i]);
    sim.setController([&](double, const VectorX& q, const VectorX& v, VectorX& tau) {
      for (int k : held) tau(k) = 4000.0 * (q0(k) - q(k)) - 200.0 * v(k);
    });

    std::ofstream csv_file(out_dir / "trajectory.csv");
    TrajectoryCsv csv(m, csv_file);
    std::vector<double> t;
    const auto names = m.jointNamesInOrder();
    std::vector<plot::Line> Q(m.nv), V(m.nv), A(m.nv);
    for (int k = 0; k < m.nv; ++k) Q[k].name = V[k].name = A[k].name = names[k];
    const double E0 = sim.energy();  // kinetic + potential, the joint-limit springs' included
    const int steps = static_cast<int>(seconds / sim.dt());
    for (int s = 0; s <= steps; ++s) {
      if (s > 0) sim.step();
      if (s > 0) csv.write(sim);  // a() and tau() belong to the start of the last step
      t.push_back(sim.time());
      for (int k = 0; k < m.nv; ++k) {
        Q[k].y.push_back(sim.q()(k));
        V[k].y.push_back(sim.v()(k));
        A[k].y.push_back(s > 0 ? sim.a()(k) : 0.0);
      }
    }
    for (int k = 0; k < m.nv; ++k) {
      A[k].y.front() = A[k].y.size() > 1 ? A[k].y[1] : 0.0;
      Q[k].x = V[k].x = A[k].x = t;
    }
    // One figure per quantity, as SVG and (when modyn has cairo) PNG.
    auto figure = [&](const char* file, const std::string& title, const std::string& label,
                      const std::string& unit, const std::vector<plot::Line>& lines) {
      plot::Figure f;
      f.title = title;
      f.x = {"time", "s", plot::kAuto, plot::kAuto};
      f.y = {label, unit, plot::kAuto, plot::kAuto};
      f.lines = lines;
      std::vector<std::string> written;
      plot::writeSvgAndPng(f, (out_dir / file).string(), written);
    };
    figure("q", "Two-branch tree released from rest: joint displacement", "q", "rad or m", Q);
    figure("v", "Joint velocity", "v", "rad/s or m/s", V);
    figure("a", "Joint acceleration", "a", "rad/s^2 or m/s^2", A);
    const double E1 = sim.energy();
    std::printf("simulated %.2f s of %s (%d dof) with RK4, dt = 1 ms\n", seconds, m.name.c_str(),
                m.nv);
    std::printf("final q:");
    for (int k = 0; k < m.nv; ++k) std::printf(" %s=%.4f", names[k].c_str(), sim.q()(k));
    std::printf("\nenergy change %.4f J (the prismatic drives do work)\n", E1 - E0);
    std::printf("wrote %s/{trajectory.csv,q,v,a}.{svg,png}\n", out_dir.c_str());
  } catch (const std::exception& e) {  // modyn::Error, or a filesystem error for the output
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
