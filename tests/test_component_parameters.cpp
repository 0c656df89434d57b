// Parameters per component as written in the description: the joint torques'
// sensitivity to a link's or payload's own mass properties, and a frame pose's
// sensitivity to placements, joint axes and rod lengths. Each against central
// finite differences of models rebuilt (init()) from perturbed descriptions,
// on random trees, a four-bar with a payload and a tool, the palletizer and
// the Delta; and one closed form.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>

#include "modyn/algorithms/parameter_jacobian.hpp"
#include "modyn/algorithms/regressor.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {
// Named: the helpers share a unity batch with other test files' helpers.
namespace component_parameters {

constexpr double kG = 9.81;

Vector6 poseRate(const Transform& Tm, const Transform& Tp, double h) {
  Vector6 r;
  r << (Tp.p - Tm.p) / h, logSO3(Tp.R * Tm.R.transpose()) / h;
  return r;
}

// init() measures a rod length given as 0 at the assembly; a perturbed
// placement would change it too. Hold every rod at its compiled length.
void holdRodLengths(Manipulator& robot) {
  for (const LoopClosure& l : robot.model().loops)
    if (auto* rod = dynamic_cast<ConnectingRod*>(robot.find(l.rod))) rod->setLength(l.length);
  robot.init();
}

// Sets parameter `col` (0 .. ncols-1) of component p in the description to its
// value there plus s (s = 0 restores it).
std::function<void(double)> kinematicEdit(Manipulator& robot, const ComponentParameter& p,
                                          int col) {
  const auto placed = [col](Transform T, double s) {
    if (col < 3)
      T.p(col) += s;
    else
      T.R = T.R * expSO3(Vector3::Unit(col - 3) * s);
    return T;
  };
  Component* c = robot.find(p.component);
  switch (p.kind) {
    case ComponentParameterKind::Placement: {
      if (c == nullptr) {  // a Link's port, "link.port"
        const size_t dot = p.component.rfind('.');
        auto* link = static_cast<Link*>(robot.find(p.component.substr(0, dot)));
        const std::string port = p.component.substr(dot + 1);
        Transform T0;
        for (const auto& pt : link->ports())
          if (pt.connector->name() == port) T0 = pt.placement;
        return [=](double s) { link->setPortPlacement(port, placed(T0, s)); };
      }
      switch (c->kind()) {
        case ComponentKind::Base: {
          auto* b = static_cast<Base*>(c);
          const Transform T0 = b->placement();
          return [=](double s) { b->setPlacement(placed(T0, s)); };
        }
        case ComponentKind::Link: {
          auto* l = static_cast<Link*>(c);
          const Transform T0 = l->placement();
          return [=](double s) { l->setPlacement(placed(T0, s)); };
        }
        default: {
          auto* f = static_cast<FixedJoint*>(c);
          const Transform T0 = f->placement();
          return [=](double s) { f->setPlacement(placed(T0, s)); };
        }
      }
    }
    case ComponentParameterKind::Axis: {
      auto* j = static_cast<Joint*>(c);
      const Vector3 a0 = j->axis();
      const Vector3 u = col == 0 ? p.u1 : p.u2;
      return [=](double s) { j->setAxis(s == 0.0 ? a0 : Vector3(a0.normalized() + s * u)); };
    }
    case ComponentParameterKind::Length: {
      auto* r = static_cast<ConnectingRod*>(c);
      const double L0 = r->length();
      return [=](double s) { r->setLength(L0 + s); };
    }
    case ComponentParameterKind::Offset: {
      if (auto* j = dynamic_cast<Joint*>(c)) {
        const double o0 = j->offset();
        return [=](double s) { j->setOffset(o0 + s); };
      }
      auto* r = static_cast<ActuatedRod*>(c);
      const double o0 = r->offset();
      return [=](double s) { r->setOffset(o0 + s); };
    }
  }
  return nullptr;
}

// Every column of frameComponentParameterJacobian at each q against finite
// differences of rebuilt models; returns the worst relative error.
double checkKinematicColumns(Manipulator& robot, const std::string& frame_name,
                             const std::vector<VectorX>& qs, const std::string& what) {
  holdRodLengths(robot);
  const Model m0 = robot.model();
  Data d(m0);
  const int frame = m0.frameId(frame_name);
  std::vector<Matrix6X> J;
  for (const VectorX& q : qs) J.push_back(frameComponentParameterJacobian(m0, d, q, frame));
  const double h = 1e-6;
  double worst = 0.0;
  for (const ComponentParameter& p : m0.component_parameters) {
    for (int c = 0; c < p.ncols(); ++c) {
      const auto edit = kinematicEdit(robot, p, c);
      std::vector<Transform> plus, minus;
      for (double s : {h, -h}) {
        edit(s);
        robot.init();
        const Model& m = robot.model();
        Data dp(m);
        for (const VectorX& q : qs)
          (s > 0 ? plus : minus).push_back(framePlacement(m, dp, q, m.frameId(frame_name)));
      }
      edit(0.0);
      for (size_t k = 0; k < qs.size(); ++k) {
        const Vector6 fd = poseRate(minus[k], plus[k], 2 * h);
        const double err = (J[k].col(p.col + c) - fd).norm() / (1.0 + fd.norm());
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << what << ": " << m0.component_parameter_names[p.col + c]
                             << " at sample " << k << "\n  J  " << J[k].col(p.col + c).transpose()
                             << "\n  fd " << fd.transpose();
      }
    }
  }
  robot.init();
  return worst;
}

// Sets parameter k of the named Link's or Body's mass properties to its value
// plus s (an off-diagonal moment moves both entries).
std::function<void(double)> massEdit(Manipulator& robot, const std::string& name, MassParameter k) {
  Component* c = robot.find(name);
  if (c->kind() == ComponentKind::ConnectingRod) {
    auto* rod = static_cast<ConnectingRod*>(c);
    const double m0 = rod->mass();
    return [=](double s) { rod->setMass(m0 + s); };
  }
  const bool link = c->kind() == ComponentKind::Link;
  const MassProperties mp0 =
      link ? static_cast<Link*>(c)->massProperties() : static_cast<Body*>(c)->massProperties();
  return [=](double s) {
    MassProperties mp = mp0;
    const int ki = static_cast<int>(k);
    if (k == MassParameter::Mass) {
      mp.mass += s;
    } else if (ki <= 3) {
      mp.com(ki - 1) += s;
    } else {
      constexpr int row[6] = {0, 0, 0, 1, 1, 2}, col[6] = {0, 1, 2, 1, 2, 2};
      const int e = ki - 4;
      mp.inertia(row[e], col[e]) += s;
      if (row[e] != col[e]) mp.inertia(col[e], row[e]) += s;
    }
    if (link)
      static_cast<Link*>(c)->setMassProperties(mp);
    else
      static_cast<Body*>(c)->setMassProperties(mp);
  };
}

// Every MassParameter of every named link and body, and the mass of every
// named rod, against finite differences of rnea of rebuilt models (one-sided
// for a massless rod, which cannot lose mass: tau is linear in it); returns the
// worst relative error.
double checkMassColumns(Manipulator& robot, const std::vector<VectorX>& qs,
                        const std::vector<VectorX>& vs, const std::vector<VectorX>& as,
                        const std::string& what) {
  robot.options().inertia = InertiaCheck::Warn;  // a moment moved by h may break the triangle
  robot.init();
  const Model m0 = robot.model();
  Data d(m0);
  const double h = 1e-5;
  double worst = 0.0;
  for (size_t ci = 0; ci < m0.mass_components.size(); ++ci) {
    const MassComponent& mc = m0.mass_components[ci];
    for (int k = 0; k < (mc.loop >= 0 ? 1 : 10); ++k) {
      const auto param = static_cast<MassParameter>(k);
      const auto edit = massEdit(robot, mc.component, param);
      const double low = mc.loop >= 0 && mc.mass < h ? 0.0 : -h;
      std::vector<VectorX> plus, minus;
      for (double s : {h, low}) {
        edit(s);
        robot.init();
        const Model& m = robot.model();
        Data dp(m);
        for (size_t n = 0; n < qs.size(); ++n)
          (s > 0 ? plus : minus).push_back(rnea(m, dp, qs[n], vs[n], as[n]));
      }
      edit(0.0);
      for (size_t n = 0; n < qs.size(); ++n) {
        const VectorX fd = (plus[n] - minus[n]) / (h - low);
        const VectorX dtau =
            jointTorqueComponentDerivative(m0, d, qs[n], vs[n], as[n], static_cast<int>(ci), param);
        const double err = (dtau - fd).norm() / (1.0 + fd.norm());
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-6) << what << ": " << mc.component << " parameter " << k << " at sample "
                             << n << "\n  dtau " << dtau.transpose() << "\n  fd   "
                             << fd.transpose();
      }
    }
  }
  robot.init();
  return worst;
}

