// The symbolic tree algorithms of the code generator (symbolic_dynamics.hpp).
#include "codegen/symbolic_dynamics.hpp"

#include <cmath>
#include <utility>

namespace modyn::codegen {

namespace {

// Rotation of angle q about the unit axis a: c I + s [a] + (1 - c) a a^T.
// An axis along a coordinate axis gets the exact pattern (no 1 - c terms).
SMat3 axisRotation(const Vector3& a, const Sym& q) {
  const Sym c = cos(q), s = sin(q);
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(a[k]) - 1.0) > 0.0) continue;
    const Sym sk = a[k] * s;  // the axis' sign turns the sine
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    SMat3 R = SMat3::identity();
    R(i, i) = c;
    R(j, j) = c;
    R(i, j) = -sk;
    R(j, i) = sk;
    return R;
  }
  const Sym omc = Sym(1.0) - c;
  SMat3 R;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) R(r, k) = (a[r] * a[k]) * omc + (r == k ? c : Sym(0.0));
  R(0, 1) += -a[2] * s;
  R(0, 2) += a[1] * s;
  R(1, 0) += a[2] * s;
  R(1, 2) += -a[0] * s;
  R(2, 0) += -a[1] * s;
  R(2, 1) += a[0] * s;
  return R;
}

// The rotation of the quaternion (x, y, z, w), as Eigen's toRotationMatrix
// (which the library uses: it assumes a unit quaternion and does not scale).
SMat3 quaternionRotation(const Sym& x, const Sym& y, const Sym& z, const Sym& w) {
  const Sym tx = Sym(2.0) * x, ty = Sym(2.0) * y, tz = Sym(2.0) * z;
  const Sym twx = tx * w, twy = ty * w, twz = tz * w;
  const Sym txx = tx * x, txy = ty * x, txz = tz * x;
  const Sym tyy = ty * y, tyz = tz * y, tzz = tz * z;
  SMat3 R;
  R(0, 0) = Sym(1.0) - (tyy + tzz);
  R(0, 1) = txy - twz;
  R(0, 2) = txz + twy;
  R(1, 0) = txy + twz;
  R(1, 1) = Sym(1.0) - (txx + tzz);
  R(1, 2) = tyz - twx;
  R(2, 0) = txz - twy;
  R(2, 1) = tyz + twx;
  R(2, 2) = Sym(1.0) - (txx + tyy);
  return R;
}

// S * x of the joint into body i, x its nv_joint rates (body axes).
SMotion jointMotion(const Model& m, int i, const Sym* x) {
  const SVec3 a = SVec3::from(m.axis[i]);
  SMotion out;
  switch (family(m.joint_type[i])) {
    case JointFamily::None:
      break;
    case JointFamily::Revolute:
      out.w = x[0] * a;
      break;
    case JointFamily::Prismatic:
      out.v = x[0] * a;
      break;
    case JointFamily::Screw:
      out.v = (Sym(m.pitch[i]) * x[0]) * a;
      out.w = x[0] * a;
      break;
    case JointFamily::Free:
      for (int k = 0; k < 3; ++k) {
        out.v[k] = x[k];
        out.w[k] = x[3 + k];
      }
      break;
    case JointFamily::Spherical:
      for (int k = 0; k < 3; ++k) out.w[k] = x[k];
      break;
  }
  return out;
}

// S^T f of the joint into body i, written into tau[0 .. nv_joint).
void projectForce(const Model& m, int i, const SForce& f, Sym* tau) {
  const SVec3 a = SVec3::from(m.axis[i]);
  switch (family(m.joint_type[i])) {
    case JointFamily::None:
      return;
    case JointFamily::Revolute:
      tau[0] = dot(a, f.n);
      return;
    case JointFamily::Prismatic:
      tau[0] = dot(a, f.f);
      return;
    case JointFamily::Screw:
      tau[0] = Sym(m.pitch[i]) * dot(a, f.f) + dot(a, f.n);
      return;
    case JointFamily::Free:
      for (int k = 0; k < 3; ++k) {
        tau[k] = f.f[k];
        tau[3 + k] = f.n[k];
      }
      return;
    case JointFamily::Spherical:
      for (int k = 0; k < 3; ++k) tau[k] = f.n[k];
      return;
  }
}

