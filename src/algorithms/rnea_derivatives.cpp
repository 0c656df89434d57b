// Analytic derivatives of inverse dynamics (Carpentier and Mansard, RSS 2018),
// in world axes about the world origin, where a subtree's net wrench is the
// plain sum of its bodies' wrenches and moving a joint moves its subtree
// rigidly. Notation (per joint k, column r: S = S_kr, lambda = parent(k)):
//   S_k = Ad(oMk) S_local                      motion subspace (world)
//   dS  = v_lambda x S                          d S / dt of the joint's frame
//   ddS = a_lambda x S + v_lambda x dS
//   vS  = (v_lambda + v_k) x S
// For body i in the subtree of k, with B_i = v_i x* I_i - I_i (v_i x) + (.) x* (I_i v_i),
//   d f_i / d q_kr    = S x* f_i + I_i ddS + B_i dS
//   d f_i / d qdot_kr = I_i vS + B_i S.
// tau_j = S_j^T F_j, F_j the subtree sum; d S_j / d q_kr = S x S_j for k in the
// support of j, which cancels S_j^T (S x* F_j). So, Ic and Bc the subtree sums:
//   k in the support of j (k = j included):  d tau_j/d q_k = S_j^T (Ic_j ddS_k + Bc_j dS_k)
//                                            d tau_j/d v_k = S_j^T (Ic_j vS_k + Bc_j S_k)
//   j a strict ancestor of k:                d tau_j/d q_k = S_j^T (S_k x* F_k + Ic_k ddS_k + Bc_k
//                                            dS_k), d tau_j/d v_k = S_j^T (Ic_k vS_k + Bc_k S_k)
// and M_jk = S_j^T Ic_max(j,k) S_k. Springs and loads, whose wrenches do not
// move with the bodies, are added by their own chain rule (elementTerms).
#include <cmath>

#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"
#include "force_elements.hpp"
#include "modyn/algorithms/derivatives.hpp"

