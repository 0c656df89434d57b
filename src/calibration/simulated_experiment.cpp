// Simulated calibration experiments with known injected errors.
#include "modyn/calibration/simulated_experiment.hpp"

#include <algorithm>
#include <random>

#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn {
namespace {

// A vector uniform in the ball of radius `radius` (dimension 1, 2 or 3).
VectorX inBall(std::mt19937_64& rng, int dim, double radius) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u;
  VectorX v = VectorX::NullaryExpr(dim, [&] { return g(rng); });
  const double norm = v.norm();
  if (norm == 0.0) return v;
  return v * (radius * std::pow(u(rng), 1.0 / dim) / norm);
}

}  // namespace

SimulatedExperiment simulateCalibrationExperiment(Manipulator& robot, const std::string& frame_name,
                                                  const SimulatedExperimentOptions& o) {
  if (o.identification < 0 || o.validation < 0 || o.max_translation < 0 || o.max_rotation < 0 ||
      o.position_noise < 0 || o.orientation_noise < 0)
    throw ArgumentError(
        "simulateCalibrationExperiment: counts, error sizes and noise must be >= 0");
  ComponentParameterEditor editor(robot);
  const Model& nominal = robot.model();
  std::vector<int> frames{nominal.frameId(frame_name)};
  for (const std::string& f : o.other_frames) frames.push_back(nominal.frameId(f));
  std::mt19937_64 rng(o.seed);
  SimulatedExperiment ex;
  ex.true_errors = VectorX::Zero(editor.size());
  for (const ComponentParameter& p : nominal.component_parameters) {
    switch (p.kind) {
      case ComponentParameterKind::Placement:
        ex.true_errors.segment<3>(p.col) = inBall(rng, 3, o.max_translation);
        ex.true_errors.segment<3>(p.col + 3) = inBall(rng, 3, o.max_rotation);
        break;
      case ComponentParameterKind::Axis:  // a tilt of at most max_rotation
        ex.true_errors.segment<2>(p.col) = inBall(rng, 2, std::tan(o.max_rotation));
        break;
      case ComponentParameterKind::Length:
        ex.true_errors(p.col) = inBall(rng, 1, o.max_translation)(0);
        break;
      case ComponentParameterKind::Offset: {  // an angle, or a length for a sliding joint
        const JointType t = nominal.joint_type[static_cast<size_t>(p.body)];
        const bool slides = family(t) == JointFamily::Prismatic;
        ex.true_errors(p.col) = inBall(rng, 1, slides ? o.max_translation : o.max_rotation)(0);
        break;
      }
    }
  }
  // Configurations from the nominal model (its limits), measured on the perturbed one.
  const int nq = nominal.nq;
  const bool range = o.q_low < o.q_high;
  std::uniform_real_distribution<double> uq(o.q_low, o.q_high);
  std::normal_distribution<double> g;
  std::vector<VectorX> qs;
  const int total = o.identification + o.validation;
  qs.reserve(static_cast<std::size_t>(std::max(total, 0)));
  for (int k = 0; k < total; ++k)
    qs.push_back(range ? VectorX(VectorX::NullaryExpr(nq, [&] { return uq(rng); }))
                       : randomConfiguration(nominal, rng));
  editor.apply(ex.true_errors);
  {
    const Model& m = robot.model();
    Data d(m);
    for (int k = 0; k < total; ++k)
      for (size_t f = 0; f < frames.size(); ++f) {
        PoseMeasurement exact{qs[static_cast<size_t>(k)],
                              framePlacement(m, d, qs[static_cast<size_t>(k)], frames[f]),
                              f == 0 ? std::string() : o.other_frames[f - 1]};
        PoseMeasurement noisy = exact;
        noisy.pose.p += o.position_noise * Vector3::NullaryExpr([&] { return g(rng); });
        noisy.pose.R = expSO3(o.orientation_noise * Vector3::NullaryExpr([&] { return g(rng); })) *
                       noisy.pose.R;
        if (k < o.identification) {
          ex.identification.push_back(noisy);
        } else {
          ex.validation.push_back(noisy);
          ex.validation_exact.push_back(exact);
        }
      }
  }
  editor.restore();
  return ex;
}

}  // namespace modyn
