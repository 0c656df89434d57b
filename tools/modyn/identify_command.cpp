// modyn identify: dynamic identification from a CSV of joint torques (and
// --simulate: such a CSV from an optimised excitation trajectory).
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "commands.hpp"
#include "modyn/calibration/excitation_trajectory.hpp"
#include "modyn/calibration/filtered_differentiation.hpp"
#include "modyn/calibration/identified_description.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/urdf.hpp"
#include "modyn/io/yaml_model.hpp"
#include "progress_bar.hpp"
#include "torque_csv.hpp"

namespace modyn::cli {
namespace {

using ojson = nlohmann::ordered_json;

void checkScalarJoints(const Model& m) {
  if (m.nq != m.nv)
    throw InputError("modyn identify: model '" + m.name +
                     "' has joints of several coordinates (free-flyer, spherical); only "
                     "one-coordinate joints are supported");
}

// The simulated robot: every body's mass, centre of mass (by up to
// perturb * 0.1 m) and inertia changed by up to `perturb` (relative), friction added.
Model simulatedRobot(const Model& nominal, const IdentifyOptions& o, std::mt19937_64& rng) {
  Model m = nominal;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (o.perturb != 0.0) {
    for (int i = 1; i < m.nbodies; ++i) {
      Inertia& I = m.inertia[static_cast<size_t>(i)];
      if (I.mass <= 0.0) continue;
      I.mass *= 1.0 + o.perturb * u(rng);
      I.com += 0.1 * o.perturb * Vector3(u(rng), u(rng), u(rng));
      I.I_com *= 1.0 + o.perturb * u(rng);
    }
    for (LoopClosure& l : m.loops)
      if (l.mass > 0.0) l.mass *= 1.0 + o.perturb * u(rng);
  }
  for (int i = 1; i < m.nbodies; ++i) {
    if (m.isCoupled(i)) continue;
    m.damping[static_cast<size_t>(i)] += o.viscous;
    m.coulomb[static_cast<size_t>(i)] += o.coulomb;
  }
  return m;
}

void simulate(const IdentifyOptions& o, const Model& model, std::ostream& out) {
  if (!(o.rate > 0) || !(o.base_frequency > 0) || !(o.duration >= 0) || !(o.noise >= 0) ||
      !(o.range > 0 && o.range <= 1) || o.harmonics < 1 || !(std::abs(o.perturb) < 1))
    throw InputError(
        "modyn identify --simulate: --rate, --base-frequency and --harmonics must be positive, "
        "--duration and --noise >= 0, --range in (0, 1], |--perturb| < 1");
  std::mt19937_64 rng(o.seed);
  const Model robot = simulatedRobot(model, o, rng);
  ExcitationOptions ex;
  ex.base_frequency = o.base_frequency;
  ex.harmonics = o.harmonics;
  ex.samples = std::max(10, static_cast<int>(std::lround(o.rate / o.base_frequency)));
  ex.evaluations = o.evaluations;
  ex.seed = o.seed;
  ex.layout.friction = o.friction;
  // Positions within `range` of each joint's range about its middle.
  ex.lower.resize(model.nv);
  ex.upper.resize(model.nv);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.isCoupled(i)) continue;
    const JointLimits& l = model.limits[static_cast<size_t>(i)];
    const int iv = model.idx_v[static_cast<size_t>(i)];
    const bool finite = std::isfinite(l.lower) && std::isfinite(l.upper);
    const double mid = finite ? 0.5 * (l.lower + l.upper) : 0.0;
    const double half = finite ? 0.5 * (l.upper - l.lower) : ex.default_range;
    ex.lower(iv) = mid - o.range * half;
    ex.upper(iv) = mid + o.range * half;
  }
  ProgressBar progress("excitation trajectory");
  ex.progress = [&progress](int done, int total) {
    progress.update(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
  };
  const ExcitationResult exc = optimizeExcitation(model, ex);
  const double duration = o.duration > 0 ? o.duration : 1.0 / o.base_frequency;
  const int rows = static_cast<int>(std::lround(duration * o.rate));
  if (rows < 1 || rows > 10'000'000)
    throw InputError("modyn identify --simulate: --duration times --rate gives " +
                     std::to_string(rows) + " rows; 1 .. 10000000 are allowed");
  const std::vector<double> times = uniformTimes(rows / o.rate, rows);
  std::vector<TorqueSample> samples = sampleTrajectory(robot, exc.trajectory, times);
  std::normal_distribution<double> g(0.0, o.noise);
  const std::vector<std::string> names = model.jointNamesInOrder();
  std::ofstream f(o.simulate_path);
  if (!f) throw InputError("cannot write '" + o.simulate_path + "'");
  f.precision(17);
  f << "t";
  const std::vector<std::string> kinds = o.positions_only
                                             ? std::vector<std::string>{"q_", "tau_"}
                                             : std::vector<std::string>{"q_", "v_", "a_", "tau_"};
  for (const std::string& k : kinds)
    for (const std::string& n : names) f << "," << k << n;
  f << "\n";
  for (size_t s = 0; s < samples.size(); ++s) {
    TorqueSample& x = samples[s];
    if (o.noise > 0)
      for (Eigen::Index j = 0; j < x.tau.size(); ++j) x.tau(j) += g(rng);
    f << times[s];
    for (const std::string& k : kinds) {
      const VectorX& v = k == "q_" ? x.q : k == "v_" ? x.v : k == "a_" ? x.a : x.tau;
      for (Eigen::Index j = 0; j < v.size(); ++j) f << "," << v(j);
    }
    f << "\n";
  }
  if (!f) throw InputError("cannot write '" + o.simulate_path + "'");
  if (o.json) {
    out << ojson{{"data", o.simulate_path},
                 {"samples", samples.size()},
                 {"duration", duration},
                 {"excitation_condition_number", exc.condition},
                 {"random_start_condition_number", exc.initial_condition}}
               .dump(2)
        << "\n";
    return;
  }
  out << "wrote " << o.simulate_path << ": " << samples.size() << " samples over " << num(duration)
      << " s, excitation condition number " << num(exc.condition) << " (random start "
      << num(exc.initial_condition) << ")\n";
}

ojson report(const Model& model, const IdentifyOptions& o, const DynamicIdentificationResult& r,
             const TorqueCsv& data) {
  ojson j;
  j["model"] = model.name;
  j["samples"] = data.samples.size();
  j["equations"] = r.equations;
  j["derivatives"] = data.has_derivatives
                         ? ojson("from the file")
                         : ojson("savitzky-golay, half window " + std::to_string(o.sg_half_window) +
                                 ", order " + std::to_string(o.sg_order));
  j["rms_tau_before"] = r.rms_tau_before;
  j["rms_tau_after"] = r.rms_tau_after;
  j["rms_tau_least_squares"] = r.rms_tau_least_squares;
  j["rank"] = r.base.rank();
  j["structural_rank"] = r.structural_rank;
  j["condition_number"] = r.condition_number;
  j["consistent"] = r.consistent;
  j["warning"] = r.warning;
  const std::vector<std::string> joints = model.jointNamesInOrder();
  ojson noise = ojson::object();
  for (size_t k = 0; k < joints.size(); ++k)
    noise[joints[k]] = r.joint_noise(static_cast<Eigen::Index>(k));
  j["joint_noise"] = noise;
  ojson base = ojson::array();
  for (int k = 0; k < r.base.rank(); ++k)
    base.push_back({{"name", r.base.names[static_cast<size_t>(k)]},
                    {"value", r.base_values(k)},
                    {"standard_deviation", r.base_standard_deviations(k)}});
  j["base_parameters"] = base;
  if (o.friction || o.rotor_inertia) {
    ojson fr = ojson::object();
    for (size_t k = 0; k < r.names.size(); ++k) {
      const std::string& n = r.names[k];
      const size_t dot = n.rfind('.');
      const std::string key = n.substr(dot + 1);
      if (key != "fv" && key != "fc" && key != "ia") continue;
      const std::string name = key == "fv" ? "viscous" : key == "fc" ? "coulomb" : "rotor_inertia";
      fr[n.substr(0, dot)][name] = r.parameters(static_cast<Eigen::Index>(k));
    }
    j["friction"] = fr;
  }
  ojson params = ojson::array();
  for (size_t k = 0; k < r.names.size(); ++k)
    params.push_back({{"name", r.names[k]},
                      {"nominal", r.nominal(static_cast<Eigen::Index>(k))},
                      {"identified", r.parameters(static_cast<Eigen::Index>(k))}});
  j["parameters"] = params;
  j["non_physical"] = r.non_physical;
  return j;
}

}  // namespace