namespace modyn {

namespace {

using DerivColumn = Eigen::Ref<const Vector6>;

Motion derivMotion(const Vector6& x) {
  return Motion::FromVector(x);
}
Force derivForce(const Vector6& x) {
  return Force::FromVector(x);
}

// The spatial algebra on plain 6-vectors [linear; angular], inlined: the
// passes below are made of little else.
[[gnu::always_inline]] inline Vector6 derivCross(const Vector6& a, const Vector6& b) {
  Vector6 out;  // motion a x motion b
  out.head<3>() = a.tail<3>().cross(b.head<3>()) + a.head<3>().cross(b.tail<3>());
  out.tail<3>() = a.tail<3>().cross(b.tail<3>());
  return out;
}
[[gnu::always_inline]] inline Vector6 derivCrossForce(const Vector6& m, const Vector6& f) {
  Vector6 out;  // motion m x* force f
  out.head<3>() = m.tail<3>().cross(f.head<3>());
  out.tail<3>() = m.tail<3>().cross(f.tail<3>()) + m.head<3>().cross(f.head<3>());
  return out;
}
// A body-axes motion in world axes (at the world origin).
[[gnu::always_inline]] inline Vector6 derivToWorld(const Transform& T, const Motion& s) {
  Vector6 out;
  out.tail<3>().noalias() = T.R * s.w;
  out.head<3>() = T.R * s.v + T.p.cross(out.tail<3>());
  return out;
}

// A body's spatial inertia in world axes about the world origin: mass m, centre
// of mass c and rotational inertia about the origin Io = R I_com R^T - m [c]x [c]x,
// so I = [m, -m [c]x; m [c]x, Io] (6x6, [linear; angular]).
struct DerivInertia {
  double m = 0.0;
  Vector3 mc;  // m c
  Matrix3 C;   // [c]x
  Matrix3 Io;  // about the world origin
  void matrixInto(Matrix6& out) const {
    out.topLeftCorner<3, 3>() = m * Matrix3::Identity();
    out.topRightCorner<3, 3>() = -m * C;
    out.bottomLeftCorner<3, 3>() = m * C;
    out.bottomRightCorner<3, 3>() = Io;
  }
  // I x.
  [[gnu::always_inline]] Vector6 operator*(const Vector6& x) const {
    Vector6 out;
    out.head<3>() = m * x.head<3>() - mc.cross(x.tail<3>());
    out.tail<3>() = mc.cross(x.head<3>()) + Io * x.tail<3>();
    return out;
  }
};

DerivInertia derivWorldInertia(const Inertia& I, const Transform& oMi) {
  DerivInertia out;
  out.m = I.mass;
  const Vector3 c = oMi.act(I.com);
  out.mc = I.mass * c;
  out.C = skew(c);
  out.Io = oMi.R * I.I_com * oMi.R.transpose() - I.mass * out.C * out.C;
  return out;
}

// B = v x* I - I (v x) + H(h), H(h) m = m x* h, h = I v: the derivative of
// I a + v x* I v along a change of the velocity, with I carried along. As
// v x* = -(v x)^T and I is symmetric, v x* I - I (v x) = -(P + P^T), P = I (v x).
// With W = [w]x, V = [v]x, C = [c]x, P = [m W, m (V - C W); m C W, m C V + Io W],
// and since W C - C W = [w x c]x and m (v + w x c) is the linear momentum h_f,
// B = [0, -2 [h_f]x; 0, -(P22 + P22^T) - [h_n]x]: its first three columns are
// zero, and only the last three are written and read.
void derivVelocityProduct(const DerivInertia& I, const Vector6& v, const Vector6& h, Matrix6& B) {
  const Matrix3 W = skew(v.tail<3>()), V = skew(v.head<3>());
  Matrix3 P22;
  P22.noalias() = I.m * (I.C * V) + I.Io * W;
  B.topRightCorner<3, 3>() = -2.0 * skew(h.head<3>());
  B.bottomRightCorner<3, 3>() = -(P22 + P22.transpose()) - skew(h.tail<3>());
}

// Whether body `anc` supports body `b` (is b or one of its ancestors); 0 supports every body.
bool derivSupports(const Model& m, int anc, int b) {
  while (b > anc) b = m.parent[b];
  return b == anc;
}

// Velocity of the world point p moving with the world twist t.
Vector3 derivPointVelocity(const Vector6& t, const Vector3& p) {
  return t.head<3>() + t.tail<3>().cross(p);
}

// Adds -S_j^T w to rows j of `out` for every joint j supporting `body`, column `col`.
void derivProjectOnSupport(const Model& m, const Data::DerivativeWork& w, int body, int col,
                           const Vector6& wrench, MatrixX& out) {
  for (int j = body; j > 0; j = m.parent[j])
    for (int c = 0; c < m.nv_joint[j]; ++c)
      out(m.idx_v[j] + c, col) -= w.S.col(m.idx_v[j] + c).dot(wrench);
}

// The springs' and loads' part of d tau / d q and d tau / d v that is not the
// motion of their wrenches with the bodies: tau_el,j = -S_j^T E_j (E_j the
// elements' world wrenches on the subtree of j) changes by S_j^T (S x* E_j)
// through S_j (k supporting j; added by the backward pass) and by -S_j^T dE/dx.
void derivElementTerms(const Model& m, const Data& d, Data::DerivativeWork& w, MatrixX& dq,
                       MatrixX& dv) {
  for (const LoadElement& l : m.loads) {
    if (l.body == 0) continue;
    const Transform oMp = d.oMi[l.body] * l.placement;
    const Vector3 f = l.world_axes ? l.force : Vector3(oMp.R * l.force);
    const Vector3 n = l.world_axes ? l.torque : Vector3(oMp.R * l.torque);
    Vector6 E;
    E << f, n + oMp.p.cross(f);
    for (int k = l.body; k > 0; k = m.parent[k])
      for (int r = 0; r < m.nv_joint[k]; ++r) {
        const int col = m.idx_v[k] + r;
        const Vector6 S = w.S.col(col);
        Vector6 dE;
        if (l.world_axes) {  // the point moves, the force and torque stay
          dE << Vector3::Zero(), derivPointVelocity(S, oMp.p).cross(f);
        } else {  // the wrench turns and moves with the body
          dE = crossForce(derivMotion(S), derivForce(E)).vector();
        }
        derivProjectOnSupport(m, w, l.body, col, dE, dq);
      }
  }
  for (const SpringElement& s : m.springs) {
    const int ba = s.body_a, bb = s.body_b;
    const Vector3 pa = d.oMi[ba].act(s.point_a), pb = d.oMi[bb].act(s.point_b);
    const Vector6 ta = w.ov.col(ba), tb = w.ov.col(bb);
    const Vector3 va = derivPointVelocity(ta, pa), vb = derivPointVelocity(tb, pb);
    const Vector3 delta = pb - pa, dvel = vb - va;
    const double L = delta.norm();
    const bool apart = L > 1e-12;
    const Vector3 u = apart ? Vector3(delta / L) : Vector3::Zero();
    const double sforce = s.stiffness * (L - s.rest_length) + s.damping * u.dot(dvel);
    const Vector3 fb =
        apart ? Vector3(-sforce * u) : Vector3(-s.stiffness * delta - s.damping * dvel);
    // Change of the force on end b for changes of delta and of the relative velocity.
    auto forceChange = [&](const Vector3& ddelta, const Vector3& ddvel) -> Vector3 {
      if (!apart) return -s.stiffness * ddelta - s.damping * ddvel;
      const double dL = u.dot(ddelta);
      const Vector3 du = (ddelta - u * dL) / L;
      const double ds = s.stiffness * dL + s.damping * (du.dot(dvel) + u.dot(ddvel));
      return -(ds * u + sforce * du);
    };
    // Every joint moving an end: those supporting a, then those supporting b only.
    for (int pass = 0; pass < 2; ++pass)
      for (int k = pass == 0 ? ba : bb; k > 0; k = m.parent[k]) {
        const bool on_a = pass == 0 || derivSupports(m, k, ba);
        if (pass == 1 && on_a) continue;
        const bool on_b = pass == 1 || derivSupports(m, k, bb);
        const int lam = m.parent[k];
        for (int r = 0; r < m.nv_joint[k]; ++r) {
          const int col = m.idx_v[k] + r;
          const Motion S = derivMotion(w.S.col(col));
          const Vector6 Sv = w.S.col(col);
          // Configuration: the ends and their twists move (d v_i = S x (v_i - v_lambda)).
          Vector3 dpa = Vector3::Zero(), dpb = Vector3::Zero(), dva = Vector3::Zero(),
                  dvb = Vector3::Zero();
          if (on_a) {
            dpa = derivPointVelocity(Sv, pa);
            const Vector6 dta = S.cross(derivMotion(ta - w.ov.col(lam))).vector();
            dva = derivPointVelocity(dta, pa) + ta.tail<3>().cross(dpa);
          }
          if (on_b) {
            dpb = derivPointVelocity(Sv, pb);
            const Vector6 dtb = S.cross(derivMotion(tb - w.ov.col(lam))).vector();
            dvb = derivPointVelocity(dtb, pb) + tb.tail<3>().cross(dpb);
          }
          Vector3 dfb = forceChange(dpb - dpa, dvb - dva);
          Vector6 dEb, dEa;
          dEb << dfb, dpb.cross(fb) + pb.cross(dfb);
          dEa << -dfb, -dpa.cross(fb) - pa.cross(dfb);
          derivProjectOnSupport(m, w, bb, col, dEb, dq);
          derivProjectOnSupport(m, w, ba, col, dEa, dq);
          // Velocity: only the ends' velocities change, by S at each end.
          dfb = forceChange(Vector3::Zero(),
                            (on_b ? derivPointVelocity(Sv, pb) : Vector3::Zero()) -
                                (on_a ? derivPointVelocity(Sv, pa) : Vector3::Zero()));
          dEb << dfb, pb.cross(dfb);
          dEa << -dfb, -pa.cross(dfb);
          derivProjectOnSupport(m, w, bb, col, dEb, dv);
          derivProjectOnSupport(m, w, ba, col, dEa, dv);
        }
      }
  }
}

// The elements' world wrenches on each body (into w.oe, not yet summed).
void derivElementWrenches(const Model& m, Data& d, Data::DerivativeWork& w) {
  for (Force& f : d.fel) f = Force::Zero();
  // addBodyElementForces reads the body twists in body axes from data.v.
  d.v[0] = Motion::Zero();
  for (int i = 1; i < m.nbodies; ++i) d.v[i] = actInv(d.oMi[i], derivMotion(w.ov.col(i)));
  detail::addBodyElementForces(m, d, d.fel);
  for (int i = 0; i < m.nbodies; ++i) w.oe.col(i) = act(d.oMi[i], d.fel[i]).vector();
}

void rneaDerivativesImpl(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                         ConstVectorRef a, const BodyForces* fext) {
  checkData(model, data);
  checkConfiguration(model, q);
  checkVelocity(model, v);
  checkVelocity(model, a, "a");
  if (!model.loops.empty())
    throw ArgumentError("computeRneaDerivatives: model '" + model.name +
                        "' has closed loops, whose derivatives are not supported yet (trees and "
                        "mimic couplings are)");
  if (fext != nullptr && static_cast<int>(fext->size()) != model.nbodies)
    throw ArgumentError("computeRneaDerivatives: external forces need one wrench per body (" +
                        std::to_string(model.nbodies) + "), got " + std::to_string(fext->size()));
  data.reserveDerivatives(model);
  Data::DerivativeWork& w = data.deriv;
  const bool coupled = model.hasCouplings();
  const bool elements = model.hasBodyForceElements();
  const detail::TreeRef qt = detail::treeConfiguration(model, data, q);
  const detail::TreeRef vt = detail::treeVelocity(model, data, v);
  const detail::TreeRef at = detail::treeAcceleration(model, data, a);
  MatrixX& dq = coupled ? w.dtau_dq_tree : data.dtau_dq;
  MatrixX& dv = coupled ? w.dtau_dv_tree : data.dtau_dv;
  MatrixX& M = coupled ? data.M_tree : data.M;
  dq.setZero();
  dv.setZero();
  M.setZero();

  // Forward pass: poses, twists, accelerations, the subspace columns and the
  // bodies' own inertias, velocity products and wrenches.
  data.oMi[0] = Transform::Identity();
  w.ov.col(0).setZero();
  w.oa.col(0) << -model.gravity, Vector3::Zero();
  w.of.col(0).setZero();
  w.oIc[0].setZero();
  w.oBc[0].setZero();
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parent[i], iv = model.idx_v[i];
    detail::jointPlacement(model, i, qt.data() + model.idx_q[i], data.liMi[i]);
    data.oMi[i] = data.oMi[p] * data.liMi[i];
    const Transform& oMi = data.oMi[i];
    const Vector6 vp = w.ov.col(p), ap = w.oa.col(p);
    const int nj = model.nv_joint[i];
    Vector6 vj = Vector6::Zero(), aj = Vector6::Zero();
    for (int c = 0; c < nj; ++c) {
      const Vector6 S = derivToWorld(oMi, detail::jointAxisMotion(model, i, c));
      w.S.col(iv + c) = S;
      vj += S * vt(iv + c);
      aj += S * at(iv + c);
    }
    const Vector6 vi = vp + vj;
    const Vector6 ai = ap + aj + derivCross(vi, vj);
    w.ov.col(i) = vi;
    w.oa.col(i) = ai;
    const Vector6 vpi = vp + vi;
    for (int c = 0; c < nj; ++c) {
      const Vector6 S = w.S.col(iv + c);
      const Vector6 dS = derivCross(vp, S);
      w.dS.col(iv + c) = dS;
      w.ddS.col(iv + c) = derivCross(ap, S) + derivCross(vp, dS);
      w.vS.col(iv + c) = derivCross(vpi, S);
    }
    const DerivInertia Ib = derivWorldInertia(model.inertia[i], oMi);
    const Vector6 h = Ib * vi;
    w.of.col(i) = Ib * ai + derivCrossForce(vi, h);
    if (fext != nullptr) w.of.col(i) -= act(oMi, (*fext)[i]).vector();
    Ib.matrixInto(w.oIc[i]);
    derivVelocityProduct(Ib, vi, h, w.oBc[i]);
  }
  if (elements) {
    // w.of stays the bodies' own wrenches: the elements' change comes below.
    derivElementWrenches(model, data, w);
    derivElementTerms(model, data, w, dq, dv);
  }