// Column k of S of the joint into body i.
SMotion subspaceColumn(const Model& m, int i, int k) {
  std::vector<Sym> unit(static_cast<std::size_t>(m.nv_joint[i]), Sym(0.0));
  unit[static_cast<std::size_t>(k)] = Sym(1.0);
  return jointMotion(m, i, unit.data());
}

SInertia bodyInertia(const Model& m, int i) {
  const Inertia& I = m.inertia[i];
  return SInertia::from(I.mass, I.com, I.I_origin());
}

std::vector<STransform> worldPoses(const Model& m, const std::vector<STransform>& X) {
  std::vector<STransform> world(X.size());
  for (int i = 1; i < m.nbodies; ++i)
    world[static_cast<std::size_t>(i)] =
        world[static_cast<std::size_t>(m.parent[i])] * X[static_cast<std::size_t>(i)];
  return world;
}

}  // namespace

SInertia transformed(const STransform& X, const SInertia& I) {
  SInertia out;
  out.m = I.m;
  const SVec3 Rh = X.R * I.h;
  out.h = Rh + I.m * X.p;
  // R I R^T, upper triangle mirrored (the two halves would be different sums).
  SMat3 RI = X.R * I.I;
  SMat3 RIRt;
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c) {
      RIRt(r, c) = RI(r, 0) * X.R(c, 0) + RI(r, 1) * X.R(c, 1) + RI(r, 2) * X.R(c, 2);
      RIRt(c, r) = RIRt(r, c);
    }
  // + m (|p|^2 1 - p p^T) + 2 (p . Rh) 1 - Rh p^T - p Rh^T
  const Sym pp = dot(X.p, X.p), pRh = dot(X.p, Rh);
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c) {
      Sym e = RIRt(r, c) - I.m * (X.p[r] * X.p[c]) - (Rh[r] * X.p[c] + X.p[r] * Rh[c]);
      if (r == c) e += I.m * pp + Sym(2.0) * pRh;
      out.I(r, c) = e;
      out.I(c, r) = e;
    }
  return out;
}

std::vector<Sym> treeCoordinates(const Model& model, const std::vector<Sym>& q) {
  std::vector<Sym> t(static_cast<std::size_t>(model.nq_tree));
  for (int k = 0; k < model.nq; ++k)
    t[static_cast<std::size_t>(k)] = q[static_cast<std::size_t>(k)];
  for (const JointCoupling& c : model.couplings)
    t[static_cast<std::size_t>(c.q)] =
        Sym(c.ratio) * q[static_cast<std::size_t>(c.q_master)] + Sym(c.offset);
  return t;
}

std::vector<Sym> treeRates(const Model& model, const std::vector<Sym>& v) {
  std::vector<Sym> t(static_cast<std::size_t>(model.nv_tree));
  for (int k = 0; k < model.nv; ++k)
    t[static_cast<std::size_t>(k)] = v[static_cast<std::size_t>(k)];
  for (const JointCoupling& c : model.couplings)
    t[static_cast<std::size_t>(c.v)] = Sym(c.ratio) * v[static_cast<std::size_t>(c.v_master)];
  return t;
}

