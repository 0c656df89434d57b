#pragma once
// The configuration space of one joint: its neutral configuration, a random
// one within limits, integration of a rate and the difference of two
// configurations. Private to modyn; one exhaustive switch per operation.
// q and v point at the joint's first entries (nqOf / nvOf of them).
#include <random>

#include "modyn/joint/joint_type.hpp"

namespace modyn::joint {

// The configuration of the joint at rest: 0, or the identity pose (quaternion 0 0 0 1).
void neutral(JointType t, double* q);

// Uniform within [lower, upper] clipped to a default span (a turn either way
// for angles, 1 m for displacements); a free-flyer gets a position in the unit
// cube and a uniformly random orientation, a spherical joint a uniformly random
// orientation (both ignore the limits). The draws are the same for a kind
// whatever the rest of the model, so a seed reproduces a configuration.
void random(JointType t, double lower, double upper, std::mt19937_64& rng, double* q);

// out = q (+) v dt: a free-flyer moves along its body twist, T exp(v dt), a
// spherical joint turns by its body angular velocity, q (x) exp(w dt); both
// keep a unit quaternion. out may alias q.
void integrate(JointType t, const double* q, const double* v, double dt, double* out);

// v such that q0 (+) v = q1 (the inverse of integrate with dt = 1).
void difference(JointType t, const double* q0, const double* q1, double* v);

}  // namespace modyn::joint