// A two-joint arm in the x-z plane (both axes y, gravity -z): links of 0.4 m
// along x, a 1.5 kg payload Body on the second link 0.3 m from the elbow
// with its own centre of mass 0.05 m further out.
std::unique_ptr<Manipulator> twoJointArmWithPayload() {
  auto robot = std::make_unique<Manipulator>("two_joint");
  auto& base = robot->add<Base>("base");
  auto& r1 = robot->add<RevoluteJoint>(Axis::Y, "r1");
  auto& l1 = robot->add<Link>(Transform::Translation({0.4, 0, 0}),
                              MassProperties{2.0, {0.2, 0, 0}, Matrix3::Identity() * 0.02}, "l1");
  auto& r2 = robot->add<RevoluteJoint>(Axis::Y, "r2");
  auto& l2 = robot->add<Link>(Transform::Translation({0.3, 0, 0}),
                              MassProperties{1.0, {0.15, 0, 0}, Matrix3::Identity() * 0.01}, "l2");
  auto& payload =
      robot->add<Body>(MassProperties{1.5, {0.05, 0, 0}, Matrix3::Identity() * 0.002}, "payload");
  connect(*robot, base);
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, l1.frame_a);
  connect(l1.frame_b, r2.frame_a);
  connect(r2.frame_b, l2.frame_a);
  connect(l2.frame_b, payload.frame_a);
  robot->init();
  return robot;
}

