#pragma once
// An independent URDF -> KDL converter for comparison tests and benchmarks:
// urdfdom parses the file, this builds the KDL::Tree. It shares no code with
// modyn's own URDF reader.
//
// Mapping: each URDF joint with child link L becomes the KDL segment named L.
// The segment's joint sits at the joint origin (expressed in the parent link),
// its axis is the URDF axis rotated into the parent link; the segment's tip
// frame is the joint origin, so the tip frame of segment L is the frame of
// link L. revolute/continuous -> RotAxis, prismatic -> TransAxis,
// fixed -> Fixed (no coordinate); floating and planar joints are rejected.
// The segment's inertia is the URDF <inertial> of L, expressed in L's frame
// (centre of mass and the tensor about it rotated into L's axes).
//
// Keep this in its own translation units: Debian's KDL is built for 16-byte
// Eigen alignment, so code that shares Eigen objects with KDL must not be
// compiled with wider alignment (-march=native on AVX machines).
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/tree.hpp>

namespace modyn::kdltest {

// Throw std::runtime_error naming the file and the offending element.
KDL::Tree treeFromUrdfFile(const std::string& path);
KDL::Tree treeFromUrdfString(const std::string& xml, const std::string& source_name = "<string>");

// Name of the URDF root link (the KDL tree's root segment).
std::string rootLinkName(const KDL::Tree& tree);

// Chain from `root` to `tip` link of `tree`; throws naming both when missing.
KDL::Chain chainBetween(const KDL::Tree& tree, const std::string& root, const std::string& tip);
// Chain from the tree's root to `tip`.
KDL::Chain chainToTip(const KDL::Tree& tree, const std::string& tip);

// Names of the chain's moving joints, in the chain's coordinate order.
std::vector<std::string> chainJointNames(const KDL::Chain& chain);
// Sum of the segment masses of the chain / the whole tree.
double chainMass(const KDL::Chain& chain);
double treeMass(const KDL::Tree& tree);

}  // namespace modyn::kdltest
