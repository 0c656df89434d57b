#include "support/test_models.hpp"

#include <Eigen/Eigenvalues>

namespace modyn::test {

std::string sharedPath(const std::string& relative) {
  return std::string(MODYN_SHARED_DIR) + "/" + relative;
}
std::string sourcePath(const std::string& relative) {
  return std::string(MODYN_SOURCE_DIR) + "/" + relative;
}

Transform randomTransform(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond quat(n(rng), n(rng), n(rng), n(rng));
  quat.normalize();
  return Transform(quat.toRotationMatrix(), scale * Vector3(n(rng), n(rng), n(rng)));
}

MassProperties randomMassProperties(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.1, 1.0);
  MassProperties mp;
  mp.mass = 0.5 + 4.0 * u(rng);
  mp.com = Vector3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.4;
  // Principal moments from a random box keep the triangle inequality.
  const double a = u(rng), b = u(rng), c = u(rng);
  const Vector3 d = mp.mass / 12.0 * Vector3(b * b + c * c, a * a + c * c, a * a + b * b);
  const Matrix3 R = randomTransform(rng).R;
  mp.inertia = R * d.asDiagonal() * R.transpose();
  mp.inertia = 0.5 * (mp.inertia + mp.inertia.transpose()).eval();
  return mp;
}

std::unique_ptr<Manipulator> randomTree(std::mt19937_64& rng, const RandomTreeOptions& o) {
  auto robot = std::make_unique<Manipulator>("random_tree");
  Base& base = robot->add<Base>("world_base", randomTransform(rng, 0.2));
  connect(*robot, base);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  // Attachment points: B connectors that can take a child.
  std::vector<Connector*> outs;
  if (o.free_flyer) {
    auto& ff = robot->add<FreeFlyerJoint>("floating");
    connect(base.frame_b, ff.frame_a);
    auto& trunk = robot->add<Link>(randomTransform(rng), randomMassProperties(rng), "trunk");
    connect(ff.frame_b, trunk.frame_a);
    outs.push_back(&trunk.frame_b);
  } else {
    outs.push_back(&base.frame_b);
  }
  for (int k = 0; k < o.joints; ++k) {
    Connector* parent =
        outs[static_cast<size_t>(u(rng) * static_cast<double>(outs.size())) % outs.size()];
    if (o.fixed_offsets && u(rng) < 0.3) {
      auto& fj =
          robot->add<FixedJoint>(randomTransform(rng), std::string("f").append(std::to_string(k)));
      connect(*parent, fj.frame_a);
      parent = &fj.frame_b;
    }
    Vector3 axis = unitAxis(static_cast<Axis>(static_cast<int>(u(rng) * 3.0) % 3));
    if (u(rng) < 0.3) axis = -axis;
    if (o.general_axes && u(rng) < 0.4) axis = Vector3(n(rng), n(rng), n(rng)).normalized();
    const double kind = u(rng);
    const std::string jn = std::string("j").append(std::to_string(k));
    Connector* joint_b = nullptr;
    if (o.spherical && (k == 0 || u(rng) < 0.3)) {
      auto& s = robot->add<SphericalJoint>(jn);
      connect(*parent, s.frame_a);
      joint_b = &s.frame_b;
    } else {
      Joint* j;
      if (kind < 0.6)
        j = &robot->add<RevoluteJoint>(axis, DRIVEN, jn);
      else if (kind < 0.85)
        j = &robot->add<PrismaticJoint>(axis, DRIVEN, jn);
      else
        j = &robot->add<ScrewJoint>(axis, 0.2 * n(rng), DRIVEN, jn);
      connect(*parent, j->frame_a);
      joint_b = &j->frame_b;
    }
    auto& link = robot->add<Link>(randomTransform(rng), randomMassProperties(rng),
                                  std::string("l").append(std::to_string(k)));
    connect(*joint_b, link.frame_a);
    outs.push_back(&link.frame_b);
    if (o.fixed_offsets && u(rng) < 0.3) {
      Connector& port = link.addPort("side", randomTransform(rng));
      outs.push_back(&port);
    }
    if (u(rng) < 0.2) {
      auto& p =
          robot->add<Body>(randomMassProperties(rng), std::string("p").append(std::to_string(k)));
      connect(link.frame_b, p.frame_a);
    }
  }
  robot->init();
  return robot;
}

VectorX randomVector(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return VectorX::NullaryExpr(n, [&] { return u(rng); });
}

double maxAbsDiff(const MatrixX& a, const MatrixX& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return std::numeric_limits<double>::infinity();
  return (a - b).cwiseAbs().maxCoeff();
}

void randomPalletizerFlangeTarget(const Model& m, Data& d, int flange, std::mt19937_64& rng,
                                  VectorX& q, Transform& target) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q.resize(4);
  for (;;) {
    q << 3.14 * u(rng), 0.9 * u(rng), 0.9 * u(rng), 6.28 * u(rng);
    try {
      target = framePlacement(m, d, q, flange);
      return;
    } catch (const ClosureError&) {
      // not an assembled configuration: no target; draw again
    }
  }
}

double totalEnergy(const Model& m, Data& d, ConstVectorRef q, ConstVectorRef v) {
  return kineticEnergy(m, d, q, v) + potentialEnergy(m, d, q);
}

double powerBalanceError(const Model& m, Data& d, const VectorX& q, const VectorX& v,
                         const VectorX& a, const VectorX& tau, double h) {
  const auto energy = [&](double s) {
    const VectorX qs = q + v * s + 0.5 * a * s * s, vs = v + a * s;
    return totalEnergy(m, d, qs, vs);
  };
  const double dE = (energy(h) - energy(-h)) / (2 * h);
  return std::abs(tau.dot(v) - dE) / (1 + std::abs(dE));
}

}  // namespace modyn::test
