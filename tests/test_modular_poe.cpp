// Local POE kinematics: against the generated model's forwardKinematics and
// frameJacobian on the examples and on random assemblies of random modules,
// against finite differences, allocation-free; POE <-> D-H round trips on
// random serial robots.
#include <gtest/gtest.h>

#include "modyn/math/lie.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modular/poe.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/random_assembly.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using namespace modyn::modular;

namespace {

const double kPi = 3.14159265358979323846;

// prefix + k, appended (GCC 12 warns falsely about "L" + std::to_string(k)).
std::string named(const char* prefix, int k) {
  return std::string(prefix).append(std::to_string(k));
}

// POE link poses and Jacobians against the model's frames "<link>_mount".
void expectPoeMatchesModel(const Catalogue& cat, const AssemblySpec& spec, std::mt19937_64& rng) {
  const KinematicGraph g = buildKinematicGraph(cat, spec);
  const PoeModel poe = poeFromAssembly(cat, spec, g);
  auto robot = buildManipulator(planComponents(cat, spec, g));
  const Model& m = robot->model();
  ASSERT_EQ(poe.size(), m.nv);
  for (int i = 0; i < poe.size(); ++i)
    EXPECT_EQ(poe.joints[static_cast<size_t>(i)].name,
              m.jointNamesInOrder()[static_cast<size_t>(i)]);
  Data d(m);
  PoeData pd(poe);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = 2.0 * test::randomVector(rng, m.nq);
    forwardKinematics(m, d, q);
    poeForwardKinematics(poe, pd, q);
    for (int i = 0; i < poe.size(); ++i) {
      const PoeJoint& j = poe.joints[static_cast<size_t>(i)];
      const int f = m.frameId(j.link_frame);
      EXPECT_TRUE(pd.oMi[static_cast<size_t>(i)].isApprox(updateFramePlacement(m, d, f), 1e-12))
          << j.link_frame;
      const Transform offset = test::randomTransform(rng);  // any frame fixed to the link
      const Matrix6X Jp = poeJacobian(poe, pd, i, offset);
      Model copy = m;  // a frame at the same offset on the model's side
      copy.frames.push_back(Frame{"probe", copy.frames[static_cast<size_t>(f)].body,
                                  copy.frames[static_cast<size_t>(f)].placement * offset,
                                  FrameKind::Other});
      Data dc(copy);
      forwardKinematics(copy, dc, q);
      EXPECT_LT(test::maxAbsDiff(Jp, frameJacobian(copy, dc, copy.frameId("probe"))), 1e-12)
          << j.link_frame;
    }
  }
}

}  // namespace

TEST(ModularPoe, ExamplesMatchTheModel) {
  std::mt19937_64 rng(17);
  for (const auto& [c, a] : {std::pair{"modules_catalog.yaml", "modular_6dof_assembly.yaml"},
                             std::pair{"two_branch_catalog.yaml", "two_branch_aim_assembly.yaml"}})
    expectPoeMatchesModel(loadCatalogue(test::sourcePath(std::string("models/") + c)),
                          loadAssembly(test::sourcePath(std::string("models/") + a)), rng);
}

TEST(ModularPoe, RandomAssembliesMatchTheModel) {
  std::mt19937_64 rng(19);
  for (int k = 0; k < 30; ++k) {
    const test::RandomAssembly r = test::randomAssembly(rng, 1 + k % 9);
    expectPoeMatchesModel(r.catalogue, r.spec, rng);
  }
}