std::vector<STransform> jointPlacements(const Model& model, const std::vector<Sym>& q_tree) {
  std::vector<STransform> X(static_cast<std::size_t>(model.nbodies));
  for (int i = 1; i < model.nbodies; ++i) {
    const STransform P = STransform::from(model.placement[i]);
    const Sym* q = q_tree.data() + model.idx_q[i];
    STransform J;  // X_J(q)
    switch (model.joint_type[i]) {
      case JointType::RevoluteX:
      case JointType::RevoluteY:
      case JointType::RevoluteZ:
      case JointType::Revolute:
        J.R = axisRotation(model.axis[i], q[0]);
        break;
      case JointType::PrismaticX:
      case JointType::PrismaticY:
      case JointType::PrismaticZ:
      case JointType::Prismatic:
        J.p = q[0] * SVec3::from(model.axis[i]);
        break;
      case JointType::Screw:
        J.R = axisRotation(model.axis[i], q[0]);
        J.p = (Sym(model.pitch[i]) * q[0]) * SVec3::from(model.axis[i]);
        break;
      case JointType::FreeFlyer:
        J.R = quaternionRotation(q[3], q[4], q[5], q[6]);
        J.p = SVec3{{q[0], q[1], q[2]}};
        break;
      case JointType::Spherical:
        J.R = quaternionRotation(q[0], q[1], q[2], q[3]);
        break;
      case JointType::Root:
        break;
    }
    X[static_cast<std::size_t>(i)] = P * J;
  }
  return X;
}

std::vector<STransform> framePoses(const Model& model, const std::vector<STransform>& X) {
  const std::vector<STransform> world = worldPoses(model, X);
  std::vector<STransform> out;
  out.reserve(model.frames.size());
  for (const Frame& f : model.frames)
    out.push_back(world[static_cast<std::size_t>(f.body)] * STransform::from(f.placement));
  return out;
}

std::vector<Sym> frameJacobian(const Model& model, const std::vector<STransform>& X, int frame) {
  const std::vector<STransform> world = worldPoses(model, X);
  const Frame& f = model.frames[static_cast<std::size_t>(frame)];
  const STransform T = world[static_cast<std::size_t>(f.body)] * STransform::from(f.placement);
  const int nt = model.nv_tree;
  std::vector<Sym> Jt(static_cast<std::size_t>(6 * nt));
  for (int j = f.body; j > 0; j = model.parent[j]) {
    const STransform& W = world[static_cast<std::size_t>(j)];
    for (int k = 0; k < model.nv_joint[j]; ++k) {
      // Column: the joint's unit motion, world axes, moved to the frame's origin.
      const SMotion s = subspaceColumn(model, j, k);
      const SVec3 w = W.R * s.w;
      const SVec3 v = W.R * s.v + cross(w, T.p - W.p);
      const int c = model.idx_v[j] + k;
      for (int r = 0; r < 3; ++r) {
        Jt[flatIndex(r, nt, c)] = v[r];
        Jt[flatIndex(3 + r, nt, c)] = w[r];
      }
    }
  }
  return Jt;
}

