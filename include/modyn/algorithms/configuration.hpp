#pragma once
// Configuration-space helpers: neutral and random configurations, integration
// on the configuration manifold (free-flyer quaternions stay unit).
#include <random>

#include "modyn/compile/model.hpp"

namespace modyn {

// All joint coordinates zero, free-flyer quaternions identity.
VectorX neutralConfiguration(const Model& model);
// Uniform within joint limits (clamped to [-pi, pi] for revolute joints with
// infinite limits, [-1, 1] m for prismatic ones); random unit quaternions.
VectorX randomConfiguration(const Model& model, std::mt19937_64& rng);
// q (+) v*dt: the configuration reached moving with velocity v for time dt.
VectorX integrate(const Model& model, const VectorX& q, const VectorX& v, double dt = 1.0);
// The same into out, without allocating (out must have size nq; may alias q).
void integrateInto(const Model& model, const VectorX& q, const VectorX& v, double dt, VectorX& out);
// v such that integrate(q0, v) = q1 (the inverse of integrate).
VectorX difference(const Model& model, const VectorX& q0, const VectorX& q1);

}  // namespace modyn
