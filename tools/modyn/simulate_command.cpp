// modyn simulate: passive (zero-torque) fixed-step simulation written as CSV.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/simulation.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/trajectory_csv.hpp"
#include "progress_bar.hpp"
#include "simulation_plots.hpp"

namespace modyn::cli {

namespace {

// More steps than this are refused: a run of them (and its CSV) does not end
// in useful time, and --dt that small is almost always a typo.
constexpr double kMaxSteps = 1e8;
// Energy drift (relative to K0 + |V0|) beyond which a warning is printed.
constexpr double kDriftWarning = 1e-3;
// Energy gained (relative to K0 + |V0|) that counts as a blow-up: a passive
// model cannot gain energy, so this is the integration diverging.
constexpr double kBlowUp = 1e3;

// Number of steps covering [0, time] with steps of dt, the last one shorter
// when dt does not divide time (a ratio within rounding of an integer counts
// as dividing it).
long stepCount(double time, double dt) {
  if (!(time > 0.0) || !std::isfinite(time))
    throw InputError("--time must be a positive, finite number of seconds");
  if (!(dt > 0.0) || !std::isfinite(dt) || dt > time)
    throw InputError("--dt must be a positive, finite number of seconds, at most --time");
  const double ratio = time / dt;
  if (!(ratio <= kMaxSteps))
    throw InputError("--time " + num(time) + " s with --dt " + num(dt) + " s would take " +
                     num(ratio) + " steps; at most " + num(kMaxSteps) +
                     " are allowed (use a larger --dt)");
  const double whole = std::round(ratio);
  const bool divides = std::abs(ratio - whole) <= 1e-12 * ratio + 1e-9;
  return static_cast<long>(divides ? whole : std::ceil(ratio));
}

// Without dissipation (damped limit springs included) or non-conservative
// loads the total energy must stay constant; otherwise it can only fall.
bool conservative(const Model& m, const Simulator& sim) {
  for (const LimitSpring& s : sim.limitSprings())
    if (s.damping != 0.0) return false;
  for (int b = 1; b < m.nbodies; ++b)
    if (m.damping[b] != 0.0 || m.coulomb[b] != 0.0) return false;
  for (const SpringElement& s : m.springs)
    if (s.damping != 0.0) return false;
  return true;
}
// Loads in body axes and torques have no potential: they can add energy.
bool energyBounded(const Model& m) {
  for (const LoadElement& l : m.loads)
    if (!l.world_axes || !l.torque.isZero(0.0)) return false;
  return true;
}

// The CSV is written to a temporary file next to the output and renamed when
// the run succeeded, so that a failed run leaves no partial file behind.
class PendingFile {
 public:
  explicit PendingFile(const std::string& path)
      : path_(path),
        tmp_(path + ".tmp-" + std::to_string(::getpid())),
        out_(tmp_, std::ios::binary) {
    if (!out_) throw InputError("cannot write '" + path_ + "' (cannot create '" + tmp_ + "')");
  }
  ~PendingFile() {
    if (committed_) return;
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  std::ostream& stream() { return out_; }
  void commit() {
    out_.close();
    if (!out_) throw InputError("writing '" + path_ + "' failed");
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw InputError("cannot write '" + path_ + "': " + ec.message());
    committed_ = true;
  }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace

void runSimulate(const SimulateOptions& o, std::ostream& out) {
  const long steps = stepCount(o.time, o.dt);
  Integrator integrator;
  if (o.integrator == "rk4")
    integrator = Integrator::RK4;
  else if (o.integrator == "euler")
    integrator = Integrator::SemiImplicitEuler;
  else
    throw InputError("--integrator must be rk4 or euler, not '" + o.integrator + "'");

  SimulatorOptions options;
  if (o.limits == "springs")
    options.limits.mode = JointLimitMode::Springs;
  else if (o.limits == "off")
    options.limits.mode = JointLimitMode::Off;
  else
    throw InputError("--limits must be springs or off, not '" + o.limits + "'");
  if (!(o.limit_frequency > 0.0) || !std::isfinite(o.limit_frequency))
    throw InputError("--limit-frequency must be a positive, finite number of Hz");
  if (!(o.limit_damping_ratio >= 0.0) || !std::isfinite(o.limit_damping_ratio))
    throw InputError("--limit-damping-ratio must be a finite number >= 0");
  options.limits.frequency = o.limit_frequency;
  options.limits.damping_ratio = o.limit_damping_ratio;

  auto robot = loadForCli(o.model);
  const Model& m = robot->model();
  const VectorX q0 = o.q0.empty() ? neutralConfiguration(m) : parseNumberList(o.q0, m.nq, "--q0");
  const VectorX v0 = o.v0.empty() ? VectorX::Zero(m.nv) : parseNumberList(o.v0, m.nv, "--v0");

  Simulator sim(m, integrator, o.dt, options);
  try {
    sim.setState(q0, v0);
  } catch (const ArgumentError& e) {
    std::string what = e.what();
    // The library's advice names its option; the command's is --limits off.
    const std::string advice = "set SimulatorOptions::limits.mode = JointLimitMode::Off";
    if (const size_t at = what.find(advice); at != std::string::npos)
      what.replace(at, advice.size(), "use --limits off");
    throw InputError(o.model.path + ": " + (o.q0.empty() ? "the neutral configuration" : "--q0") +
                     ": " + what);
  }
  if (!o.plot_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.plot_dir, ec);
    if (ec)
      throw InputError("--plot: cannot create directory '" + o.plot_dir + "': " + ec.message());
  }
  PendingFile csv_file(o.out_path);
  TrajectoryCsv csv(m, csv_file.stream());
  Data d(m);
  const double K0 = kineticEnergy(m, d, q0, v0), V0 = potentialEnergy(m, d, q0);
  // The limit springs' potential: zero at a start within the limits.
  const double E0 = sim.energy();
  const double scale = std::max(K0 + std::abs(V0), 1e-300);  // independent of the potential's zero
  const bool check_blow_up = energyBounded(m);
  double E1 = E0;
  double worst = 0.0, worst_t = 0.0;  // the largest |E - E0| and when it occurred
  const std::string fail = o.model.path + ": simulation failed at t = ";
  SimulationRecord record(m);
  if (!o.plot_dir.empty()) record.offer(0, 0.0, q0, v0, K0, E0 - K0);
  ProgressBar progress("simulate");
  for (long k = 1; k <= steps; ++k) {
    const double t_start = sim.time();
    try {
      sim.stepTo(k == steps ? o.time : static_cast<double>(k) * o.dt);
    } catch (const ArgumentError& e) {
      throw InputError(fail + num(t_start) + " s: the state is not finite (" + e.what() +
                       "); no CSV written. Try a smaller --dt");
    }
    E1 = sim.energy();
    if (!std::isfinite(E1) || (check_blow_up && E1 - E0 > kBlowUp * scale))
      throw InputError(fail + num(sim.time()) + " s: the integration diverged (energy " + num(E0) +
                       " J -> " + num(E1) + " J); no CSV written. Try a smaller --dt");
    if (std::abs(E1 - E0) > std::abs(worst)) {
      worst = E1 - E0;
      worst_t = sim.time();
    }
    csv.write(sim);
    if (!o.plot_dir.empty() && (record.keeps(k) || k == steps)) {
      const double K = kineticEnergy(m, d, sim.q(), sim.v());
      record.offer(k, sim.time(), sim.q(), sim.v(), K, E1 - K, k == steps);
    }
    if ((k & 1023) == 0)
      progress.update(static_cast<std::size_t>(k), static_cast<std::size_t>(steps));
  }
  csv_file.commit();
  std::vector<std::string> plots;
  if (!o.plot_dir.empty()) plots = record.write(o.plot_dir, "simulation of '" + m.name + "'");

  const double drift = worst / scale;
  if (std::abs(drift) > kDriftWarning && (drift > 0.0 || conservative(m, sim)))
    std::cerr << "modyn: warning: " << o.model.path << ": the total energy "
              << (drift > 0.0 ? "grew" : "fell") << " by up to " << num(std::abs(worst))
              << " J (at t = " << num(worst_t) << " s), a relative drift of " << num(drift)
              << " (of K0 + |V0| = " << num(scale) << " J), in a passive simulation that should "
              << (conservative(m, sim) ? "keep it" : "only lose energy")
              << "; the integration error is large: use a "
              << "smaller --dt"
              << (integrator == Integrator::SemiImplicitEuler ? " or --integrator rk4" : "")
              << "\n";
  const double last = o.time - static_cast<double>(steps - 1) * o.dt;
  if (o.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    j["model"] = m.name;
    j["steps"] = steps;
    j["dt"] = o.dt;
    j["last_dt"] = last;
    j["integrator"] = o.integrator;
    j["time"] = sim.time();
    j["energy_start"] = E0;
    j["energy_end"] = E1;
    j["max_energy_change"] = worst;
    j["max_energy_change_time"] = worst_t;
    j["relative_energy_drift"] = drift;
    j["csv"] = o.out_path;
    j["plots"] = plots;
    out << j.dump(2) << "\n";
    return;
  }
  out << "simulated " << steps << " steps of " << o.dt << " s";
  if (std::abs(last - o.dt) > 1e-9 * o.dt) out << " (the last one " << num(last) << " s)";
  out << " (" << o.integrator << ") of model '" << m.name << "' to t = " << sim.time()
      << " s; energy " << E0 << " J -> " << E1 << " J; wrote " << o.out_path << "\n";
  for (const std::string& p : plots) out << "wrote " << p << "\n";
}

}  // namespace modyn::cli
