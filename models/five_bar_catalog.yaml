# A catalogue for the modular planar five-bar (five_bar_aim_assembly.yaml): an
# actuated and a passive revolute module, a base with the two actuated pivots
# 0.2 m apart (their ports turned so that the proximal links point at 100 and 80
# degrees from +x with the drives at 0), proximal links of 0.15 m and distal
# links of 0.2 m. Every joint axis is vertical: the loop is planar.
name: five_bar_kit
modules:
  RJ:                              # actuated revolute drive, 80 mm between its flanges
    type: revolute
    axis: z
    input: {xyz: [0, 0, -0.04], rpy: [3.141592653589793, 0, 0]}
    output: {xyz: [0, 0, 0.04]}
    housing: {mass: 0.5, com: [0, 0, -0.01], inertia: {ixx: 0.0004, iyy: 0.0004, izz: 0.0003}}
    rotor: {mass: 0.1, com: [0, 0, 0.03], inertia: {ixx: 0.00004, iyy: 0.00004, izz: 0.00005}}
    gear: {ratio: 50, rotor_inertia: 2.0e-5, viscous: 0.05, coulomb: 0}
    limits: {lower: -3.14, upper: 3.14, velocity: 3.0, effort: 40}
  PJ:                              # passive revolute joint (a bearing), same flanges
    type: revolute
    axis: z
    input: {xyz: [0, 0, -0.04], rpy: [3.141592653589793, 0, 0]}
    output: {xyz: [0, 0, 0.04]}
    housing: {mass: 0.1, com: [0, 0, -0.01], inertia: {ixx: 0.00003, iyy: 0.00003, izz: 0.00002}}
    rotor: {mass: 0.05, com: [0, 0, 0.02], inertia: {ixx: 0.00001, iyy: 0.00001, izz: 0.00001}}
  FB_BASE:
    type: base
    mass: 3.0
    com: [0.1, 0, -0.02]
    inertia: {ixx: 0.01, iyy: 0.02, izz: 0.03}
    ports:
      - {rpy: [0, 0, 1.7453292519943295]}                    # pivot 1, turned 100 degrees
      - {xyz: [0.2, 0, 0], rpy: [0, 0, 1.3962634015954636]}  # pivot 2, turned 80 degrees
  PROX_A:                          # proximal link, flat
    type: link
    mass: 0.3
    com: [0.075, 0, 0]
    inertia: {ixx: 0.00002, iyy: 0.0006, izz: 0.0006}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.15, 0, 0]}
  PROX_B:                          # proximal link, its far port 0.08 m higher
    type: link
    mass: 0.3
    com: [0.075, 0, 0.04]
    inertia: {ixx: 0.0002, iyy: 0.0008, izz: 0.0006}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.15, 0, 0.08]}
  DIST_UP:                         # distal link, far port up
    type: link
    mass: 0.2
    com: [0.1, 0, 0]
    inertia: {ixx: 0.00001, iyy: 0.0007, izz: 0.0007}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.2, 0, 0]}
  DIST_DOWN:                       # distal link, far port down
    type: link
    mass: 0.2
    com: [0.1, 0, 0]
    inertia: {ixx: 0.00001, iyy: 0.0007, izz: 0.0007}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.2, 0, 0], rpy: [3.141592653589793, 0, 0]}