std::vector<Sym> rneaTau(const Model& model, const std::vector<STransform>& X,
                         const std::vector<Sym>& q_tree, const std::vector<Sym>& v_tree,
                         const std::vector<Sym>& a_tree) {
  const auto n = static_cast<std::size_t>(model.nbodies);
  std::vector<SMotion> v(n), a(n);
  std::vector<SForce> f(n);
  a[0].v = -SVec3::from(model.gravity);
  for (int i = 1; i < model.nbodies; ++i) {
    const auto u = static_cast<std::size_t>(i), p = static_cast<std::size_t>(model.parent[i]);
    const int iv = model.idx_v[i];
    const SMotion vj = jointMotion(model, i, v_tree.data() + iv);
    v[u] = actInv(X[u], v[p]) + vj;
    a[u] = actInv(X[u], a[p]) + jointMotion(model, i, a_tree.data() + iv) + cross(v[u], vj);
    const SInertia I = bodyInertia(model, i);
    f[u] = I * a[u] + crossForce(v[u], I * v[u]);
  }
  // A rod's middle mass (2/3 of it; a sixth is in each end body's inertia)
  // moves with the mean of its ends: half its inertial force on each end body
  // (src/closure/loop_closure.cpp, addRodMiddleForces).
  if (model.hasMassiveRods()) {
    const std::vector<STransform> world = worldPoses(model, X);
    for (const LoopClosure& l : model.loops) {
      if (l.mass <= 0.0) continue;
      const auto acc = [&](int body, const Vector3& point) {
        const auto b = static_cast<std::size_t>(body);
        const SVec3 r = SVec3::from(point);
        const SVec3 c = a[b].v + cross(a[b].w, r) + cross(v[b].w, v[b].v + cross(v[b].w, r));
        return world[b].R * c;
      };
      const SVec3 half =
          Sym(2.0 * l.mass / 3.0 * 0.25) * (acc(l.body_a, l.point_a) + acc(l.body_b, l.point_b));
      for (int side = 0; side < 2; ++side) {
        const auto b = static_cast<std::size_t>(side == 0 ? l.body_a : l.body_b);
        const SVec3 r = SVec3::from(side == 0 ? l.point_a : l.point_b);
        const SVec3 fb = transposeTimes(world[b].R, half);
        f[b] = f[b] + SForce{fb, cross(r, fb)};
      }
    }
  }
  std::vector<Sym> tau(static_cast<std::size_t>(model.nv_tree));
  for (int i = model.nbodies - 1; i > 0; --i) {
    const auto u = static_cast<std::size_t>(i);
    const int iv = model.idx_v[i];
    projectForce(model, i, f[u], tau.data() + iv);
    if (isScalar(model.joint_type[i])) {
      const Sym qd = v_tree[static_cast<std::size_t>(iv)];
      const Sym q = q_tree[static_cast<std::size_t>(model.idx_q[i])];
      // + armature a + damping v + Coulomb sign(v) + stiffness (q - rest):
      // minus the joint's element force (src/algorithms/force_elements.hpp).
      tau[static_cast<std::size_t>(iv)] +=
          Sym(model.armature[i]) * a_tree[static_cast<std::size_t>(iv)] +
          Sym(model.damping[i]) * qd +
          (model.coulomb[i] != 0.0 ? Sym(model.coulomb[i]) * sign(qd) : Sym(0.0)) +
          Sym(model.stiffness[i]) * (q - Sym(model.rest[i]));
    }
    if (model.parent[i] > 0) {
      const auto p = static_cast<std::size_t>(model.parent[i]);
      f[p] = f[p] + act(X[u], f[u]);
    }
  }
  return tau;
}

std::vector<Sym> crbaMatrix(const Model& model, const std::vector<STransform>& X) {
  const int nt = model.nv_tree;
  std::vector<Sym> Mt(static_cast<std::size_t>(nt * nt));
  auto at = [&](int r, int c) -> Sym& { return Mt[flatIndex(r, nt, c)]; };
  std::vector<SInertia> Ic(static_cast<std::size_t>(model.nbodies));
  for (int i = 1; i < model.nbodies; ++i) Ic[static_cast<std::size_t>(i)] = bodyInertia(model, i);
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idx_v[i];
    for (int k = 0; k < model.nv_joint[i]; ++k) {
      // F: the force that accelerates subtree i with unit rate of coordinate k.
      SForce F = Ic[static_cast<std::size_t>(i)] * subspaceColumn(model, i, k);
      std::vector<Sym> col(static_cast<std::size_t>(model.nv_joint[i]));
      projectForce(model, i, F, col.data());
      for (int r = 0; r < model.nv_joint[i]; ++r)
        at(iv + r, iv + k) = col[static_cast<std::size_t>(r)];
      for (int j = i; model.parent[j] > 0; j = model.parent[j]) {
        F = act(X[static_cast<std::size_t>(j)], F);
        const int p = model.parent[j];
        std::vector<Sym> part(static_cast<std::size_t>(model.nv_joint[p]));
        projectForce(model, p, F, part.data());
        for (int r = 0; r < model.nv_joint[p]; ++r) {
          at(model.idx_v[p] + r, iv + k) = part[static_cast<std::size_t>(r)];
          at(iv + k, model.idx_v[p] + r) = part[static_cast<std::size_t>(r)];
        }
      }
    }
    if (model.parent[i] > 0) {
      const auto p = static_cast<std::size_t>(model.parent[i]);
      Ic[p] = Ic[p] + transformed(X[static_cast<std::size_t>(i)], Ic[static_cast<std::size_t>(i)]);
    }
  }
  // Rod middles: (2/3 m) Jrod^T Jrod, Jrod the mean of the ends' point Jacobians.
  if (model.hasMassiveRods()) {
    const std::vector<STransform> world = worldPoses(model, X);
    for (const LoopClosure& l : model.loops) {
      if (l.mass <= 0.0) continue;
      std::vector<SVec3> J(static_cast<std::size_t>(nt));
      for (int side = 0; side < 2; ++side) {
        const int body = side == 0 ? l.body_a : l.body_b;
        const STransform& W = world[static_cast<std::size_t>(body)];
        const SVec3 p = W.R * SVec3::from(side == 0 ? l.point_a : l.point_b) + W.p;
        for (int j = body; j > 0; j = model.parent[j]) {
          const STransform& Tj = world[static_cast<std::size_t>(j)];
          for (int k = 0; k < model.nv_joint[j]; ++k) {
            const SMotion S = subspaceColumn(model, j, k);
            const SVec3 col = Tj.R * S.v + cross(Tj.R * S.w, p - Tj.p);
            SVec3& Jc = J[static_cast<std::size_t>(model.idx_v[j]) + static_cast<std::size_t>(k)];
            Jc = Jc + Sym(0.5) * col;
          }
        }
      }
      const Sym w(2.0 * l.mass / 3.0);
      for (int r = 0; r < nt; ++r)
        for (int c = r; c < nt; ++c) {
          const Sym e = w * dot(J[static_cast<std::size_t>(r)], J[static_cast<std::size_t>(c)]);
          at(r, c) += e;
          if (c != r) at(c, r) += e;
        }
    }
  }
  for (int i = 1; i < model.nbodies; ++i)
    if (isScalar(model.joint_type[i])) at(model.idx_v[i], model.idx_v[i]) += Sym(model.armature[i]);
  return Mt;
}

