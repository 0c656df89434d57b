// modyn view MODEL [--q LIST] [--trajectory FILE.csv] [--points FILE.ply] --out FILE.html:
// one self-contained HTML page that draws the model (modyn/io/viewer.hpp).
#include <cctype>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "modyn/io/viewer.hpp"

namespace modyn::cli {

void runView(const ViewCommandOptions& options, std::ostream& out) {
  const std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  const Model& model = robot->model();
  if (!viewerAvailable())
    throw InputError(
        "modyn view: this build has no viewer page (configured without node and npm; "
        "scripts/setup.sh installs them and runs npm ci in viewer/)");
  ViewerOptions o;
  if (!options.q.empty()) o.q = parseNumberList(options.q, model.nq, "--q");
  std::string ext = std::filesystem::path(options.model.path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".urdf") o.urdf_path = options.model.path;  // its <visual> geometry
  o.trajectory_path = options.trajectory_path;
  o.points_path = options.points_path;
  const ViewerScene scene = buildViewerScene(model, o);
  for (const std::string& w : scene.warnings) std::cerr << "modyn: warning: " << w << "\n";
  writeViewerHtml(scene, options.out_path);
  if (options.json) {
    nlohmann::ordered_json j;
    j["out"] = options.out_path;
    j["bodies"] = model.nbodies - 1;
    j["frames"] = model.frames.size();
    j["sliders"] = scene.sliders.size();
    j["samples"] = scene.times.size();
    j["points"] = scene.points.size();
    j["warnings"] = scene.warnings;
    out << j.dump() << "\n";
  } else {
    out << "wrote " << options.out_path << ": " << model.nbodies - 1 << " bodies, "
        << model.frames.size() << " frames, " << scene.sliders.size() << " joint sliders";
    if (!scene.times.empty()) out << ", " << scene.times.size() << " trajectory samples";
    if (!scene.points.empty()) out << ", " << scene.points.size() << " points";
    out << " (open it in a web browser)\n";
  }
}

}  // namespace modyn::cli