TEST(ModularPoe, SixDofParametersByHand) {
  // j2 sits on the cube's +y face: its axis is the world y axis through
  // (0, 0.10, 0.17); seen from the upper arm's frame (at (0, 0.15, 0.17),
  // turned by Rx(-pi/2)) that is its z axis through (0, 0, -0.05).
  const Catalogue cat = loadCatalogue(test::sourcePath("models/modules_catalog.yaml"));
  const AssemblySpec spec = loadAssembly(test::sourcePath("models/modular_6dof_assembly.yaml"));
  const PoeModel poe = poeFromAssembly(cat, spec, buildKinematicGraph(cat, spec));
  const PoeJoint& j2 = poe.joints[1];
  EXPECT_EQ(j2.parent, 0);
  EXPECT_LT((j2.twist.w - Vector3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((j2.twist.v - Vector3(0, 0, -0.05).cross(Vector3::UnitZ())).norm(), 1e-15);
  Matrix3 A;
  A << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_TRUE(
      j2.T0.isApprox(Transform(A, Vector3(0, 0.15, 0)), 1e-15));  // upper arm in the cube's frame
  EXPECT_TRUE(
      poe.joints[0].T0.isApprox(Transform::Translation({0, 0, 0.17}), 1e-15));  // cube on the plate
}

TEST(ModularPoe, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(23);
  const test::RandomAssembly r = test::randomAssembly(rng, 8);
  const PoeModel poe =
      poeFromAssembly(r.catalogue, r.spec, buildKinematicGraph(r.catalogue, r.spec));
  PoeData pd(poe), pp(poe);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = test::randomVector(rng, poe.size());
    poeForwardKinematics(poe, pd, q);
    for (int i = 0; i < poe.size(); ++i) {
      const Matrix6X J = poeJacobian(poe, pd, i);
      for (int k = 0; k < poe.size(); ++k) {
        VectorX qp = q, qm = q;
        qp[k] += h;
        qm[k] -= h;
        poeForwardKinematics(poe, pp, qp);
        const Transform Tp = pp.oMi[static_cast<size_t>(i)];
        poeForwardKinematics(poe, pp, qm);
        const Transform Tm = pp.oMi[static_cast<size_t>(i)];
        const Vector3 v = (Tp.p - Tm.p) / (2 * h);
        const Vector3 w =
            logSO3(Tp.R * Tm.R.transpose()) / (2 * h);  // world-aligned angular velocity
        EXPECT_LT((J.col(k).head<3>() - v).norm(), 1e-8);
        EXPECT_LT((J.col(k).tail<3>() - w).norm(), 1e-8);
      }
    }
  }
}

TEST(ModularPoe, KinematicsAllocateNothing) {
  std::mt19937_64 rng(29);
  const test::RandomAssembly r = test::randomAssembly(rng, 9);
  const PoeModel poe =
      poeFromAssembly(r.catalogue, r.spec, buildKinematicGraph(r.catalogue, r.spec));
  PoeData pd(poe);
  const VectorX q = test::randomVector(rng, poe.size());
  poeForwardKinematics(poe, pd, q);
  const size_t n = test::allocationsDuring([&] {
    for (int k = 0; k < 10; ++k) {
      poeForwardKinematics(poe, pd, q);
      poeJacobian(poe, pd, poe.size() - 1, Transform::Translation({0.1, 0, 0}));
    }
  });
  EXPECT_EQ(n, 0u);
}

namespace {

// A random serial POE chain of revolute and prismatic joints with general axes.
PoeModel randomPoeChain(std::mt19937_64& rng, int n) {
  PoeModel poe;
  poe.base = test::randomTransform(rng);
  for (int i = 0; i < n; ++i) {
    PoeJoint j;
    j.name = named("q", i);
    j.parent = i - 1;
    j.prismatic = std::uniform_int_distribution<int>(0, 3)(rng) == 0;
    j.T0 = test::randomTransform(rng);
    const Vector3 axis = test::randomTransform(rng).R.col(2);
    const Vector3 point = test::randomTransform(rng).p;
    j.twist = j.prismatic ? Motion(axis, Vector3::Zero()) : Motion(point.cross(axis), axis);
    poe.joints.push_back(j);
  }
  return poe;
}

DhChain randomDh(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> angle(-kPi + 0.01, kPi - 0.01), len(0.05, 0.5),
      off(-0.4, 0.4), twist(0.2, 2.9), sign(-1.0, 1.0);
  DhChain dh;
  dh.base = test::randomTransform(rng);
  dh.tool = test::randomTransform(rng);
  for (int k = 0; k < n; ++k) {
    DhJoint j;
    j.prismatic = std::uniform_int_distribution<int>(0, 3)(rng) == 0;
    j.theta = angle(rng);
    j.d = off(rng);
    j.a = len(rng);
    j.alpha = twist(rng) * (sign(rng) < 0 ? -1.0 : 1.0);  // no parallel axes: unique parameters
    if (k == n - 1)
      j.theta = j.d = j.a = j.alpha = 0.0;  // the last frame is frame n-1 turned by the joint
    dh.joints.push_back(j);
  }
  return dh;
}

// World-aligned pose and Jacobian of the tool of a serial POE chain.
void poeTool(const PoeModel& poe, const Transform& tool, const VectorX& q, Transform& T,
             Matrix6X& J) {
  PoeData d(poe);
  poeForwardKinematics(poe, d, q);
  T = d.oMi.back() * tool;
  J = poeJacobian(poe, d, poe.size() - 1, tool);
}

}  // namespace

TEST(ModularPoeDh, PoeToDhGivesTheSameKinematics) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 7;
    const PoeModel poe = randomPoeChain(rng, n);
    const Transform tool = test::randomTransform(rng);
    const DhChain dh = dhFromPoe(poe, tool);
    ASSERT_EQ(dh.size(), n);
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(dh.joints[static_cast<size_t>(i)].prismatic,
                poe.joints[static_cast<size_t>(i)].prismatic);
    // ... and back: the POE chain of those D-H parameters, with their tool.
    const PoeModel again = poeFromDh(dh);
    for (int k = 0; k < 5; ++k) {
      const VectorX q = 2.0 * test::randomVector(rng, n);
      Transform T, T2;
      Matrix6X J, J2, Jdh(6, n);
      poeTool(poe, tool, q, T, J);
      Transform Tdh;
      dh.poseAndJacobian(q.data(), Tdh, Jdh);
      EXPECT_TRUE(T.isApprox(Tdh, 1e-12));
      EXPECT_LT(test::maxAbsDiff(J, Jdh), 1e-12);
      poeTool(again, dh.tool, q, T2, J2);
      EXPECT_TRUE(T.isApprox(T2, 1e-12));
      EXPECT_LT(test::maxAbsDiff(J, J2), 1e-12);
    }
  }
}