// A four-bar (crank and rocker about z, gravity -y) with a payload on the
// rocker, a tool frame on the coupler side of the crank and the rocker's
// ground pivot on a fixed joint.
std::unique_ptr<Manipulator> fourBarWithPayload() {
  auto robot = std::make_unique<Manipulator>("four_bar");
  robot->options().gravity = Vector3(0, -kG, 0);
  auto& base = robot->add<Base>("base");
  auto& crank_joint = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "crank_joint");
  auto& crank =
      robot->add<Link>(Transform::Translation({0.2 * std::cos(1.0), 0.2 * std::sin(1.0), 0}),
                       MassProperties{1.5, {0.1, 0.05, 0}, Matrix3::Identity() * 0.004}, "crank");
  auto& tool =
      robot->add<FixedJoint>(Transform(expSO3({0.1, 0.2, 0.3}), {0.02, 0.01, 0.03}), "tool");
  auto& pivot = robot->add<FixedJoint>(Transform::Translation({0.5, 0, 0}), "pivot");
  auto& rocker_joint = robot->add<RevoluteJoint>(Axis::Z, DEPENDENT, "rocker_joint");
  auto& rocker =
      robot->add<Link>(Transform::Translation({0.4 * std::cos(1.8), 0.4 * std::sin(1.8), 0}),
                       MassProperties{2.5, {-0.04, 0.2, 0}, Matrix3::Identity() * 0.03}, "rocker");
  auto& payload = robot->add<Body>(
      MassProperties{0.7, {0.03, -0.02, 0.01}, Matrix3::Identity() * 0.001}, "payload");
  auto& coupler = robot->add<ConnectingRod>(0.0, 0.0, "coupler");
  connect(*robot, base);
  connect(base.frame_b, crank_joint.frame_a);
  connect(crank_joint.frame_b, crank.frame_a);
  connect(crank.frame_b, tool.frame_a);
  connect(base.frame_b, pivot.frame_a);
  connect(pivot.frame_b, rocker_joint.frame_a);
  connect(rocker_joint.frame_b, rocker.frame_a);
  connect(rocker.frame_b, payload.frame_a);
  connect(crank.frame_b, coupler.frame_a1);
  connect(rocker.frame_b, coupler.frame_a2);
  robot->init();
  return robot;
}

std::vector<VectorX> uniformConfigurations(const Model& m, std::mt19937_64& rng, double lo,
                                           double hi, int n) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<VectorX> qs;
  for (int k = 0; k < n; ++k) qs.push_back(VectorX::NullaryExpr(m.nq, [&] { return u(rng); }));
  return qs;
}
std::vector<VectorX> randomVectors(std::mt19937_64& rng, int size, int n) {
  std::vector<VectorX> out;
  for (int k = 0; k < n; ++k) out.push_back(test::randomVector(rng, size));
  return out;
}

