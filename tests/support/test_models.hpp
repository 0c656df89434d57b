#pragma once
// Small models built from components for the tests, and random trees.
#include <memory>
#include <random>
#include <string>

#include "modyn/modyn.hpp"

namespace modyn::test {

// Path of a file in ../shared (robots, reference data).
std::string sharedPath(const std::string& relative);
std::string sourcePath(const std::string& relative);

struct RandomTreeOptions {
  int joints = 8;
  bool free_flyer = false;    // root joint is a free-flyer
  bool general_axes = true;   // also non-axis-aligned revolute/prismatic/screw axes
  bool fixed_offsets = true;  // insert FixedJoints and links with ports
  bool spherical = false;     // also spherical joints: the first joint, then about one in three
};

// A random tree of random joints (revolute, prismatic, screw; spherical on
// request) with random placements and physically valid random inertias; every
// joint named "j<k>", every link "l<k>", plus a few payload bodies "p<k>".
// Without `spherical` the draws (and so the trees of a seed) are those of the
// options before it existed.
std::unique_ptr<Manipulator> randomTree(std::mt19937_64& rng, const RandomTreeOptions& o = {});

// Random valid mass properties.
MassProperties randomMassProperties(std::mt19937_64& rng);
Transform randomTransform(std::mt19937_64& rng, double scale = 0.5);

// n numbers uniform in [-1, 1].
VectorX randomVector(std::mt19937_64& rng, int n);

// A one-entry vector (q, v or tau of a one-joint model).
inline VectorX vec1(double x) {
  return VectorX::Constant(1, x);
}

// Max absolute entry-wise difference.
double maxAbsDiff(const MatrixX& a, const MatrixX& b);

// A reachable flange pose of the palletizer (models/palletizer.yaml): the pose
// of a configuration drawn uniformly within its limits (R1 +-3.14, R2 and R3
// +-0.9, R5 +-6.28), drawn again while its loops cannot close. Into q, target.
void randomPalletizerFlangeTarget(const Model& m, Data& d, int flange, std::mt19937_64& rng,
                                  VectorX& q, Transform& target);

// Kinetic plus potential energy.
double totalEnergy(const Model& m, Data& d, ConstVectorRef q, ConstVectorRef v);
// Power balance of inverse dynamics, an oracle that shares none of RNEA's
// code: tau . v minus the central difference (step h) of the total energy
// along the motion q + v s + a s^2 / 2, relative to 1 + |dE/dt|. q must be a
// vector-space configuration (no quaternion in q).
double powerBalanceError(const Model& m, Data& d, const VectorX& q, const VectorX& v,
                         const VectorX& a, const VectorX& tau, double h = 1e-5);

}  // namespace modyn::test
