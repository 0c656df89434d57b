// modyn calibrate: kinematic calibration of a model from measured poses or
// positions of one frame (docs/cli.md), the calibrated model written as YAML
// or URDF, a JSON report, a before/after plot; and --simulate, which writes a
// simulated experiment in the files calibration reads.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "measurement_csv.hpp"
#include "modyn/calibration/measurement_selection.hpp"
#include "modyn/calibration/simulated_experiment.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"
#include "modyn/io/urdf.hpp"
#include "modyn/io/yaml_model.hpp"
#include "modyn/modyn.hpp"

namespace modyn::cli {

namespace {

using ojson = nlohmann::ordered_json;

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void writeModel(Manipulator& robot, const std::string& path) {
  const std::string ext = extension(path);
  if (ext == ".yaml" || ext == ".yml")
    saveYaml(robot, path);
  else if (ext == ".urdf")
    saveUrdf(robot.model(), path);
  else
    throw InputError("--out '" + path + "': give a .yaml, .yml or .urdf file name");
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError("cannot write '" + path + "'");
}

ojson statistics(const PoseErrorStatistics& s) {
  return ojson{{"count", s.count},
               {"mean_position", s.mean_position},
               {"rms_position", s.rms_position},
               {"max_position", s.max_position},
               {"mean_orientation", s.mean_orientation},
               {"rms_orientation", s.rms_orientation},
               {"max_orientation", s.max_orientation}};
}

ojson report(const CalibrateOptions& o, const Model& model, bool position_only,
             const CalibrationResult& r) {
  ojson params = ojson::array();
  for (size_t i = 0; i < r.names.size(); ++i)
    params.push_back({{"name", r.names[i]},
                      {"value", r.values(static_cast<Eigen::Index>(i))},
                      {"standard_deviation", r.standard_deviations(static_cast<Eigen::Index>(i))}});
  ojson j{{"model", model.name},
          {"frame", o.frame},
          {"position_only", position_only},
          {"rms_position_before", r.before.rms_position},
          {"rms_position_after", r.after.rms_position},
          {"max_position_after", r.after.max_position},
          {"condition_number", r.condition_number},
          {"rank", r.rank},
          {"parameters_estimated", r.parameters},
          {"unidentifiable", r.unidentifiable},
          {"unidentifiable_leading", r.unidentifiable_leading},
          {"warning", r.warning},
          {"iterations", r.iterations},
          {"converged", r.converged},
          {"identification", {{"before", statistics(r.before)}, {"after", statistics(r.after)}}},
          {"validation", r.validation_before.count > 0
                             ? ojson{{"before", statistics(r.validation_before)},
                                     {"after", statistics(r.validation_after)}}
                             : ojson(nullptr)},
          {"parameters", params}};
  return j;
}

// The before/after table of the statistics.
void printSummary(const CalibrateOptions& o, const Model& model, bool position_only,
                  const CalibrationResult& r, std::ostream& out) {
  out << "calibrated frame '" << o.frame << "' of '" << model.name << "' from " << r.before.count
      << (position_only ? " measured positions" : " measured poses") << ": " << r.parameters
      << " parameters, rank " << r.rank << ", condition number " << num(r.condition_number) << ", "
      << r.iterations << " iterations" << (r.converged ? "" : " (not converged)") << "\n";
  const bool validation = r.validation_before.count > 0;
  std::vector<std::vector<std::string>> rows{{"error", "identification before", "after"}};
  if (validation) {
    rows[0].push_back("validation before");
    rows[0].push_back("after");
  }
  auto add = [&](const std::string& what, double PoseErrorStatistics::*field) {
    std::vector<std::string> row{what, num(r.before.*field), num(r.after.*field)};
    if (validation) {
      row.push_back(num(r.validation_before.*field));
      row.push_back(num(r.validation_after.*field));
    }
    rows.push_back(row);
  };
  add("position mean (m)", &PoseErrorStatistics::mean_position);
  add("position rms (m)", &PoseErrorStatistics::rms_position);
  add("position max (m)", &PoseErrorStatistics::max_position);
  if (!position_only) {
    add("orientation mean (rad)", &PoseErrorStatistics::mean_orientation);
    add("orientation rms (rad)", &PoseErrorStatistics::rms_orientation);
    add("orientation max (rad)", &PoseErrorStatistics::max_orientation);
  }
  printTable(rows, out);
  if (!r.unidentifiable.empty()) {
    out << "not identifiable from these data (held at nominal): " << r.unidentifiable.size()
        << "\n";
    // The first few; the report lists them all.
    const size_t shown = std::min<size_t>(r.unidentifiable.size(), 12);
    for (size_t i = 0; i < shown; ++i) out << "  " << r.unidentifiable[i] << "\n";
    if (shown < r.unidentifiable.size())
      out << "  ... and " << r.unidentifiable.size() - shown << " more (all in the report)\n";
  }
  if (!r.warning.empty()) out << "warning: " << r.warning << "\n";
}

// Position error of each measurement on `model`.
std::vector<double> positionErrors(const Model& model, const std::string& frame,
                                   const std::vector<PoseMeasurement>& ms) {
  Data d(model);
  const int f = model.frameId(frame);
  std::vector<double> e;
  e.reserve(ms.size());
  for (const PoseMeasurement& m : ms)
    e.push_back((framePlacement(model, d, m.q, f).p - m.pose.p).norm());
  return e;
}

// Per-measurement position errors before and after, log10 of metres (the
// plot layer has no log axis); an exact 0 is drawn at 1e-16 m.
void writePlot(const std::string& path, const std::string& frame, const std::vector<double>& before,
               const std::vector<double>& after, const std::vector<double>& val_before,
               const std::vector<double>& val_after) {
  plot::Figure f;
  f.title = "calibration of frame '" + frame + "': position error per measurement";
  f.x = {"measurement", "", plot::kAuto, plot::kAuto};
  f.y = {"log10 of position error", "log10 m", plot::kAuto, plot::kAuto};
  auto series = [&](const std::string& name, const std::vector<double>& e, size_t first) {
    plot::Scatter s;
    s.name = name;
    s.radius = 3;
    for (size_t k = 0; k < e.size(); ++k) {
      s.x.push_back(static_cast<double>(first + k + 1));
      s.y.push_back(std::log10(std::max(e[k], 1e-16)));
    }
    if (!s.x.empty()) f.scatters.push_back(s);
  };
  series("identification, before", before, 0);
  series("identification, after", after, 0);
  series("validation, before", val_before, before.size());
  series("validation, after", val_after, before.size());
  plot::write(f, path);
}

void runSimulation(const CalibrateOptions& o, Manipulator& robot, std::ostream& out) {
  SimulatedExperimentOptions so;
  so.identification = o.count;
  so.validation = o.validation_count;
  so.position_noise = o.noise_position;
  so.orientation_noise = o.noise_orientation;
  so.max_translation = o.max_translation;
  so.max_rotation = o.max_rotation;
  so.seed = o.seed;
  if (!o.q_range.empty()) {
    const VectorX range = parseNumberList(o.q_range, 2, "--q-range");
    if (!(range(0) < range(1))) throw InputError("--q-range LOW,HIGH needs LOW < HIGH");
    so.q_low = range(0);
    so.q_high = range(1);
  }
  if (o.count < 1 || o.validation_count < 0)
    throw InputError("--count must be >= 1 and --validation-count >= 0");
  const SimulatedExperiment ex = simulateCalibrationExperiment(robot, o.frame, so);
  std::error_code ec;
  std::filesystem::create_directories(o.simulate_dir, ec);
  if (ec) throw InputError("cannot create directory '" + o.simulate_dir + "': " + ec.message());
  const std::filesystem::path dir(o.simulate_dir);
  const Model& nominal = robot.model();
  writeMeasurementCsv(nominal, (dir / "measurements.csv").string(), ex.identification, true);
  writeMeasurementCsv(nominal, (dir / "validation.csv").string(), ex.validation, true);
  writeMeasurementCsv(nominal, (dir / "validation_exact.csv").string(), ex.validation_exact, true);
  ojson errors = ojson::array();
  for (size_t i = 0; i < nominal.component_parameter_names.size(); ++i)
    errors.push_back({{"name", nominal.component_parameter_names[i]},
                      {"value", ex.true_errors(static_cast<Eigen::Index>(i))}});
  const ojson truth{{"model", nominal.name},
                    {"frame", o.frame},
                    {"seed", o.seed},
                    {"count", o.count},
                    {"validation_count", o.validation_count},
                    {"noise_position", o.noise_position},
                    {"noise_orientation", o.noise_orientation},
                    {"max_translation", o.max_translation},
                    {"max_rotation", o.max_rotation},
                    {"parameters", errors}};
  writeText((dir / "true_errors.json").string(), truth.dump(2) + "\n");
  ComponentParameterEditor editor(robot);
  editor.apply(ex.true_errors);
  saveYaml(robot, (dir / "true_model.yaml").string());
  editor.restore();
  if (o.json) {
    out << ojson{{"frame", o.frame},
                 {"model", nominal.name},
                 {"measurements", ex.identification.size()},
                 {"validation", ex.validation.size()},
                 {"parameters", nominal.component_parameter_names.size()},
                 {"files",
                  {(dir / "measurements.csv").string(), (dir / "validation.csv").string(),
                   (dir / "validation_exact.csv").string(), (dir / "true_model.yaml").string(),
                   (dir / "true_errors.json").string()}}}
               .dump(o.indent)
        << "\n";
    return;
  }
  out << "simulated experiment on frame '" << o.frame << "' of '" << nominal.name
      << "': " << ex.identification.size() << " measurements, " << ex.validation.size()
      << " for validation, errors of up to " << num(o.max_translation) << " m and "
      << num(o.max_rotation) << " rad on " << nominal.component_parameter_names.size()
      << " parameters, noise " << num(o.noise_position) << " m and " << num(o.noise_orientation)
      << " rad\nwrote " << (dir / "measurements.csv").string() << ", validation.csv, "
      << "validation_exact.csv, true_model.yaml, true_errors.json\n";
}

// --select K --candidates FILE: the chosen configurations written as CSV.
void runSelection(const CalibrateOptions& o, Manipulator& robot, std::ostream& out) {
  if (o.candidates_path.empty()) throw InputError("--select needs --candidates FILE.csv");
  if (o.out_path.empty() || extension(o.out_path) != ".csv")
    throw InputError("--select needs --out CHOSEN.csv, the file the chosen configurations go to");
  const MeasurementFile candidates = readMeasurementCsv(robot.model(), o.candidates_path, true);
  const int n = static_cast<int>(candidates.measurements.size());
  if (o.select > n)
    throw InputError("--select " + std::to_string(o.select) + ": '" + o.candidates_path +
                     "' has only " + std::to_string(n) + " candidate configurations");
  std::vector<VectorX> qs;
  qs.reserve(candidates.measurements.size());
  for (const PoseMeasurement& m : candidates.measurements) qs.push_back(m.q);
  MeasurementSelectionOptions so;
  so.position_only = o.position_only;
  const MeasurementSelection sel =
      selectMeasurementConfigurations(robot, o.frame, qs, o.select, so);
  std::vector<PoseMeasurement> chosen;
  for (int c : sel.chosen) chosen.push_back(candidates.measurements[static_cast<size_t>(c)]);
  writeMeasurementCsv(robot.model(), o.out_path, chosen, false, false);
  const ObservabilityIndex all = observabilityIndex(robot, o.frame, qs, so);
  if (o.json) {
    std::vector<int> lines;
    for (int c : sel.chosen) lines.push_back(candidates.lines[static_cast<size_t>(c)]);
    out << ojson{{"chosen_lines", lines},
                 {"o1", sel.index.o1},
                 {"condition_number", sel.index.condition_number},
                 {"rank", sel.index.rank},
                 {"exchanges", sel.exchanges},
                 {"candidates_o1", all.o1},
                 {"candidates_condition_number", all.condition_number}}
               .dump(o.indent)
        << "\n";
    return;
  }
  out << "chose " << o.select << " of " << n << " configurations for frame '" << o.frame << "' ("
      << (o.position_only ? "positions" : "poses") << "): O1 " << num(sel.index.o1)
      << ", condition number " << num(sel.index.condition_number) << ", rank " << sel.index.rank
      << " (all candidates: O1 " << num(all.o1) << ", condition number "
      << num(all.condition_number) << "); " << sel.exchanges << " exchanges\nwrote " << o.out_path
      << "\n";
}

}  // namespace

void runCalibrate(const CalibrateOptions& o, std::ostream& out) {
  std::unique_ptr<Manipulator> robot = loadForCli(o.model);
  const Model& nominal = robot->model();
  nominal.frameId(o.frame);  // an unknown frame: the error lists the frames
  if (!o.simulate_dir.empty()) {
    runSimulation(o, *robot, out);
    return;
  }
  if (o.select != 0 || !o.candidates_path.empty()) {
    if (o.select < 1) throw InputError("--select K needs K >= 1");
    runSelection(o, *robot, out);
    return;
  }
  if (o.measurements_path.empty())
    throw InputError("give --measurements FILE.csv (or --simulate DIR to write an experiment)");
  if (o.out_path.empty()) throw InputError("give --out CALIBRATED.yaml|.urdf");
  {
    const std::string ext = extension(o.out_path);
    if (ext != ".yaml" && ext != ".yml" && ext != ".urdf")
      throw InputError("--out '" + o.out_path + "': give a .yaml, .yml or .urdf file name");
  }
  const MeasurementFile data = readMeasurementCsv(nominal, o.measurements_path);
  const bool position_only = o.position_only || !data.has_orientation;
  requireEnoughRows(data, o.measurements_path,
                    static_cast<int>(nominal.component_parameter_names.size()), position_only);
  MeasurementFile validation;
  if (!o.validation_path.empty()) validation = readMeasurementCsv(nominal, o.validation_path);
  if (!position_only && !validation.measurements.empty() && !validation.has_orientation)
    throw InputError(o.validation_path + ": has no orientation columns, but '" +
                     o.measurements_path + "' has: give both or --position-only");

  CalibrationOptions co;
  co.position_only = position_only;
  const CalibrationResult r =
      calibrateKinematics(*robot, o.frame, data.measurements, validation.measurements, co);
  std::vector<double> before = positionErrors(robot->model(), o.frame, data.measurements);
  std::vector<double> val_before = positionErrors(robot->model(), o.frame, validation.measurements);
  applyCalibration(*robot, r);
  writeModel(*robot, o.out_path);
  const ojson j = report(o, robot->model(), position_only, r);
  if (!o.report_path.empty()) writeText(o.report_path, j.dump(2) + "\n");
  if (!o.plot_path.empty())
    writePlot(o.plot_path, o.frame, before,
              positionErrors(robot->model(), o.frame, data.measurements), val_before,
              positionErrors(robot->model(), o.frame, validation.measurements));
  if (o.json) {
    out << j.dump(o.indent) << "\n";
    return;
  }
  printSummary(o, robot->model(), position_only, r, out);
  out << "wrote " << o.out_path;
  if (!o.report_path.empty()) out << ", " << o.report_path;
  if (!o.plot_path.empty()) out << ", " << o.plot_path;
  out << "\n";
}

}  // namespace modyn::cli
