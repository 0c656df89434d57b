// modyn ik MODEL --frame NAME --targets FILE.json [--timeout-ms T] [--seed S]
//                [--solver auto|numerical|analytic]
//
// FILE.json: {"targets": [{"pose": [16 numbers, 4x4 row-major world_T_frame],
//                          "q0": [...] (optional initial guess, model joint order)}]}
// Output:    {"joint_names": [...], "solver": ..., "results": [{"success": bool, "q": [...],
//             "position_error": m, "orientation_error": rad, "iterations": k,
//             "restarts": r, "time_us": t, "reason": "..." (failures only)}]}
// A result is a success only after forward kinematics of the returned q
// reproduces the target to 1e-5 m and 1e-4 rad with q within the joint limits.
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "modyn/errors.hpp"
#include "modyn/ik/analytic_ik.hpp"
#include "modyn/ik/numerical_ik.hpp"

namespace modyn::cli {

namespace {

using nlohmann::json;

constexpr double kCheckPosition = 1e-5;     // m
constexpr double kCheckOrientation = 1e-4;  // rad

struct Target {
  Transform pose;
  bool has_q0 = false;
  VectorX q0;
};

std::vector<Target> parseTargets(const std::string& text, const std::string& source, const Model& model) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(source + ": malformed JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  }
  if (!root.is_object())
    throw InputError(source + ": expected a JSON object with a 'targets' array, found " +
                     std::string(root.type_name()));
  auto list = root.find("targets");
  if (list == root.end()) throw InputError(source + ": missing key 'targets'");
  if (!list->is_array())
    throw InputError(source + ": 'targets' must be an array, not " + std::string(list->type_name()));
  std::vector<Target> out;
  for (size_t i = 0; i < list->size(); ++i) {
    const json& t = (*list)[i];
    const std::string where = source + ": target " + std::to_string(i) + ": ";
    if (!t.is_object()) throw InputError(where + "must be an object, not " + std::string(t.type_name()));
    auto numbers = [&](const char* key, size_t expected, const std::string& what) {
      const json& a = t.at(key);
      if (!a.is_array())
        throw InputError(where + "'" + key + "' must be an array of numbers, not " + std::string(a.type_name()));
      if (a.size() != expected)
        throw InputError(where + "'" + key + "' has " + std::to_string(a.size()) + " entries, expected " +
                         std::to_string(expected) + " (" + what + ")");
      std::vector<double> x(expected);
      for (size_t k = 0; k < expected; ++k) {
        if (!a[k].is_number())
          throw InputError(where + key + "[" + std::to_string(k) + "] must be a number, not " +
                           std::string(a[k].type_name()));
        x[k] = a[k].get<double>();
        if (!std::isfinite(x[k])) throw InputError(where + key + "[" + std::to_string(k) + "] is not finite");
      }
      return x;
    };
    if (!t.contains("pose")) throw InputError(where + "missing key 'pose'");
    const std::vector<double> p = numbers("pose", 16, "a 4x4 matrix, row-major");
    Matrix4 M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) M(r, c) = p[4 * r + c];
    if (std::abs(M(3, 0)) + std::abs(M(3, 1)) + std::abs(M(3, 2)) + std::abs(M(3, 3) - 1.0) > 1e-9)
      throw InputError(where + "'pose' bottom row must be [0, 0, 0, 1]");
    const Matrix3 R = M.topLeftCorner<3, 3>();
    const double orth = (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff();
    if (orth > 1e-6 || R.determinant() < 0.0)
      throw InputError(where + "'pose' rotation is not a rotation matrix (|R^T R - I| = " +
                       std::to_string(orth) + ", det " + std::to_string(R.determinant()) + ")");
    Target tg;
    // Re-orthonormalise the accepted rotation so that FK round-off in the file does not count.
    const Eigen::Quaterniond q(R);
    tg.pose = Transform(q.normalized().toRotationMatrix(), M.topRightCorner<3, 1>());
    if (t.contains("q0") && !t["q0"].is_null()) {
      const std::vector<double> q0 = numbers("q0", static_cast<size_t>(model.nq),
                                             "one per joint coordinate, in the model's joint order");
      tg.has_q0 = true;
      tg.q0 = Eigen::Map<const VectorX>(q0.data(), model.nq);
    }
    out.push_back(std::move(tg));
  }
  return out;
}

VectorX middleOfLimits(const Model& model) {
  VectorX q = VectorX::Zero(model.nq);
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nq_joint[i] != 1) continue;
    const JointLimits& l = model.limits[i];
    if (std::isfinite(l.lower) && std::isfinite(l.upper)) q(model.idx_q[i]) = 0.5 * (l.lower + l.upper);
    else if (std::isfinite(l.lower)) q(model.idx_q[i]) = l.lower;
    else if (std::isfinite(l.upper)) q(model.idx_q[i]) = l.upper;
  }
  return q;
}