void runIdentify(const IdentifyOptions& o, std::ostream& out) {
  if (o.simulate_path.empty() && o.data_path.empty())
    throw InputError("modyn identify: give --data FILE.csv (or --simulate FILE.csv to write one)");
  if (!o.simulate_path.empty() && !o.data_path.empty())
    throw InputError("modyn identify: --simulate and --data exclude each other");
  const auto endsWith = [](const std::string& s, const char* e) {
    const std::string x(e);
    return s.size() > x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0;
  };
  const bool yaml_out = endsWith(o.out_path, ".yaml") || endsWith(o.out_path, ".yml");
  if (!o.out_path.empty() && !yaml_out && !endsWith(o.out_path, ".urdf"))
    throw InputError("modyn identify: --out '" + o.out_path +
                     "': give a .yaml, .yml or .urdf file name");
  const auto robot = loadForCli(o.model);
  const Model& model = robot->model();
  checkScalarJoints(model);
  if (!o.simulate_path.empty()) {
    simulate(o, model, out);
    return;
  }
  TorqueCsv data = readTorqueCsv(o.data_path, model.jointNamesInOrder());
  std::vector<TorqueSample> samples = data.samples;
  if (!data.has_derivatives) {
    MatrixX q(static_cast<Eigen::Index>(samples.size()), model.nq),
        tau(static_cast<Eigen::Index>(samples.size()), model.nv);
    for (size_t s = 0; s < samples.size(); ++s) {
      q.row(static_cast<Eigen::Index>(s)) = samples[s].q.transpose();
      tau.row(static_cast<Eigen::Index>(s)) = samples[s].tau.transpose();
    }
    try {
      samples = samplesFromPositions(data.t, q, tau, {o.sg_half_window, o.sg_order});
    } catch (const ArgumentError& e) {
      throw InputError(o.data_path + ":" + std::to_string(data.last_line) + ":1: " + e.what());
    }
  }
  DynamicIdentificationOptions opt;
  opt.layout = {o.friction, o.rotor_inertia, o.coulomb_smoothing};
  opt.consistent = o.consistent;
  DynamicIdentificationResult r;
  try {
    r = identifyDynamics(model, samples, opt);
  } catch (const ArgumentError& e) {
    throw InputError(o.data_path + ":" + std::to_string(data.last_line) +
                     ":1: " + std::to_string(samples.size()) + " data rows: " + e.what());
  }
  const ojson j = report(model, o, r, data);
  if (!o.report_path.empty()) {
    std::ofstream f(o.report_path);
    f << j.dump(2) << "\n";
    if (!f) throw InputError("cannot write '" + o.report_path + "'");
  }
  if (yaml_out) {
    applyIdentification(*robot, r, opt.layout);  // the description, for the model format
    saveYaml(*robot, o.out_path);
  } else if (!o.out_path.empty()) {
    saveUrdf(identifiedModel(model, r, opt.layout), o.out_path);
  }
  if (o.json) {
    out << j.dump(2) << "\n";
    return;
  }
  out << "model " << model.name << ": " << samples.size() << " samples, " << r.base.rank()
      << " base parameters (structure " << r.structural_rank << "), condition number "
      << num(r.condition_number) << "\n";
  out << "rms tau before " << num(r.rms_tau_before) << ", after " << num(r.rms_tau_after)
      << (r.consistent
              ? " (physically consistent; least squares " + num(r.rms_tau_least_squares) + ")"
              : std::string())
      << "\n";
  if (!r.warning.empty()) out << "warning: " << r.warning << "\n";
  if (!r.non_physical.empty())
    out << "not physical: " << r.non_physical
        << (r.consistent ? std::string()
                         : " (the minimum-norm least-squares model; --consistent keeps bodies "
                           "physical)")
        << "\n";
  std::vector<std::vector<std::string>> rows{{"base parameter", "value", "std"}};
  for (int k = 0; k < r.base.rank(); ++k)
    rows.push_back({r.base.names[static_cast<size_t>(k)], num(r.base_values(k)),
                    num(r.base_standard_deviations(k))});
  printTable(rows, out);
  if (!o.out_path.empty()) out << "wrote " << o.out_path << "\n";
}

}  // namespace modyn::cli
