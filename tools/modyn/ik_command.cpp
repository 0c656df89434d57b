// modyn ik MODEL --frame NAME --targets FILE.json [--timeout-ms T] [--seed S]
//                [--solver auto|numerical|analytic] [--plot DIR]
//
// FILE.json: {"targets": [{"pose": [16 numbers, 4x4 row-major world_T_frame],
//                          "q0": [...] (optional initial guess, model joint order)}]};
//            "position": [x, y, z] instead of "pose" asks for the frame origin only.
// Output:    {"joint_names": [...], "solver": ..., "results": [{"success": bool, "q": [...],
//             "position_error": m, "orientation_error": rad, "iterations": k,
//             "restarts": r, "time_us": t, "reason": "..." (failures only)}]}
// A result is a success only after forward kinematics of the returned q
// reproduces the target to 1e-5 m and 1e-4 rad (position targets: 1e-5 m)
// with q within the joint limits. Closed-loop models: q holds the
// independent joints, the loops closed by every evaluation.
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "ik_plots.hpp"
#include "ik_targets.hpp"
#include "modyn/errors.hpp"
#include "modyn/ik/analytic_ik.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "progress_bar.hpp"

namespace modyn::cli {

namespace {

using nlohmann::json;

constexpr double kCheckPosition = 1e-5;     // m
constexpr double kCheckOrientation = 1e-4;  // rad
// Longest accepted --timeout-ms (one day): beyond it the per-target deadline is
// no longer a useful bound, and far beyond it the clock arithmetic overflows.
constexpr double kMaxTimeoutMs = 86'400'000.0;

VectorX middleOfLimits(const Model& model) {
  VectorX q = VectorX::Zero(model.nq);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nq_joint[i] != 1 || model.isCoupled(i)) continue;  // coupled: not in q
    const JointLimits& l = model.limits[i];
    if (std::isfinite(l.lower) && std::isfinite(l.upper))
      q(model.idx_q[i]) = 0.5 * (l.lower + l.upper);
    else if (std::isfinite(l.lower))
      q(model.idx_q[i]) = l.lower;
    else if (std::isfinite(l.upper))
      q(model.idx_q[i]) = l.upper;
  }
  return q;
}

bool withinLimits(const Model& model, const VectorX& q) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nq_joint[i] != 1 || model.isCoupled(i)) continue;
    const double x = q(model.idx_q[i]);
    if (!(x >= model.limits[i].lower && x <= model.limits[i].upper)) return false;
  }
  return true;
}

}  // namespace

void runIk(const IkCommandOptions& options, std::ostream& out) {
  if (!(options.timeout_ms > 0.0) || !(options.timeout_ms <= kMaxTimeoutMs))
    throw InputError(
        "--timeout-ms must be a positive number of milliseconds, at most 86400000 (one day)");
  if (options.solver != "auto" && options.solver != "numerical" && options.solver != "analytic")
    throw InputError("--solver must be auto, numerical or analytic, not '" + options.solver + "'");
  std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  const Model& model = robot->model();
  const int frame = model.frameId(options.frame);  // ArgumentError listing the frames
  const std::vector<IkTargetEntry> targets =
      parseIkTargets(readFile(options.targets_path, "targets file"), options.targets_path, model);

  std::unique_ptr<AnalyticIk> analytic;
  if (options.solver != "numerical") analytic = findAnalyticIk(model, frame);
  if (options.solver == "analytic" && !analytic)
    throw InputError("--solver analytic: no closed-form solver accepts frame '" + options.frame +
                     "' of this model (built in: 6R UR-type and 6R spherical-wrist arms, 4-axis "
                     "parallelogram palletizers)");
  IkOptions io;
  io.time_budget = std::chrono::microseconds(std::llround(options.timeout_ms * 1000.0));
  io.seed = options.seed;
  io.position_tolerance = 1e-7;
  io.orientation_tolerance = 1e-7;
  // Also with a closed form: when it has no solution, the numerical solver
  // looks for the best configuration to report.
  NumericalIk numerical(model, frame, io);
  std::unique_ptr<NumericalIk> position_ik;  // made for the first position target

  Data check(model);
  const VectorX middle = middleOfLimits(model);
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  IkResult r;
  std::vector<IkOutcome> outcomes;
  ProgressBar progress("ik");
  for (const IkTargetEntry& t : targets) {
    progress.update(outcomes.size(), targets.size());
    const VectorX& q0 = t.has_q0 ? t.q0 : middle;
    std::string reason;
    bool claimed = false;
    if (t.position_only) {
      if (!position_ik) {
        IkOptions po = io;
        po.target = IkTarget::Position;
        position_ik = std::make_unique<NumericalIk>(model, frame, po);
      }
      claimed = position_ik->solve(t.pose, q0, r);
      if (!claimed) reason = r.message();
    } else if (analytic) {
      const auto t0 = std::chrono::steady_clock::now();
      r.q = q0;
      claimed = analytic->solveNearest(t.pose, q0, r.q);
      r.iterations = 0;
      r.restarts = 0;
      if (!claimed) {
        // Nothing exact within the limits: report the nearest configuration the
        // numerical solver finds (a success if it does reach the target).
        claimed = numerical.solve(t.pose, q0, r);
        if (!claimed)
          reason =
              "unreachable: the closed form has no solution within the joint limits (q: the best "
              "configuration the numerical solver found)";
      }
      r.time_us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    } else {
      claimed = numerical.solve(t.pose, q0, r);
      if (!claimed) reason = r.message();
    }
    // The independent check of what is reported.
    const Transform& T = framePlacement(model, check, r.q, frame);
    const double perr = (T.p - t.pose.p).stableNorm();
    const double oerr = Eigen::AngleAxisd(t.pose.R * T.R.transpose()).angle();
    bool success = claimed;
    if (claimed && !(perr <= kCheckPosition && (t.position_only || oerr <= kCheckOrientation))) {
      success = false;
      reason = "the solution failed the forward-kinematics check (1e-5 m, 1e-4 rad)";
    }
    if (claimed && !withinLimits(model, r.q)) {
      success = false;
      reason = "limits: the solution is outside the joint limits";
    }
    nlohmann::ordered_json res = nlohmann::ordered_json::object();
    res["success"] = success;
    std::vector<double> q(r.q.data(), r.q.data() + r.q.size());
    res["q"] = q;
    if (!r.q.allFinite() || !std::isfinite(perr) || !std::isfinite(oerr))
      throw InputError(options.targets_path + ": target " + std::to_string(results.size()) +
                       ": the solver's result is not finite");
    res["position_error"] = perr;
    if (t.position_only)
      res["orientation_error"] = nullptr;  // not asked for
    else
      res["orientation_error"] = oerr;
    res["iterations"] = r.iterations;
    res["restarts"] = r.restarts;
    res["time_us"] = r.time_us;
    if (!success) res["reason"] = reason;
    results.push_back(std::move(res));
    outcomes.push_back({success, t.position_only, r.time_us, perr, oerr});
  }
  nlohmann::ordered_json result = nlohmann::ordered_json::object();
  result["joint_names"] = model.jointNamesInOrder();
  result["frame"] = options.frame;
  result["solver"] =
      analytic ? std::string("analytic:") + analytic->name() : std::string("numerical");
  result["results"] = std::move(results);
  if (!options.plot_dir.empty())
    result["plots"] =
        writeIkPlots(options.plot_dir, "ik of frame '" + options.frame + "'", outcomes);
  out << result.dump(options.indent) << "\n";
}

}  // namespace modyn::cli
