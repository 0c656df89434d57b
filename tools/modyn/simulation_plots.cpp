// modyn simulate --plot DIR (simulation_plots.hpp).
#include "simulation_plots.hpp"

#include <filesystem>

#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"
#include "modyn/joint/joint_type.hpp"

namespace modyn::cli {

SimulationRecord::SimulationRecord(const Model& model, std::size_t capacity)
    : model_(model),
      capacity_(capacity < 2 ? 2 : capacity),
      q_(static_cast<std::size_t>(model.nq)),
      v_(static_cast<std::size_t>(model.nv)) {}

void SimulationRecord::offer(long step, double t, const VectorX& q, const VectorX& v,
                             double kinetic, double potential, bool last) {
  if (!last && step % stride_ != 0) return;
  if (!last && t_.size() == capacity_) {
    thin();
    if (step % stride_ != 0) return;
  }
  t_.push_back(t);
  kinetic_.push_back(kinetic);
  potential_.push_back(potential);
  for (std::size_t i = 0; i < q_.size(); ++i) q_[i].push_back(q(static_cast<Eigen::Index>(i)));
  for (std::size_t i = 0; i < v_.size(); ++i) v_[i].push_back(v(static_cast<Eigen::Index>(i)));
}

// Keep every other sample (those at multiples of the doubled stride: samples
// are kept at multiples of the stride, so the even-indexed ones are those).
void SimulationRecord::thin() {
  auto halve = [](std::vector<double>& x) {
    std::size_t j = 0;
    for (std::size_t k = 0; k < x.size(); k += 2) x[j++] = x[k];
    x.resize(j);
  };
  halve(t_);
  halve(kinetic_);
  halve(potential_);
  for (auto& x : q_) halve(x);
  for (auto& x : v_) halve(x);
  stride_ *= 2;
}

namespace {

// Names of the q (or v) entries in model order: a joint's name, with
// "[k]" for each entry of a multi-coordinate joint.
std::vector<std::string> coordinateNames(const Model& m, bool velocity) {
  std::vector<std::string> names(static_cast<std::size_t>(velocity ? m.nv : m.nq));
  for (int b = 1; b < m.nbodies; ++b) {
    if (m.isCoupled(b)) continue;
    const int first = velocity ? m.idx_v[b] : m.idx_q[b];
    const int n = velocity ? m.nv_joint[b] : m.nq_joint[b];
    for (int k = 0; k < n; ++k) {
      if (first + k >= static_cast<int>(names.size())) continue;
      names[static_cast<std::size_t>(first) + static_cast<std::size_t>(k)] =
          n == 1 ? m.joint_names[b] : m.joint_names[b] + "[" + std::to_string(k) + "]";
    }
  }
  return names;
}

// The unit of the model's coordinates: "rad" or "m" when all joints agree.
std::string unitOf(const Model& m, bool velocity) {
  bool angle = false, length = false, other = false;
  for (int b = 1; b < m.nbodies; ++b) {
    if (m.isCoupled(b)) continue;
    switch (family(m.joint_type[b])) {
      case JointFamily::None:
        break;
      case JointFamily::Revolute:
      case JointFamily::Screw:
        angle = true;
        break;
      case JointFamily::Prismatic:
        length = true;
        break;
      case JointFamily::Free:
      case JointFamily::Spherical:
        other = true;
        break;
    }
  }
  const std::string rate = velocity ? "/s" : "";
  if (angle && !length && !other) return "rad" + rate;
  if (length && !angle && !other) return "m" + rate;
  return velocity ? "rad/s, m/s" : "rad, m, quaternion";
}

}  // namespace

std::vector<std::string> SimulationRecord::write(const std::string& dir,
                                                 const std::string& title) const {
  if (t_.size() < 2) throw Error("simulate --plot: fewer than two samples to plot");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("simulate --plot: cannot create directory '" + dir + "': " + ec.message());
  const std::filesystem::path base(dir);
  std::vector<std::string> written;

  auto series = [&](const std::string& what, const std::vector<std::vector<double>>& values,
                    bool velocity, const std::string& file) {
    plot::Figure f;
    f.title = title + ": " + what;
    f.x = {"time", "s", plot::kAuto, plot::kAuto};
    f.y = {what, unitOf(model_, velocity), plot::kAuto, plot::kAuto};
    const std::vector<std::string> names = coordinateNames(model_, velocity);
    for (std::size_t i = 0; i < values.size(); ++i) f.lines.push_back({names[i], t_, values[i]});
    if (f.lines.empty()) return;
    plot::writeSvgAndPng(f, (base / file).string(), written);
  };
  series("joint positions", q_, false, "joint_positions");
  series("joint velocities", v_, true, "joint_velocities");

  plot::Figure e;
  e.title = title + ": energy";
  e.x = {"time", "s", plot::kAuto, plot::kAuto};
  e.y = {"energy", "J", plot::kAuto, plot::kAuto};
  std::vector<double> total(t_.size());
  for (std::size_t k = 0; k < t_.size(); ++k) total[k] = kinetic_[k] + potential_[k];
  e.lines.push_back({"kinetic", t_, kinetic_});
  e.lines.push_back({"potential", t_, potential_});
  e.lines.push_back({"total", t_, total});
  plot::writeSvgAndPng(e, (base / "energy").string(), written);
  return written;
}

}  // namespace modyn::cli
