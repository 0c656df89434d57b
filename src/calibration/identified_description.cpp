// An identified model written into the component description.
#include "modyn/calibration/identified_description.hpp"

#include <cmath>

#include "modyn/algorithms/regressor.hpp"
#include "modyn/errors.hpp"

namespace modyn {
namespace {

// The 10 parameters (m, m c, I about the body origin: xx xy xz yy yz zz) in
// body axes of mass properties given in a frame body_T_frame.
InertialParameters inBody(const MassProperties& mp, const Transform& T) {
  const Vector3 c = T.R * mp.com + T.p;
  const Matrix3 I = T.R * mp.inertia * T.R.transpose() +
                    mp.mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  InertialParameters pi;
  pi << mp.mass, mp.mass * c, I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return pi;
}

// The inverse of inBody; false for a mass that is not positive.
bool fromBody(const InertialParameters& pi, const Transform& T, MassProperties& mp) {
  const double m = pi(0);
  if (!(m > 0.0)) return false;
  const Vector3 c = pi.segment<3>(1) / m;
  Matrix3 I;
  I << pi(4), pi(5), pi(6), pi(5), pi(7), pi(8), pi(6), pi(8), pi(9);
  const Matrix3 Ic = I - m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  mp.mass = m;
  mp.com = T.R.transpose() * (c - T.p);
  mp.inertia = T.R.transpose() * Ic * T.R;
  return true;
}

}  // namespace

void applyIdentification(Manipulator& robot, const DynamicIdentificationResult& result,
                         const IdentificationLayout& layout) {
  if (!robot.initialized()) robot.init();
  const Model target = identifiedModel(robot.model(), result, layout);
  // Rod masses first: their ends' shares are then in the compiled bodies.
  for (const LoopClosure& l : target.loops)
    if (auto* rod = dynamic_cast<ConnectingRod*>(robot.find(l.rod))) rod->setMass(l.mass);
  robot.init();
  const Model& now = robot.model();
  const VectorX wanted = inertialParameters(target);
  const VectorX delta = wanted - inertialParameters(now);
  const double scale = 1.0 + wanted.cwiseAbs().maxCoeff();
  for (int b = 1; b < now.nbodies; ++b) {
    const InertialParameters d = delta.segment<10>(10 * static_cast<Eigen::Index>(b - 1));
    if (d.cwiseAbs().maxCoeff() <= 1e-14 * scale) continue;
    // The first Link or Body of the body takes the change (false: it cannot).
    const auto carry = [&](auto* part, const Transform& frame_a) {
      MassProperties mp = part->massProperties();
      if (!fromBody(inBody(mp, frame_a) + d, frame_a, mp)) return false;
      part->setMassProperties(mp);
      return true;
    };
    bool done = false;
    for (const MassComponent& mc : now.mass_components) {
      if (mc.body != b || mc.loop >= 0) continue;
      Component* c = robot.find(mc.component);
      if (auto* l = dynamic_cast<Link*>(c)) {
        done = carry(l, mc.frame_a);
      } else if (auto* bd = dynamic_cast<Body*>(c)) {
        done = carry(bd, mc.frame_a);
      } else {
        continue;
      }
      break;
    }
    if (!done)
      throw Error("applyIdentification: body '" + now.body_names[static_cast<size_t>(b)] +
                  "' of robot '" + robot.name() +
                  "' has no link or body that can carry its identified inertia with a positive "
                  "mass (identify it with the consistent variant, or write the model as URDF)");
  }
  // Friction and rotor inertia of the independent joints, through their gears.
  for (int b = 1; b < now.nbodies; ++b) {
    auto* j = dynamic_cast<Joint*>(robot.find(now.joint_names[static_cast<size_t>(b)]));
    if (j == nullptr) continue;
    const auto i = static_cast<size_t>(b);
    Gear g = j->gear();
    if (layout.friction) {
      g.viscous = target.damping[i] - j->spring().damping;
      g.coulomb = target.coulomb[i];
    }
    if (layout.rotor_inertia) g.rotor_inertia = target.armature[i] / (g.ratio * g.ratio);
    j->setGear(g);
  }
  robot.init();
}

}  // namespace modyn
