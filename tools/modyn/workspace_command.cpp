// modyn workspace MODEL --frame NAME [--samples N] [--resolution M] [--seed S]
//   [--threads T] [--out DIR]: the reachable workspace of a frame's position,
// a JSON summary on stdout and, with --out, pictures of its cells (slices as SVG
// and PNG, the cells as a PLY point cloud).
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "modyn/analysis/workspace.hpp"
#include "modyn/analysis/workspace_plots.hpp"
#include "progress_bar.hpp"

namespace modyn::cli {

namespace {

using ojson = nlohmann::ordered_json;

ojson vec3(const Vector3& v) {
  return ojson::array({v.x(), v.y(), v.z()});
}

}  // namespace

void runWorkspace(const WorkspaceCommandOptions& options, std::ostream& out) {
  const std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  const Model& model = robot->model();
  if (options.samples <= 0) throw InputError("--samples must be a positive number of samples");
  WorkspaceOptions o;
  o.samples = static_cast<std::size_t>(options.samples);
  o.resolution = options.resolution;
  o.seed = options.seed;
  o.threads = options.threads;
  WorkspaceResult r;
  {
    ProgressBar bar("workspace");
    o.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
    r = sampleWorkspace(model, options.frame, o);
  }

  ojson j;
  j["model"] = model.name;
  j["frame"] = options.frame;
  j["samples"] = r.samples;
  j["reached"] = r.reached;
  j["closure_failures"] = r.closure_failures;
  j["limit_violations"] = r.limit_violations;
  j["dimension"] = r.dimension;
  j["volume"] = r.volume;
  j["area"] = r.area;
  j["uncertainty"] = r.uncertainty;
  j["resolution"] = options.resolution;
  j["cell"] = r.grid.cell;
  j["cell_measures"] =
      ojson::array({ojson{{"resolution", options.resolution}, {"value", r.measure_coarse}},
                    ojson{{"resolution", 2 * options.resolution}, {"value", r.measure_fine}}});
  j["expansion"] = {{"rounds", r.expansion_rounds}, {"cells", r.expansion_cells}};
  j["bounding_box"] = {{"min", vec3(r.bounding_box_min)}, {"max", vec3(r.bounding_box_max)}};
  j["reached_cells"] = r.reached == 0 ? 0 : r.grid.reachedCells();
  j["boundary_cells"] = r.reached == 0 ? 0 : r.grid.boundaryCells();
  const SampleStatistics& m = r.manipulability;
  j["manipulability"] = {
      {"cells", m.count}, {"min", m.min}, {"max", m.max}, {"mean", m.mean}, {"median", m.median}};
  j["seed"] = options.seed;
  j["threads"] = r.threads;
  j["seconds"] = r.seconds;
  const WorkspaceResult::PhaseSeconds& ph = r.phase_seconds;
  j["phase_seconds"] = {{"sampling", ph.sampling},
                        {"binning", ph.binning},
                        {"expansion", ph.expansion},
                        {"manipulability", ph.manipulability}};
  j["warnings"] = r.warnings;
  for (const std::string& w : r.warnings) std::cerr << "modyn: warning: " << w << "\n";

  if (!options.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options.out_dir, ec);
    if (ec)
      throw InputError("--out: cannot create directory '" + options.out_dir + "': " + ec.message());
    j["files"] = writeWorkspacePictures(model, r, cellManipulability(r), options.out_dir);
  }
  out << j.dump(options.indent) << "\n";
}

}  // namespace modyn::cli