  // Backward pass: subtree sums, then the blocks of joint j against its support.
  for (int j = model.nbodies - 1; j > 0; --j) {
    const int jv = model.idx_v[j], nj = model.nv_joint[j];
    const Matrix6& Ic = w.oIc[j];
    const Matrix6& Bc = w.oBc[j];
    for (int c = 0; c < nj; ++c) {
      w.IS.col(jv + c).noalias() = Ic * w.S.col(jv + c);
      w.BS.col(jv + c).head<3>().setZero();
      w.BS.col(jv + c).tail<3>().noalias() = Bc.rightCols<3>().transpose() * w.S.col(jv + c);
      const DerivColumn IS = w.IS.col(jv + c), BS = w.BS.col(jv + c);
      // Rows j, columns of every joint k supporting j (j itself included).
      for (int k = j; k > 0; k = model.parent[k])
        for (int r = 0; r < model.nv_joint[k]; ++r) {
          const int kc = model.idx_v[k] + r;
          dq(jv + c, kc) += IS.dot(w.ddS.col(kc)) + BS.dot(w.dS.col(kc));
          dv(jv + c, kc) += IS.dot(w.vS.col(kc)) + BS.dot(w.S.col(kc));
          M(jv + c, kc) = IS.dot(w.S.col(kc));
          if (elements)
            dq(jv + c, kc) += w.S.col(jv + c).dot(
                crossForce(derivMotion(w.S.col(kc)), derivForce(w.oe.col(j))).vector());
        }
    }
    // Columns j, rows of the strict ancestors of j.
    if (model.parent[j] > 0)
      for (int r = 0; r < nj; ++r) {
        const Vector6 S = w.S.col(jv + r);
        const Vector6 uq = derivCrossForce(S, w.of.col(j)) + Ic * w.ddS.col(jv + r) +
                           Bc.rightCols<3>() * w.dS.col(jv + r).tail<3>();
        const Vector6 uv = Ic * w.vS.col(jv + r) + Bc.rightCols<3>() * S.tail<3>();
        const DerivColumn IS = w.IS.col(jv + r);
        for (int k = model.parent[j]; k > 0; k = model.parent[k])
          for (int c = 0; c < model.nv_joint[k]; ++c) {
            const int kc = model.idx_v[k] + c;
            dq(kc, jv + r) += w.S.col(kc).dot(uq);
            dv(kc, jv + r) += w.S.col(kc).dot(uv);
            M(kc, jv + r) = w.S.col(kc).dot(IS);
          }
      }
    const int p = model.parent[j];
    if (p > 0) {
      w.oIc[p] += Ic;
      w.oBc[p].rightCols<3>() += Bc.rightCols<3>();
      w.of.col(p) += w.of.col(j);
      if (elements) w.oe.col(p) += w.oe.col(j);
    }
    // Joint drives and springs: tau += armature a + damping v + stiffness (q - rest) (+ Coulomb).
    if (isScalar(model.joint_type[j])) {
      dq(jv, jv) += model.stiffness[j];
      dv(jv, jv) += model.damping[j];
      M(jv, jv) += model.armature[j];
    }
  }
  if (coupled) {
    detail::foldMatrix(model, data, w.dtau_dq_tree, data.dtau_dq);
    detail::foldMatrix(model, data, w.dtau_dv_tree, data.dtau_dv);
    detail::foldMatrix(model, data, data.M_tree, data.M);
  }
}

void abaDerivativesImpl(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                        ConstVectorRef tau, const BodyForces* fext) {
  if (!model.loops.empty())
    throw ArgumentError("computeAbaDerivatives: model '" + model.name +
                        "' has closed loops, whose derivatives are not supported yet (trees and "
                        "mimic couplings are)");
  if (fext != nullptr)
    aba(model, data, q, v, tau, *fext);
  else
    aba(model, data, q, v, tau);
  rneaDerivativesImpl(model, data, q, v, data.ddq, fext);
  data.llt.compute(data.M);
  if (data.llt.info() != Eigen::Success)
    throw ArgumentError("computeAbaDerivatives: the inertia matrix of model '" + model.name +
                        "' is not positive definite at this configuration (a massless subtree?)");
  data.ddq_dtau.setIdentity();
  data.llt.solveInPlace(data.ddq_dtau);
  data.ddq_dq = -data.dtau_dq;
  data.llt.solveInPlace(data.ddq_dq);
  data.ddq_dv = -data.dtau_dv;
  data.llt.solveInPlace(data.ddq_dv);
}

}  // namespace

const MatrixX& computeRneaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                      ConstVectorRef v, ConstVectorRef a) {
  rneaDerivativesImpl(model, data, q, v, a, nullptr);
  return data.dtau_dq;
}

const MatrixX& computeRneaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                      ConstVectorRef v, ConstVectorRef a, const BodyForces& fext) {
  rneaDerivativesImpl(model, data, q, v, a, &fext);
  return data.dtau_dq;
}

const MatrixX& computeAbaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                     ConstVectorRef v, ConstVectorRef tau) {
  abaDerivativesImpl(model, data, q, v, tau, nullptr);
  return data.ddq_dq;
}

const MatrixX& computeAbaDerivatives(const Model& model, Data& data, ConstVectorRef q,
                                     ConstVectorRef v, ConstVectorRef tau, const BodyForces& fext) {
  abaDerivativesImpl(model, data, q, v, tau, &fext);
  return data.ddq_dq;
}

}  // namespace modyn