// The closed form: holding a payload of mass m at rest needs tau_i = -g m x_i
// about axis y, x_i the payload's centre of mass ahead of joint i along x
// (0.75 and 0.35 m at q = 0), so d tau / d m = -g (0.75, 0.35). The merged
// body's first parameter column keeps its first moment, so it moves the mass
// to the elbow and gives (-g 0.4, 0): not the payload's mass.
TEST(ComponentParameters, PayloadMassSensitivityOfTheTwoJointArm) {
  auto robot = twoJointArmWithPayload();
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = VectorX::Zero(2), zero = VectorX::Zero(2);
  const int payload = m.massComponentId("payload");
  const VectorX dtau =
      jointTorqueComponentDerivative(m, d, q, zero, zero, payload, MassParameter::Mass);
  EXPECT_NEAR(dtau(0), -kG * 0.75, 1e-12);
  EXPECT_NEAR(dtau(1), -kG * 0.35, 1e-12);
  EXPECT_EQ(robot->do_forcePrime(q, zero, zero, "payload"), dtau);  // the classic name
  const VectorX merged = jointTorqueParameterDerivative(m, d, q, zero, zero, 2, 0);
  EXPECT_NEAR(merged(0), -kG * 0.4, 1e-12);
  EXPECT_NEAR(merged(1), 0.0, 1e-12);
  std::printf("d tau / d m_payload = [%.4f, %.4f]; merged body column 0 = [%.4f, %.4f]\n", dtau(0),
              dtau(1), merged(0), merged(1));
  // And everything against finite differences, in motion.
  std::mt19937_64 rng(5);
  const auto qs = uniformConfigurations(m, rng, -1.5, 1.5, 3);
  checkMassColumns(*robot, qs, randomVectors(rng, 2, 3), randomVectors(rng, 2, 3), "two-joint");
}

TEST(ComponentParameters, TorqueSensitivitiesOnRandomTrees) {
  std::mt19937_64 rng(1200);
  double worst = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    auto robot = test::randomTree(
        rng, {.joints = 2 + trial % 5, .free_flyer = trial % 4 == 3, .spherical = trial % 3 == 2});
    const Model& m = robot->model();
    std::vector<VectorX> qs;
    for (int k = 0; k < 2; ++k) qs.push_back(randomConfiguration(m, rng));
    worst = std::max(worst, checkMassColumns(*robot, qs, randomVectors(rng, m.nv, 2),
                                             randomVectors(rng, m.nv, 2),
                                             "random tree " + std::to_string(trial)));
  }
  std::printf("random trees: worst relative error %.2e\n", worst);
}

TEST(ComponentParameters, TorqueSensitivitiesThroughLoops) {
  struct Case {
    std::unique_ptr<Manipulator> robot;
    double lo, hi;
    const char* what;
  };
  Case cases[] = {{loadYaml(test::sourcePath("models/palletizer.yaml")), -0.4, 0.4, "palletizer"},
                  {loadYaml(test::sourcePath("models/delta.yaml")), -0.3, 0.7, "delta"},
                  {fourBarWithPayload(), -0.5, 0.5, "four-bar"}};
  for (Case& c : cases) {
    std::mt19937_64 rng(77);
    const Model& m = c.robot->model();
    const auto qs = uniformConfigurations(m, rng, c.lo, c.hi, 2);
    const double worst = checkMassColumns(*c.robot, qs, randomVectors(rng, m.nv, 2),
                                          randomVectors(rng, m.nv, 2), c.what);
    std::printf("%s: %zu mass components (rods included), worst relative error %.2e\n", c.what,
                c.robot->model().mass_components.size(), worst);
  }
}

TEST(ComponentParameters, KinematicColumnsOnRandomTrees) {
  std::mt19937_64 rng(1300);
  double worst = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    auto robot = test::randomTree(
        rng, {.joints = 2 + trial % 6, .free_flyer = trial % 4 == 3, .spherical = trial % 3 == 2});
    const Model& m = robot->model();
    std::vector<VectorX> qs;
    for (int k = 0; k < 2; ++k) qs.push_back(randomConfiguration(m, rng));
    // The last frame, and one drawn among the others.
    const std::string last = m.frames.back().name;
    const std::string other = m.frames[rng() % m.frames.size()].name;
    for (const std::string& f : {last, other})
      worst = std::max(
          worst, checkKinematicColumns(*robot, f, qs,
                                       "random tree " + std::to_string(trial) + " frame " + f));
  }
  std::printf("random trees: worst relative error %.2e\n", worst);
}

