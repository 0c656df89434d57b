// modyn singularity MODEL --frame NAME (--q LIST | --states FILE) [--map J1,J2 --out DIR]
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "commands.hpp"
#include "modyn/algorithms/configuration.hpp"
#include "modyn/analysis/singularity.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"
#include "modyn/joint/joint_type.hpp"
#include "states_file.hpp"

namespace modyn::cli {

namespace {

using ojson = nlohmann::ordered_json;

// A number, or null when it is not finite (the condition number at a singularity).
ojson number(double x) {
  return std::isfinite(x) ? ojson(x) : ojson(nullptr);
}

ojson vector(const VectorX& x) {
  ojson a = ojson::array();
  for (Eigen::Index i = 0; i < x.size(); ++i) a.push_back(number(x(i)));
  return a;
}

TaskSpace parseSpace(const std::string& s) {
  if (s == "full") return TaskSpace::Full;
  if (s == "position") return TaskSpace::Position;
  if (s == "orientation") return TaskSpace::Orientation;
  throw InputError("--space must be full, position or orientation, not '" + s + "'");
}

// q in the joint_names order (joint by joint as v; in model order when the
// model has quaternions, whose q and v differ).
VectorX qOut(const Model& m, const JointOrder& order, const VectorX& q) {
  return m.nq == m.nv ? order.vFromModel(q) : q;
}

// The measures and the report of one configuration; vectors of joint rates in
// the file's joint order.
ojson reportJson(const SingularityReport& r, const JointOrder& order) {
  ojson j = ojson::object();
  ojson sigma = ojson::array();
  for (int k = 0; k < r.count; ++k) sigma.push_back(r.sigma(k));
  j["singular_values"] = sigma;
  j["condition"] = number(r.condition);
  j["manipulability"] = r.manipulability;
  j["serial_distance"] = r.serial_distance;
  j["parallel_distance"] = r.parallel_distance;
  j["type"] = toString(r.type);
  ojson lost = ojson::array();
  for (const Vector6& u : r.lost_directions) lost.push_back(vector(u));
  j["lost_directions"] = lost;
  ojson nulls = ojson::array();
  const bool parallel = r.type == SingularityType::Parallel;
  for (const VectorX& n : r.null_motions)
    nulls.push_back(vector(parallel ? n : order.vFromModel(n)));
  j["null_motions"] = nulls;
  j["null_motion_coordinates"] = parallel ? "dependent" : "joints";
  return j;
}

// The grid range of joint `body`: its limits, a revolute joint without them
// over a full turn; a prismatic one without them is an error.
void jointRange(const Model& m, int body, double& lo, double& hi) {
  lo = m.limits[body].lower;
  hi = m.limits[body].upper;
  if (std::isfinite(lo) && std::isfinite(hi) && lo < hi) return;
  if (!isRevolute(m.joint_type[body]))
    throw InputError("--map: joint '" + m.joint_names[body] +
                     "' has no finite limits; a map needs them for a joint that is not revolute");
  lo = -std::numbers::pi;
  hi = std::numbers::pi;
}

}  // namespace

void runSingularity(const SingularityCommandOptions& o, std::ostream& out) {
  std::unique_ptr<Manipulator> robot = loadForCli(o.model);
  const Model& model = robot->model();
  const int frame = model.frameId(o.frame);  // ArgumentError listing the frames
  if (o.q.empty() == o.states_path.empty() && o.map.empty())
    throw InputError("give exactly one of --q and --states (or --map)");
  if (!o.q.empty() && !o.states_path.empty())
    throw InputError("give exactly one of --q and --states");
  SingularityOptions so;
  so.space = parseSpace(o.space);
  so.length_scale = o.length_scale;
  so.tolerance = o.tolerance;
  SingularityAnalyzer an(model, frame, so);

  JointOrder order(model);
  std::vector<VectorX> states;
  if (!o.states_path.empty()) {
    StatesFile file = parseStates(readFile(o.states_path, "states file"), o.states_path, model);
    order = file.order;
    for (State& s : file.states) states.push_back(std::move(s.q));
  } else if (!o.q.empty()) {
    states.push_back(parseNumberList(o.q, model.nq, "--q"));
  }

  ojson j = ojson::object();
  j["frame"] = o.frame;
  j["space"] = toString(so.space);
  j["length_scale"] = so.length_scale;
  j["tolerance"] = so.tolerance;
  j["joint_names"] = order.names();
  j["generic_rank"] = an.genericRank();
  j["task_dimension"] = an.taskDimension();
  j["signed_serial_distance"] = an.signedSerialDistance();
  ojson arr = ojson::array();
  for (size_t i = 0; i < states.size(); ++i) {
    SingularityReport r;
    try {
      r = an.analyze(states[i]);
    } catch (const Error& e) {
      throw InputError((o.states_path.empty() ? std::string("--q")
                                              : o.states_path + ": state " + std::to_string(i)) +
                       ": " + e.what());
    }
    ojson s = ojson::object();
    s["q"] = vector(qOut(model, order, states[i]));
    s.update(reportJson(r, order));
    arr.push_back(s);
  }
  j["states"] = arr;

  if (!o.map.empty()) {
    if (o.out_dir.empty()) throw InputError("--map writes DIR/singularity_map.csv: give --out DIR");
    if (o.grid < 2) throw InputError("--grid must be at least 2");
    std::vector<std::string> names;
    std::stringstream ss(o.map);
    for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
    if (names.size() != 2 || names[0] == names[1])
      throw InputError("--map takes two different joint names, J1,J2");
    std::vector<int> idx;
    VectorX lo(2), hi(2);
    for (int k = 0; k < 2; ++k) {
      const int b =
          model.jointId(names[static_cast<size_t>(k)]);  // ArgumentError naming the joints
      if (model.isCoupled(b) || model.nq_joint[b] != 1 || model.nv_joint[b] != 1)
        throw InputError("--map: joint '" + names[static_cast<size_t>(k)] +
                         "' is not an independent one-coordinate joint");
      idx.push_back(model.idx_q[b]);
      jointRange(model, b, lo(k), hi(k));
    }
    // The other joints at the first state, else where the loops were
    // assembled (the neutral configuration without loops).
    const VectorX q0 = !states.empty()       ? states.front()
                       : model.loops.empty() ? neutralConfiguration(model)
                                             : VectorX(model.assembly_q_tree.head(model.nq));
    std::filesystem::create_directories(o.out_dir);
    const std::string csv = (std::filesystem::path(o.out_dir) / "singularity_map.csv").string();
    std::ofstream f(csv);
    if (!f) throw InputError("cannot write " + csv);
    f.precision(10);
    f << "j1,j2,serial_distance,parallel_distance,closes\n";
    SingularityMeasures m;
    VectorX q = q0;
    // The picture: one cell per grid point, coloured by the serial distance
    // (empty where the loops do not close), the singular points marked.
    plot::Image image;
    image.nx = image.ny = o.grid;
    const double dx = (hi(0) - lo(0)) / (o.grid - 1), dy = (hi(1) - lo(1)) / (o.grid - 1);
    image.x0 = lo(0) - dx / 2;
    image.x1 = hi(0) + dx / 2;
    image.y0 = lo(1) - dy / 2;
    image.y1 = hi(1) + dy / 2;
    image.values.assign(static_cast<size_t>(o.grid) * static_cast<size_t>(o.grid), plot::kAuto);
    for (int a = 0; a < o.grid; ++a)
      for (int b = 0; b < o.grid; ++b) {
        q(idx[0]) = lo(0) + (hi(0) - lo(0)) * a / (o.grid - 1);
        q(idx[1]) = lo(1) + (hi(1) - lo(1)) * b / (o.grid - 1);
        const bool closes = an.measure(q, m);
        if (closes)
          image.values[static_cast<size_t>(b) * static_cast<size_t>(o.grid) +
                       static_cast<size_t>(a)] = m.serial_distance;
        f << q(idx[0]) << ',' << q(idx[1]) << ',' << (closes ? m.serial_distance : 0.0) << ','
          << (closes ? m.parallel_distance : 0.0) << ',' << (closes ? 1 : 0) << '\n';
      }
    if (!f) throw InputError("cannot write " + csv);
    const auto pts = findSingularitiesOnGrid(an, q0, idx, lo, hi, {o.grid, o.grid});
    ojson mj = ojson::object();
    mj["j1"] = names[0];
    mj["j2"] = names[1];
    mj["range_j1"] = {lo(0), hi(0)};
    mj["range_j2"] = {lo(1), hi(1)};
    mj["grid"] = o.grid;
    mj["csv"] = csv;
    ojson pj = ojson::array();
    for (const SingularPoint& p : pts) {
      ojson s = ojson::object();
      s["q"] = vector(qOut(model, order, p.q));
      s["j1"] = p.q(idx[0]);
      s["j2"] = p.q(idx[1]);
      s.update(reportJson(p.report, order));
      pj.push_back(s);
    }
    mj["singular_points"] = pj;
    plot::Figure fig;
    fig.title = "Singularity map of '" + o.frame + "' (" + model.name + ")";
    auto unit = [&](int k) {
      return isRevolute(
                 model
                     .joint_type[static_cast<size_t>(model.jointId(names[static_cast<size_t>(k)]))])
                 ? "rad"
                 : "m";
    };
    fig.x = {names[0], unit(0), plot::kAuto, plot::kAuto};
    fig.y = {names[1], unit(1), plot::kAuto, plot::kAuto};
    fig.color = {an.signedSerialDistance() ? "serial distance (signed) sigma_r / sigma_1"
                                           : "serial distance sigma_r / sigma_1",
                 "", plot::kAuto, plot::kAuto};
    fig.images.push_back(image);
    for (const SingularPoint& p : pts)
      fig.markers.push_back({p.q(idx[0]), p.q(idx[1]), toString(p.type)});
    ojson files = ojson::array();
    for (const char* ext : {".svg", ".png"}) {
      const std::string path =
          (std::filesystem::path(o.out_dir) / "singularity_map").string() + ext;
      plot::write(fig, path);
      files.push_back(path);
    }
    mj["files"] = files;
    j["map"] = mj;
  }
  out << j.dump(o.indent, ' ', false, ojson::error_handler_t::replace) << "\n";
}

}  // namespace modyn::cli
