# A planar 3-RRR parallel robot, in the horizontal plane z = 0.
# Base: three crank pivots (revolute about z) at radius 0.30 m from the base
# centre, at 90, 210 and 330 degrees from +x (legs 1, 2, 3). Each leg is a
# crank 0.20 m long, from its pivot to the elbow, and a distal link 0.20 m
# long (a connecting rod) from the elbow to a platform joint; the platform
# joints are at radius 0.15 m from the platform centre, at 90, 210 and 330
# degrees in the platform's own axes (leg k's joint towards leg k's pivot).
# Coordinates: crank1, crank2, crank3 (rad, about +z), 0 at home: the platform
# centre at the base centre, the platform not turned. There each leg's pivot,
# elbow and platform joint are an isosceles triangle (0.20, 0.20, 0.15 m),
# the elbow on the left of the line from pivot to platform joint: the crank at
# 0 points acos(0.375) = 67.98 degrees counterclockwise from the line from its
# pivot to the base centre, i.e. at -22.02, 97.98 and 217.98 degrees from +x
# (the mounts' yaw).
# The platform is DEPENDENT: a planar chain platform_x (prismatic x),
# platform_y (prismatic y), platform_rz (revolute z), whose coordinates the
# three rods determine (three rods, three coordinates: one block, solved
# numerically): the platform centre's x and y (m) and its angle about z (rad).
# The branch: the dependent joints' `assembly:` values are the home pose, so
# the closure keeps that assembly mode and each leg keeps its elbow on the
# left. For the same crank angles a 3-RRR has other platform poses: with every
# crank at 0 the platform also fits centred and turned by -1.378 rad, where
# `assembly: -1.3` on platform_rz would put it.
# At home every distal link makes 44 degrees with its crank and the three
# distal lines pass 0.139 m from the platform centre (not through one point),
# far from both kinds of singular configuration; the loops close for every
# crank angle within 0.3 rad of home.
# Masses (kg): cranks 0.30 (uniform slender bars), distal rods 0.15 each
# (uniform slender rods), platform 0.40 (a disc of radius 0.17 m, 0.01 m
# thick, centre of mass at its centre); inertias about the centres of mass
# from those shapes. The planar chain's joints carry no mass of their own.
# Frame `platform`: the platform centre, axes the platform's (z the world's).
# Gravity is the default (-z, normal to the plane of motion): it does no work
# on the planar motion; the base carries it.
name: three_rrr
components:
  - {name: base, type: base}
  - {name: mount1, type: fixed, placement: {xyz: [0, 0.3, 0], rpy: [0, 0, -0.3843967744956389]}}
  - {name: crank1, type: revolute, axis: z, limits: {lower: -1.2, upper: 1.2, velocity: 6.0, effort: 20}}
  - name: crank_link1
    type: link
    placement: {xyz: [0.2, 0, 0]}            # frame_b: the elbow
    mass: 0.30
    com: [0.1, 0, 0]
    inertia: {ixx: 0.00001, iyy: 0.001, izz: 0.001}
  - {name: mount2, type: fixed, placement: {xyz: [-0.2598076211353316, -0.15, 0], rpy: [0, 0, 1.709998327897556]}}
  - {name: crank2, type: revolute, axis: z, limits: {lower: -1.2, upper: 1.2, velocity: 6.0, effort: 20}}
  - name: crank_link2
    type: link
    placement: {xyz: [0.2, 0, 0]}            # frame_b: the elbow
    mass: 0.30
    com: [0.1, 0, 0]
    inertia: {ixx: 0.00001, iyy: 0.001, izz: 0.001}
  - {name: mount3, type: fixed, placement: {xyz: [0.2598076211353316, -0.15, 0], rpy: [0, 0, 3.804393430290752]}}
  - {name: crank3, type: revolute, axis: z, limits: {lower: -1.2, upper: 1.2, velocity: 6.0, effort: 20}}
  - name: crank_link3
    type: link
    placement: {xyz: [0.2, 0, 0]}            # frame_b: the elbow
    mass: 0.30
    com: [0.1, 0, 0]
    inertia: {ixx: 0.00001, iyy: 0.001, izz: 0.001}
  - {name: platform_x, type: prismatic, axis: x, mode: dependent, assembly: 0.0}
  - {name: platform_y, type: prismatic, axis: y, mode: dependent, assembly: 0.0}
  - {name: platform_rz, type: revolute, axis: z, mode: dependent, assembly: 0.0}
  - name: platform
    type: link
    mass: 0.40
    inertia: {ixx: 0.0028933, iyy: 0.0028933, izz: 0.00578}
    ports:
      joint1: {xyz: [0, 0.15, 0]}
      joint2: {xyz: [-0.1299038105676658, -0.075, 0]}
      joint3: {xyz: [0.1299038105676658, -0.075, 0]}
  - {name: distal1, type: connecting_rod, length: 0.2, mass: 0.15}
  - {name: distal2, type: connecting_rod, length: 0.2, mass: 0.15}
  - {name: distal3, type: connecting_rod, length: 0.2, mass: 0.15}
connect:
  - [base, mount1, crank1, crank_link1]
  - [base, mount2, crank2, crank_link2]
  - [base, mount3, crank3, crank_link3]
  - [base, platform_x, platform_y, platform_rz, platform]
  - [crank_link1.frame_b, distal1.frame_a1]
  - [platform.joint1, distal1.frame_a2]
  - [crank_link2.frame_b, distal2.frame_a1]
  - [platform.joint2, distal2.frame_a2]
  - [crank_link3.frame_b, distal3.frame_a1]
  - [platform.joint3, distal3.frame_a2]