// Joint offsets folded into the placements: each joint moves by q + offset
// (the same poses as the model without offsets at q + offset), and the columns
// (the offsets' own, and the axes', which act on X_J(q + offset)) still match
// finite differences.
TEST(ComponentParameters, KinematicColumnsWithJointOffsets) {
  std::mt19937_64 rng(1301);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  double worst = 0.0;
  for (int trial = 0; trial < 4; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 3 + trial});
    const Model m0 = robot->model();  // one-coordinate joints only: q index = joint order
    VectorX offsets(m0.nq);
    for (int k = 0; k < m0.nq; ++k) {
      offsets(k) = u(rng);
      static_cast<Joint*>(robot->find(m0.jointNamesInOrder()[static_cast<size_t>(k)]))
          ->setOffset(offsets(k));
    }
    robot->init();
    const Model& m = robot->model();
    int named = 0;  // every offset a parameter, named after its joint
    for (const std::string& n : m.component_parameter_names)
      named += n.size() > 7 && n.compare(n.size() - 7, 7, ".offset") == 0 ? 1 : 0;
    EXPECT_EQ(named, m0.nq);
    const VectorX q = randomConfiguration(m, rng);
    Data d(m), d0(m0);
    const std::string f = m.frames.back().name;
    EXPECT_TRUE(framePlacement(m, d, q, m.frameId(f))
                    .isApprox(framePlacement(m0, d0, q + offsets, m0.frameId(f)), 1e-12))
        << "trial " << trial;
    worst =
        std::max(worst, checkKinematicColumns(*robot, f, {q}, "offsets " + std::to_string(trial)));
  }
  std::printf("random trees with offsets: worst relative error %.2e\n", worst);
}

TEST(ComponentParameters, KinematicColumnsThroughLoops) {
  struct Case {
    std::unique_ptr<Manipulator> robot;
    const char* frame;
    double lo, hi;
    const char* what;
  };
  Case cases[] = {
      {loadYaml(test::sourcePath("models/palletizer.yaml")), "flange", -0.4, 0.4, "palletizer"},
      {loadYaml(test::sourcePath("models/delta.yaml")), "platform", -0.3, 0.7, "delta"},
      // Actuated rods: the leg-length offsets' columns.
      {loadYaml(test::sourcePath("models/stewart.yaml")), "platform", 0.82, 0.90, "stewart"},
      {fourBarWithPayload(), "payload", -0.5, 0.5, "four-bar"},
      {fourBarWithPayload(), "tool", -0.5, 0.5, "four-bar tool"}};
  for (Case& c : cases) {
    std::mt19937_64 rng(78);
    const auto qs = uniformConfigurations(c.robot->model(), rng, c.lo, c.hi, 2);
    const double worst = checkKinematicColumns(*c.robot, c.frame, qs, c.what);
    std::printf("%s: %zu parameters, worst relative error %.2e\n", c.what,
                c.robot->model().component_parameter_names.size(), worst);
  }
}

// A rod's length moves the palletizer's flange only through the loops'
// re-solve; its column is not zero.
TEST(ComponentParameters, RodLengthColumnsAreThere) {
  auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = VectorX::Constant(m.nq, 0.2);
  const Matrix6X& J = frameComponentParameterJacobian(m, d, q, m.frameId("flange"));
  for (const char* rod : {"lower_rod.length", "upper_rod.length"})
    EXPECT_GT(J.col(m.componentParameterId(rod)).norm(), 0.1) << rod;
}

TEST(ComponentParameters, NamesAndErrors) {
  auto robot = fourBarWithPayload();
  const Model& m = robot->model();
  EXPECT_EQ(m.component_parameter_names.at(
                static_cast<size_t>(m.component_parameters[m.componentId("crank")].col)),
            "crank.x");
  EXPECT_EQ(m.componentParameterId("rocker_joint.axis2"),
            m.component_parameters[m.componentId("rocker_joint")].col + 1);
  EXPECT_THROW(m.componentParameterId("crank.w"), ArgumentError);
  EXPECT_THROW(m.massComponentId("tool"), ArgumentError);  // massless: no mass parameters
  Data d(m);
  const VectorX q = VectorX::Zero(m.nq);
  EXPECT_THROW(jointTorqueComponentDerivative(m, d, q, q, q, 99, MassParameter::Mass),
               ArgumentError);
  EXPECT_THROW(jointTorqueComponentDerivative(m, d, q, q, q, m.massComponentId("coupler"),
                                              MassParameter::ComX),
               ArgumentError);
}

TEST(ComponentParameters, AllocateNothing) {
  auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = VectorX::Constant(m.nq, 0.1), v = VectorX::Constant(m.nv, 0.2);
  const int flange = m.frameId("flange"), wrist = m.massComponentId("wrist"),
            rod = m.massComponentId("upper_rod");
  frameComponentParameterJacobian(m, d, q, flange);
  EXPECT_EQ(test::allocationsDuring([&] { frameComponentParameterJacobian(m, d, q, flange); }), 0u);
  EXPECT_EQ(test::allocationsDuring([&] {
              jointTorqueComponentDerivative(m, d, q, v, v, wrist, MassParameter::ComY);
              jointTorqueComponentDerivative(m, d, q, v, v, rod, MassParameter::Mass);
            }),
            0u);
}

}  // namespace component_parameters
}  // namespace