bool withinLimits(const Model& model, const VectorX& q) {
  for (int i = 1; i < model.nbodies; ++i) {
    if (model.nq_joint[i] != 1) continue;
    const double x = q(model.idx_q[i]);
    if (!(x >= model.limits[i].lower && x <= model.limits[i].upper)) return false;
  }
  return true;
}

}  // namespace

void runIk(const IkCommandOptions& options, std::ostream& out) {
  if (!(options.timeout_ms > 0.0) || !std::isfinite(options.timeout_ms))
    throw InputError("--timeout-ms must be a positive number of milliseconds");
  if (options.solver != "auto" && options.solver != "numerical" && options.solver != "analytic")
    throw InputError("--solver must be auto, numerical or analytic, not '" + options.solver + "'");
  std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  const Model& model = robot->model();
  const int frame = model.frameId(options.frame);  // ArgumentError listing the frames
  const std::vector<Target> targets =
      parseTargets(readFile(options.targets_path, "targets file"), options.targets_path, model);

  std::unique_ptr<AnalyticIk> analytic;
  if (options.solver != "numerical") analytic = findAnalyticIk(model, frame);
  if (options.solver == "analytic" && !analytic)
    throw InputError("--solver analytic: no closed-form solver accepts frame '" + options.frame +
                     "' of this model (built in: 6R UR-type and 6R spherical-wrist arms)");
  IkOptions io;
  io.time_budget = std::chrono::microseconds(static_cast<long long>(std::llround(options.timeout_ms * 1000.0)));
  io.seed = options.seed;
  io.position_tolerance = 1e-7;
  io.orientation_tolerance = 1e-7;
  std::unique_ptr<NumericalIk> numerical;
  if (!analytic) numerical = std::make_unique<NumericalIk>(model, frame, io);

  Data check(model);
  const VectorX middle = middleOfLimits(model);
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  IkResult r;
  for (const Target& t : targets) {
    const VectorX& q0 = t.has_q0 ? t.q0 : middle;
    std::string reason;
    bool claimed = false;
    if (analytic) {
      const auto t0 = std::chrono::steady_clock::now();
      r.q = q0;
      claimed = analytic->solveNearest(t.pose, q0, r.q);
      r.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      r.iterations = 0;
      r.restarts = 0;
      if (!claimed) reason = "unreachable: the closed form has no solution within the joint limits";
    } else {
      claimed = numerical->solve(t.pose, q0, r);
      if (!claimed) reason = r.message();
    }
    // The independent check of what is reported.
    const Transform& T = framePlacement(model, check, r.q, frame);
    const double perr = (T.p - t.pose.p).norm();
    const double oerr = Eigen::AngleAxisd(t.pose.R * T.R.transpose()).angle();
    bool success = claimed;
    if (claimed && !(perr <= kCheckPosition && oerr <= kCheckOrientation)) {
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
    res["position_error"] = std::isfinite(perr) ? perr : -1.0;
    res["orientation_error"] = std::isfinite(oerr) ? oerr : -1.0;
    res["iterations"] = r.iterations;
    res["restarts"] = r.restarts;
    res["time_us"] = r.time_us;
    if (!success) res["reason"] = reason;
    results.push_back(std::move(res));
  }
  nlohmann::ordered_json result = nlohmann::ordered_json::object();
  result["joint_names"] = model.jointNamesInOrder();
  result["frame"] = options.frame;
  result["solver"] = analytic ? std::string("analytic:") + analytic->name() : std::string("numerical");
  result["results"] = std::move(results);
  out << result.dump(options.indent) << "\n";
}

}  // namespace modyn::cli