std::vector<Sym> couplingMap(const Model& model) {
  const int nt = model.nv_tree, n = model.nv;
  std::vector<Sym> G(static_cast<std::size_t>(nt * n));
  for (int k = 0; k < n; ++k) G[flatIndex(k, n, k)] = Sym(1.0);
  for (const JointCoupling& c : model.couplings) G[flatIndex(c.v, n, c.v_master)] = Sym(c.ratio);
  return G;
}

std::vector<Sym> foldVector(const std::vector<Sym>& G, const std::vector<Sym>& tree, int n) {
  const int nt = static_cast<int>(tree.size());
  std::vector<Sym> out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < nt; ++i)
      out[static_cast<std::size_t>(k)] += G[flatIndex(i, n, k)] * tree[static_cast<std::size_t>(i)];
  return out;
}

std::vector<Sym> foldColumns(const std::vector<Sym>& G, const std::vector<Sym>& tree, int rows,
                             int n) {
  const int nt = static_cast<int>(tree.size()) / rows;
  std::vector<Sym> out(static_cast<std::size_t>(rows * n));
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < nt; ++i)
        out[flatIndex(r, n, k)] += tree[flatIndex(r, nt, i)] * G[flatIndex(i, n, k)];
  return out;
}

std::vector<Sym> foldMatrix(const std::vector<Sym>& G, const std::vector<Sym>& tree, int n) {
  const int nt = static_cast<int>(G.size()) / n;
  const std::vector<Sym> TG = foldColumns(G, tree, nt, n);  // M_tree G (nt x n)
  std::vector<Sym> M(static_cast<std::size_t>(n * n));
  for (int r = 0; r < n; ++r)
    for (int c = r; c < n; ++c) {
      Sym e;
      for (int i = 0; i < nt; ++i) e += G[flatIndex(i, n, r)] * TG[flatIndex(i, n, c)];
      M[flatIndex(r, n, c)] = e;
      M[flatIndex(c, n, r)] = e;
    }
  return M;
}