// D-H -> POE -> D-H gives the parameters back, except theta_1 and d_1 which
// depend on the choice of frame 0 (dhFromModel takes world x projected on
// the first axis and the first joint's origin; the base absorbs them).
TEST(ModularPoeDh, DhToPoeToDhRoundTrips) {
  std::mt19937_64 rng(37);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 6;
    const DhChain dh = randomDh(rng, n);
    const PoeModel poe = poeFromDh(dh);
    const DhChain back = dhFromPoe(poe, dh.tool);
    ASSERT_EQ(back.size(), n);
    for (int k = 0; k < n; ++k) {
      const DhJoint &a = dh.joints[static_cast<size_t>(k)],
                    &b = back.joints[static_cast<size_t>(k)];
      EXPECT_EQ(a.prismatic, b.prismatic);
      EXPECT_NEAR(a.a, b.a, 1e-12) << "joint " << k;
      EXPECT_NEAR(a.alpha, b.alpha, 1e-12) << "joint " << k;
      if (k > 0) {
        EXPECT_NEAR(a.theta, b.theta, 1e-12) << "joint " << k;
        EXPECT_NEAR(a.d, b.d, 1e-12) << "joint " << k;
      }
    }
    for (int k = 0; k < 5; ++k) {
      const VectorX q = 2.0 * test::randomVector(rng, n);
      EXPECT_TRUE(dh.pose(q.data()).isApprox(back.pose(q.data()), 1e-12));
    }
  }
}

