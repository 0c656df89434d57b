#pragma once
// Forces of the model's passive elements, shared by the dynamics algorithms:
// joint drives and springs (joint space) and linear springs and external loads
// (body wrenches). Sign convention: what the elements apply to the system.
#include "modyn/compile/data.hpp"

namespace modyn::detail {

// Joint-space force of the drive (friction) and the joint spring of body i.
inline double jointElementForce(const Model& m, int i, double q, double v) {
  const double sign = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
  return -m.damping[i] * v - m.coulomb[i] * sign - m.stiffness[i] * (q - m.rest[i]);
}

// Wrench (world axes, about the world origin) of a force f at the world point p.
inline Force pointForce(const Vector3& p, const Vector3& f) { return Force(f, p.cross(f)); }

// Adds to out[body] the wrenches (body axes, at the body origin) that springs and
// loads apply to the bodies, from data.oMi and data.v (body twists).
inline void addBodyElementForces(const Model& m, const Data& d, std::vector<Force>& out) {
  for (const SpringElement& s : m.springs) {
    const Vector3 pa = d.oMi[s.body_a].act(s.point_a), pb = d.oMi[s.body_b].act(s.point_b);
    const Vector3 delta = pb - pa;
    const double L = delta.norm();
    // Point velocities in world axes: R (v + w x r).
    const Vector3 va = d.oMi[s.body_a].R * (d.v[s.body_a].v + d.v[s.body_a].w.cross(s.point_a));
    const Vector3 vb = d.oMi[s.body_b].R * (d.v[s.body_b].v + d.v[s.body_b].w.cross(s.point_b));
    Vector3 fb;  // force on end b
    if (L > 1e-12) {
      const Vector3 u = delta / L;
      fb = -(s.stiffness * (L - s.rest_length) + s.damping * u.dot(vb - va)) * u;
    } else {  // coincident ends: only a zero-length spring has a defined force, -k delta
      fb = -s.stiffness * delta - s.damping * (vb - va);
    }
    out[s.body_b] += actInv(d.oMi[s.body_b], pointForce(pb, fb));
    out[s.body_a] += actInv(d.oMi[s.body_a], pointForce(pa, -fb));
  }
  for (const LoadElement& l : m.loads) {
    const Transform oMp = d.oMi[l.body] * l.placement;
    const Vector3 f = l.world_axes ? l.force : Vector3(oMp.R * l.force);
    const Vector3 n = l.world_axes ? l.torque : Vector3(oMp.R * l.torque);
    out[l.body] += actInv(d.oMi[l.body], Force(f, n + oMp.p.cross(f)));
  }
}

}  // namespace modyn::detail
