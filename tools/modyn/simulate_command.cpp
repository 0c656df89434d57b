// modyn simulate: passive (zero-torque) fixed-step simulation written as CSV.
#include <cmath>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/simulation.hpp"

namespace modyn::cli {

namespace {
VectorX parseVector(const std::string& text, int size, const std::string& what) {
  VectorX x(size);
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n >= size) break;
    try {
      size_t used = 0;
      x(n) = std::stod(item, &used);
      if (item.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(what + ": '" + item + "' is not a number");
    }
    if (!std::isfinite(x(n))) throw InputError(what + ": entry " + std::to_string(n) + " is not finite");
    ++n;
  }
  if (n != size || std::getline(ss, item, ','))
    throw InputError(what + " needs " + std::to_string(size) + " comma-separated numbers (model order)");
  return x;
}
}  // namespace

void runSimulate(const SimulateOptions& o, std::ostream& out) {
  if (!(o.time > 0.0) || !std::isfinite(o.time)) throw InputError("--time must be a positive number of seconds");
  if (!(o.dt > 0.0) || o.dt > o.time) throw InputError("--dt must be positive and at most --time");
  Integrator integrator;
  if (o.integrator == "rk4") integrator = Integrator::RK4;
  else if (o.integrator == "euler") integrator = Integrator::SemiImplicitEuler;
  else throw InputError("--integrator must be rk4 or euler, not '" + o.integrator + "'");

  auto robot = loadForCli(o.model);
  const Model& m = robot->model();
  const VectorX q0 = o.q0.empty() ? neutralConfiguration(m) : parseVector(o.q0, m.nq, "--q0");
  const VectorX v0 = o.v0.empty() ? VectorX::Zero(m.nv) : parseVector(o.v0, m.nv, "--v0");

  std::ofstream csv_file(o.out_path);
  if (!csv_file) throw InputError("cannot write '" + o.out_path + "'");
  Simulator sim(m, integrator, o.dt);
  sim.setState(q0, v0);
  TrajectoryCsv csv(m, csv_file);
  Data d(m);
  const double E0 = kineticEnergy(m, d, q0, v0) + potentialEnergy(m, d, q0);
  const long steps = std::lround(o.time / o.dt);
  for (long k = 0; k < steps; ++k) {
    sim.step();
    csv.write(sim);
  }
  const double E1 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  if (!csv_file) throw InputError("writing '" + o.out_path + "' failed");
  out << "simulated " << steps << " steps of " << o.dt << " s (" << o.integrator << ") of model '" << m.name
      << "' to t = " << sim.time() << " s; energy " << E0 << " J -> " << E1 << " J; wrote " << o.out_path
      << "\n";
}

}  // namespace modyn::cli
