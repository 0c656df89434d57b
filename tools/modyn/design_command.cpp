// modyn design CATALOGUE TASK.yaml --out DIR [--objective O] [--max-modules N]
//   [--method enumerate|genetic] [--seed S] [--threads N] [--json]: the best
// assemblies of an inventory for a task (docs/design.md), written as
// DIR/best.yaml (an assembly file), DIR/best_model.yaml, DIR/ranking.json and
// DIR/best.svg, with a table (or the JSON) on stdout.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "modyn/design/design.hpp"
#include "modyn/design/picture.hpp"
#include "modyn/errors.hpp"
#include "modyn/modular/model_builder.hpp"
#include "progress_bar.hpp"

namespace modyn::cli {

namespace {

using ojson = nlohmann::ordered_json;
using namespace modyn::design;

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot open '" + path.string() + "' for writing");
  f << text;
  f.close();
  if (!f) throw InputError("error while writing '" + path.string() + "'");
}

ojson rankedJson(const SearchSpace& space, const RankedCandidate& rc, size_t rank) {
  const Evaluation& e = rc.evaluation;
  const Objectives& o = e.objectives;
  ojson j;
  j["rank"] = rank;
  j["assembly"] = rc.description;
  j["feasible"] = e.feasible;
  if (!e.reason.empty()) j["reason"] = e.reason;
  j["score"] = e.score;
  j["modules"] = o.modules;
  j["dof"] = o.dof;
  j["mass"] = o.mass;
  j["torque"] = o.torque;
  j["torque_ratio"] = o.torque_ratio;
  j["manipulability"] = o.manipulability;
  ojson joints = ojson::array(), links = ojson::array();
  for (int jm : rc.candidate.joints)
    joints.push_back(space.catalogue->joints[static_cast<size_t>(jm)].name);
  for (const LinkChoice& l : rc.candidate.links)
    links.push_back({{"module", space.catalogue->links[static_cast<size_t>(l.module)].name},
                     {"in_port", l.in_port},
                     {"out_port", l.out_port}});
  j["joints"] = joints;
  j["links"] = links;
  ojson poses = ojson::array();
  for (size_t k = 0; k < e.poses.size(); ++k) {
    const PoseResult& p = e.poses[k];
    ojson pj{{"pose", k + 1},
             {"reached", p.reached},
             {"position_error", p.position_error},
             {"orientation_error", p.orientation_error}};
    pj["q"] = std::vector<double>(p.q.data(), p.q.data() + p.q.size());
    if (!p.note.empty()) pj["note"] = p.note;
    poses.push_back(pj);
  }
  j["poses"] = poses;
  return j;
}

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

void runDesign(const DesignCommandOptions& options, std::ostream& out) {
  readFile(options.catalogue_path, "catalogue file");
  readFile(options.task_path, "task file");
  const modular::Catalogue cat = modular::loadCatalogue(options.catalogue_path);
  const Task task = loadTask(options.task_path);
  checkTask(task, cat);
  DesignOptions o;
  try {
    o.objective = parseObjective(options.objective);
  } catch (const ArgumentError& e) {
    throw InputError(std::string("--objective: ") + e.what());
  }
  if (options.method == "genetic")
    o.method = Method::Genetic;
  else if (options.method != "enumerate")
    throw InputError("--method must be 'enumerate' or 'genetic', got '" + options.method + "'");
  o.max_modules = options.max_modules;
  o.max_dof = options.max_dof;
  o.seed = options.seed;
  o.threads = options.threads;
  o.genetic.population = options.population;
  o.genetic.generations = options.generations;
  if (o.genetic.population < 2 || o.genetic.generations < 0)
    throw InputError("--population must be at least 2 and --generations at least 0");
  DesignResult r;
  {
    ProgressBar bar("design");
    o.progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
    r = modyn::design::runDesign(cat, task, o);
  }
  const SearchSpace space = makeSearchSpace(cat, task, o.max_modules, o.max_dof);

  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec)
    throw InputError("--out: cannot create directory '" + options.out_dir + "': " + ec.message());
  const std::filesystem::path dir(options.out_dir);

  ojson j;
  j["catalogue"] = options.catalogue_path;
  j["task"] = options.task_path;
  j["method"] = toString(r.method);
  j["objective"] = options.objective;
  j["seed"] = options.seed;
  j["sequences"] = r.sequences;
  if (r.method == Method::Enumerate) j["distinct"] = r.distinct;
  j["evaluations"] = r.evaluations;
  j["feasible"] = r.feasible;
  j["seconds"] = r.seconds;
  ojson nearest = ojson::array();
  for (size_t k = 0; k < r.nearest.size(); ++k)
    nearest.push_back({{"pose", k + 1},
                       {"reached", r.nearest[k].reached},
                       {"position_error", r.nearest[k].position_error},
                       {"assembly", r.nearest[k].assembly}});
  j["nearest"] = nearest;
  ojson ranking = ojson::array();
  for (size_t i = 0; i < r.ranking.size(); ++i)
    ranking.push_back(rankedJson(space, r.ranking[i], i + 1));
  j["ranking"] = ranking;
  writeText(dir / "ranking.json", j.dump(2) + "\n");
  if (!r.ok()) throw InputError(r.failureMessage(task));

  const RankedCandidate& best = r.ranking.front();
  const std::filesystem::path cat_abs = std::filesystem::absolute(options.catalogue_path);
  const std::string rel =
      std::filesystem::relative(cat_abs, std::filesystem::absolute(dir)).string();
  writeText(dir / "best.yaml", assemblyYaml(space, best.candidate, "design", rel));
  const modular::AssemblySpec spec = toAssembly(space, best.candidate, "design");
  const modular::KinematicGraph graph = modular::buildKinematicGraph(cat, spec);
  writeText(dir / "best_model.yaml", modular::toYaml(modular::planComponents(cat, spec, graph)));
  writeText(dir / "best.svg", designSvg(space, task, best.candidate, best.evaluation.poses,
                                        "modyn design: " + best.description));

  if (options.json) {
    out << j.dump(2) << "\n";
    return;
  }
  out << "modyn design: " << static_cast<long long>(r.sequences) << " chains";
  if (r.method == Method::Enumerate) out << ", " << r.distinct << " distinct robots";
  out << ", " << r.evaluations << " evaluated, " << r.feasible << " feasible ("
      << toString(r.method) << ", objective " << options.objective << ", " << fixed(r.seconds, 2)
      << " s)\n";
  out << "rank  modules  dof  mass kg  torque N m  torque/limit  manipulability  assembly\n";
  for (size_t i = 0; i < r.ranking.size() && i < 10; ++i) {
    const Objectives& ob = r.ranking[i].evaluation.objectives;
    char line[160];
    std::snprintf(line, sizeof line, "%4zu  %7d  %3d  %7.2f  %10.2f  %12.3f  %14.4g  ", i + 1,
                  ob.modules, ob.dof, ob.mass, ob.torque, ob.torque_ratio, ob.manipulability);
    out << line << r.ranking[i].description << "\n";
  }
  out << "best: every pose reached, position error at most ";
  double worst = 0;
  for (const PoseResult& p : best.evaluation.poses) worst = std::max(worst, p.position_error);
  out << worst << " m\nwrote " << (dir / "best.yaml").string() << ", "
      << (dir / "best_model.yaml").string() << ", " << (dir / "ranking.json").string() << ", "
      << (dir / "best.svg").string() << "\n";
}

}  // namespace modyn::cli
