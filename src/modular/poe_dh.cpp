// Conversions between local POE chains and standard D-H parameters.
#include <cmath>

#include "modyn/errors.hpp"
#include "modyn/manipulator.hpp"
#include "modyn/modular/poe.hpp"

namespace modyn::modular {

namespace {

// Rz(theta) Tz(d) Tx(a) Rx(alpha), the D-H joint transform.
Transform dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha),
               sa = std::sin(alpha);
  Matrix3 R;
  R << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca;
  return Transform(R, Vector3(a * ct, a * st, d));
}

// "q<k>", built by append (GCC 12 warns falsely about coordinateName(static_cast<size_t>(k))).
std::string coordinateName(size_t k) {
  std::string s = "q";
  return s += std::to_string(k);
}

}  // namespace

DhChain dhFromPoe(const PoeModel& chain, const Transform& link_T_tool) {
  if (chain.joints.empty()) throw ArgumentError("dhFromPoe: the chain has no joints");
  if (!chain.isSerial())
    throw ArgumentError(
        "dhFromPoe: the chain is not serial (joint '" + chain.joints.back().name +
        "' or another does not follow the joint before it); D-H parameters describe serial chains");
  Manipulator robot("poe_chain");
  Base& base = robot.add<Base>("base", chain.base);
  connect(robot, base);
  Connector* prev = &base.frame_b;
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    const PoeJoint& j = chain.joints[i];
    const double w = j.twist.w.norm();
    if (j.prismatic ? !(j.twist.w.norm() <= 1e-12 && std::abs(j.twist.v.norm() - 1.0) <= 1e-9)
                    : !(std::abs(w - 1.0) <= 1e-9 && std::abs(j.twist.v.dot(j.twist.w)) <= 1e-9))
      throw ArgumentError("dhFromPoe: the twist of joint '" + j.name + "' is not a unit " +
                          (j.prismatic ? "translation [v; 0], |v| = 1"
                                       : "rotation [r x w; w], |w| = 1, v . w = 0"));
    // exp(s q) = Tr(r) Rot(w, q) Tr(-r) with r = w x v the point of the axis nearest the
    // origin. A translation has no axis line; D-H needs one: the line through the
    // parent frame's origin, where D-H puts it (poeFromDh then round-trips).
    const Vector3 r = j.prismatic ? Vector3(j.T0.inverse().p) : Vector3(j.twist.w.cross(j.twist.v));
    FixedJoint& in = robot.add<FixedJoint>(j.T0 * Transform::Translation(r));
    Joint& joint =
        j.prismatic
            ? static_cast<Joint&>(robot.add<PrismaticJoint>(j.twist.v, DRIVEN, coordinateName(i)))
            : static_cast<Joint&>(robot.add<RevoluteJoint>(j.twist.w, DRIVEN, coordinateName(i)));
    FixedJoint& out = robot.add<FixedJoint>(Transform::Translation(-r));
    connect(*prev, in.frame_a);
    connect(in.frame_b, joint.frame_a);
    connect(joint.frame_b, out.frame_a);
    prev = &out.frame_b;
  }
  FixedJoint& tool = robot.add<FixedJoint>(link_T_tool, "tool");
  connect(*prev, tool.frame_a);
  robot.init();
  return dhFromModel(robot.model(), robot.model().frameId("tool"));
}

PoeModel poeFromDh(const DhChain& chain) {
  PoeModel poe;
  poe.base = chain.base;  // the base link frame is D-H frame 0
  for (int k = 0; k < chain.size(); ++k) {
    const DhJoint& j = chain.joints[static_cast<size_t>(k)];
    PoeJoint p;
    p.name = coordinateName(static_cast<size_t>(k));
    p.parent = k - 1;
    p.prismatic = j.prismatic;
    const Transform A0 = dh(j.theta, j.d, j.a, j.alpha);
    p.T0 = A0;
    // The joint moves about (along) z of frame k-1: Rz(q) A0 = A0 exp(Ad(A0^-1) z q).
    p.twist = actInv(A0, j.prismatic ? Motion(Vector3::UnitZ(), Vector3::Zero())
                                     : Motion(Vector3::Zero(), Vector3::UnitZ()));
    poe.joints.push_back(p);
  }
  return poe;
}

}  // namespace modyn::modular