std::vector<Sym> closedTreeCoordinates(const Model& model, const std::vector<Sym>& q) {
  std::vector<Sym> qt = treeCoordinates(model, q);
  for (const ClosureGroup& group : model.closure_groups) {
    const LoopClosure& l = model.loops[static_cast<std::size_t>(group.first_loop)];
    // The poses from what is solved so far (the rest is not read: its nodes
    // are dead and not written out).
    const std::vector<STransform> X = jointPlacements(model, qt);
    const std::vector<STransform> world = worldPoses(model, X);
    const int j = l.joint;
    const bool joint_on_a = l.joint_side > 0;
    const int near_body = joint_on_a ? l.body_a : l.body_b;
    const int far_body = joint_on_a ? l.body_b : l.body_a;
    // As src/closure/loop_closure.cpp: x the near end in the joint's body, u
    // the far end in the joint's frame.
    SVec3 x = SVec3::from(joint_on_a ? l.point_a : l.point_b);
    for (int b = near_body; b != j; b = model.parent[b]) {
      const STransform& T = X[static_cast<std::size_t>(b)];
      x = T.R * x + T.p;
    }
    const STransform F =
        world[static_cast<std::size_t>(model.parent[j])] * STransform::from(model.placement[j]);
    const STransform& W = world[static_cast<std::size_t>(far_body)];
    const SVec3 far = W.R * SVec3::from(joint_on_a ? l.point_b : l.point_a) + W.p;
    const SVec3 u = transposeTimes(F.R, far - F.p);
    const SVec3 a = SVec3::from(model.axis[j]);
    const Sym L2(l.length * l.length);
    Sym root;
    if (isPrismatic(model.joint_type[j])) {
      const SVec3 w = x - u;
      const Sym b = dot(a, w);
      const Sym r = sqrt(b * b - dot(w, w) + L2);
      root = l.branch > 0 ? -b + r : -b - r;
    } else {
      const Sym ax = dot(a, x), au = dot(a, u);
      const Sym P = Sym(-2.0) * (dot(u, x) - ax * au);
      const Sym Q = Sym(-2.0) * dot(u, cross(a, x));
      const Sym K = dot(x, x) + dot(u, u) - Sym(2.0) * ax * au - L2;
      const Sym theta = atan2(Q, P), s = acos(-K / sqrt(P * P + Q * Q));
      root = l.branch > 0 ? theta + s : theta - s;
    }
    qt[static_cast<std::size_t>(model.idx_q[j])] = root;
  }
  return qt;
}

std::vector<Sym> choleskySolve(const std::vector<Sym>& M, const std::vector<Sym>& b, int n) {
  // M = L L^T, L lower triangular; then L y = b, L^T x = y.
  std::vector<Sym> L(static_cast<std::size_t>(n * n));
  auto l = [&](int r, int c) -> Sym& { return L[flatIndex(r, n, c)]; };
  std::vector<Sym> inv_diag(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    Sym d = M[flatIndex(j, n, j)];
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    l(j, j) = sqrt(d);
    inv_diag[static_cast<std::size_t>(j)] = Sym(1.0) / l(j, j);
    for (int r = j + 1; r < n; ++r) {
      Sym s = M[flatIndex(r, n, j)];
      for (int k = 0; k < j; ++k) s -= l(r, k) * l(j, k);
      l(r, j) = s * inv_diag[static_cast<std::size_t>(j)];
    }
  }
  std::vector<Sym> y(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    Sym s = b[static_cast<std::size_t>(r)];
    for (int k = 0; k < r; ++k) s -= l(r, k) * y[static_cast<std::size_t>(k)];
    y[static_cast<std::size_t>(r)] = s * inv_diag[static_cast<std::size_t>(r)];
  }
  std::vector<Sym> x(static_cast<std::size_t>(n));
  for (int r = n - 1; r >= 0; --r) {
    Sym s = y[static_cast<std::size_t>(r)];
    for (int k = r + 1; k < n; ++k) s -= l(k, r) * x[static_cast<std::size_t>(k)];
    x[static_cast<std::size_t>(r)] = s * inv_diag[static_cast<std::size_t>(r)];
  }
  return x;
}

}  // namespace modyn::codegen