TEST(ModularPoeDh, Errors) {
  std::mt19937_64 rng(41);
  PoeModel tree = randomPoeChain(rng, 3);
  tree.joints[2].parent = 0;
  EXPECT_THROW(dhFromPoe(tree), ArgumentError);
  EXPECT_THROW(dhFromPoe(PoeModel{}), ArgumentError);
  PoeModel bad = randomPoeChain(rng, 2);
  bad.joints[0].prismatic = false;
  bad.joints[0].twist = Motion(Vector3(1, 0, 0), Vector3(2, 0, 0));  // not a unit rotation
  EXPECT_THROW(dhFromPoe(bad), ArgumentError);
  PoeData d(bad);
  EXPECT_THROW(poeForwardKinematics(bad, d, VectorX::Zero(3)), ArgumentError);
  EXPECT_THROW(poeJacobian(bad, d, 2), ArgumentError);
  PoeData other(tree);  // made for a model of 3 joints
  EXPECT_THROW(poeForwardKinematics(bad, other, VectorX::Zero(2)), ArgumentError);
  EXPECT_THROW(poeJacobian(bad, other, 1), ArgumentError);
  PoeModel loop = randomPoeChain(rng, 3);
  loop.joints[1].parent = 2;  // a parent after its child (here: a cycle 1 -> 2 -> 1)
  loop.joints[2].parent = 1;
  PoeData dl(loop);
  try {
    poeForwardKinematics(loop, dl, VectorX::Zero(3));
    ADD_FAILURE() << "no error";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(std::string(e.what()),
              "poeForwardKinematics: joint 'q1' has parent 2, not an earlier joint; list every "
              "parent before its children");
  }
  EXPECT_THROW(poeJacobian(loop, dl, 2), ArgumentError);
}

// The D-H parameters of the 6-DOF arm from its POE parameters are those the
// model gives (dhFromModel reads the same axes; only d_1 depends on where on
// the first axis frame 0 is put), and give the model's tool pose.
TEST(ModularPoeDh, SixDofArmAgreesWithTheModel) {
  const Catalogue cat = loadCatalogue(test::sourcePath("models/modules_catalog.yaml"));
  const AssemblySpec spec = loadAssembly(test::sourcePath("models/modular_6dof_assembly.yaml"));
  const KinematicGraph g = buildKinematicGraph(cat, spec);
  auto robot = buildManipulator(planComponents(cat, spec, g));
  const Model& m = robot->model();
  const PoeModel poe = poeFromAssembly(cat, spec, g);
  const DhChain a = dhFromPoe(poe, cat.findLink("GRIPPER")->tool);
  const DhChain b = dhFromModel(m, m.frameId("gripper"));
  ASSERT_EQ(a.size(), 6);
  ASSERT_EQ(b.size(), 6);
  for (int k = 0; k < 6; ++k) {
    const DhJoint &x = a.joints[static_cast<size_t>(k)], &y = b.joints[static_cast<size_t>(k)];
    EXPECT_NEAR(x.theta, y.theta, 1e-12) << k;
    EXPECT_NEAR(x.a, y.a, 1e-12) << k;
    EXPECT_NEAR(x.alpha, y.alpha, 1e-12) << k;
    if (k > 0) {
      EXPECT_NEAR(x.d, y.d, 1e-12) << k;
    }
  }
  std::mt19937_64 rng(61);
  Data d(m);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = 2.0 * test::randomVector(rng, 6);
    const Transform& T = framePlacement(m, d, q, m.frameId("gripper"));
    EXPECT_TRUE(a.pose(q.data()).isApprox(T, 1e-12));
    EXPECT_TRUE(b.pose(q.data()).isApprox(T, 1e-12));
  }
}
