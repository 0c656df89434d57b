// modyn design-parallel PROBLEM.yaml --out DIR [--threads N] [--json]: the
// Gough-Stewart design of a problem file (docs/design.md#parallel-robots),
// written as DIR/best_model.yaml (a model file) and DIR/report.json, every
// sample re-checked on the written model, a summary (or the JSON) on stdout.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "commands.hpp"
#include "modyn/design/parallel_design.hpp"
#include "modyn/errors.hpp"
#include "progress_bar.hpp"

namespace modyn::cli {

namespace {

using pjson = nlohmann::ordered_json;
using namespace modyn::design;

constexpr double kDpDeg = 180.0 / std::numbers::pi;

void dpWrite(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot open '" + path.string() + "' for writing");
  f << text;
  f.close();
  if (!f) throw InputError("error while writing '" + path.string() + "'");
}

pjson dpVector(const Vector3& v, double scale = 1.0) {
  return pjson::array({v(0) * scale, v(1) * scale, v(2) * scale});
}

pjson dpNumber(double v) {
  return std::isfinite(v) ? pjson(v) : pjson(nullptr);
}

}  // namespace

void runDesignParallel(const DesignParallelOptions& options, std::ostream& out) {
  readFile(options.problem_path, "problem file");
  const ParallelProblem p = loadParallelProblem(options.problem_path);
  ParallelDesignOptions o;
  o.threads = options.threads;
  ParallelDesignResult r;
  {
    ProgressBar bar("design-parallel");
    o.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
    r = runParallelDesign(p, o);
  }
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec)
    throw InputError("--out: cannot create directory '" + options.out_dir + "': " + ec.message());
  const std::filesystem::path dir(options.out_dir);

  const StewartDesign& b = r.best;
  const ParallelEvaluation& e = r.evaluation;
  const std::vector<WorkspaceSample> samples = workspaceSamples(p);
  pjson j;
  j["problem"] = options.problem_path;
  j["family"] = p.family;
  j["feasible"] = e.feasible;
  if (!e.feasible) j["failure"] = r.failureMessage(p);
  j["design"] = {{"base_radius", b.base_radius},
                 {"platform_radius", b.platform_radius},
                 {"base_separation_deg", b.base_separation * kDpDeg},
                 {"platform_separation_deg", b.platform_separation * kDpDeg},
                 {"actuator", p.actuators[static_cast<size_t>(b.actuator)].name}};
  j["worst_condition"] = dpNumber(e.worst_condition);
  j["mean_condition"] = dpNumber(e.mean_condition);
  if (e.worst_sample >= 0) {
    const WorkspaceSample& w = samples[static_cast<size_t>(e.worst_sample)];
    j["worst_pose"] = {
        {"sample", w.index + 1}, {"xyz", dpVector(w.pose.p)}, {"rpy_deg", dpVector(w.rpy, kDpDeg)}};
  }
  j["samples"] = r.samples;
  j["samples_good"] = e.good;
  j["length_scale"] = p.length_scale;
  j["max_condition"] = p.max_condition;
  j["evaluations"] = r.evaluations;
  j["grid_feasible"] = r.grid_feasible;
  j["seconds"] = r.seconds;
  if (!r.ok()) {
    dpWrite(dir / "report.json", j.dump(2) + "\n");
    throw InputError(r.failureMessage(p));
  }
  const std::string yaml = stewartModelYaml(p, b);
  dpWrite(dir / "best_model.yaml", yaml);
  const ParallelVerification v = verifyParallelDesign(p, b, yaml);
  j["verification"] = {{"samples", v.samples},
                       {"loops_closed", v.closed},
                       {"position_error", v.position_error},
                       {"orientation_error", v.orientation_error},
                       {"condition_relative_error", v.condition_error},
                       {"worst_condition", dpNumber(v.worst_condition)},
                       {"parallel_sign_constant", v.parallel_sign_constant},
                       {"type2_samples", v.type2},
                       {"min_parallel_distance", dpNumber(v.min_parallel_distance)}};
  dpWrite(dir / "report.json", j.dump(2) + "\n");
  if (v.closed != v.samples || !v.parallel_sign_constant || v.type2 > 0)
    throw InputError("the design written to " + (dir / "best_model.yaml").string() +
                     " fails the check on the model (" + std::to_string(v.closed) + " of " +
                     std::to_string(v.samples) +
                     " samples closed; see report.json 'verification'): please report this");

  if (options.json) {
    out << j.dump(2) << "\n";
    return;
  }
  char line[256];
  std::snprintf(line, sizeof line,
                "modyn design-parallel: %zu designs evaluated (%zu of the grid feasible), %d "
                "samples each, %.2f s\n",
                r.evaluations, r.grid_feasible, r.samples, r.seconds);
  out << line;
  std::snprintf(line, sizeof line,
                "best: base radius %.4f m, platform radius %.4f m, separations %.2f and %.2f "
                "deg, legs '%s'\n",
                b.base_radius, b.platform_radius, b.base_separation * kDpDeg,
                b.platform_separation * kDpDeg,
                p.actuators[static_cast<size_t>(b.actuator)].name.c_str());
  out << line;
  std::snprintf(line, sizeof line,
                "condition number: worst %.4g (sample %d), mean %.4g; re-checked on the model: "
                "platform within %.1e m, condition within %.1e\n",
                e.worst_condition, e.worst_sample + 1, e.mean_condition, v.position_error,
                v.condition_error);
  out << line;
  out << "wrote " << (dir / "best_model.yaml").string() << ", " << (dir / "report.json").string()
      << "\n";
}

}  // namespace modyn::cli
