# A small catalogue for the spatial single-loop example (seven_r_loop_aim_assembly.yaml):
# one revolute drive, a base bracket with two ports and six bent links, each with port 1
# (where it is carried) at its module frame pointing down and port 2 tilted, so that
# the seven joint axes of the loop are in general position (docs/modular.md#closed-loops).
# Port 2 of the bracket was computed so that the loop closes with every joint at 0.
name: seven_r_kit
modules:
  RJ:                              # revolute drive, 80 mm between its flanges
    type: revolute
    axis: z
    input: {xyz: [0, 0, -0.04], rpy: [3.141592653589793, 0, 0]}
    output: {xyz: [0, 0, 0.04]}
    housing: {mass: 0.5, com: [0, 0, -0.01], inertia: {ixx: 0.0004, iyy: 0.0004, izz: 0.0003}}
    rotor: {mass: 0.1, com: [0, 0, 0.03], inertia: {ixx: 0.00004, iyy: 0.00004, izz: 0.00005}}
    gear: {ratio: 50, rotor_inertia: 2.0e-5, viscous: 0.05, coulomb: 0}
    limits: {lower: -3.14, upper: 3.14, velocity: 3.0, effort: 40}
  BRACKET:                         # the base: port 1 up at the origin, port 2 on a bracket
    type: base
    mass: 2.0
    com: [0.15, 0.2, 0]
    inertia: {ixx: 0.02, iyy: 0.02, izz: 0.03}
    ports:
      - {}
      - {xyz: [0.31295256227256796, 0.47422797993584315, 0.006287366648928918], rpy: [-2.3420498672320305, 1.3210876511768277, -2.7017986596264825]}
  BENT1:
    type: link
    mass: 0.4
    com: [0.06, -0.01, -0.015]
    inertia: {ixx: 0.0006, iyy: 0.0015, izz: 0.0015}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.12, -0.02, -0.03], rpy: [-0.6, -0.6, -0.8]}
  BENT2:
    type: link
    mass: 0.4
    com: [0.07, 0.005, -0.005]
    inertia: {ixx: 0.0006, iyy: 0.0015, izz: 0.0015}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.14, 0.01, -0.01], rpy: [0.3, -1.0, -0.5]}
  BENT3:
    type: link
    mass: 0.4
    com: [0.06, 0.03, 0.025]
    inertia: {ixx: 0.0006, iyy: 0.0015, izz: 0.0015}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.12, 0.06, 0.05], rpy: [-0.7, -0.8, -0.3]}
  BENT4:
    type: link
    mass: 0.4
    com: [0.105, 0.015, 0.015]
    inertia: {ixx: 0.0006, iyy: 0.0015, izz: 0.0015}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.21, 0.03, 0.03], rpy: [-0.3, -1.2, 0.5]}
  BENT5:
    type: link
    mass: 0.4
    com: [0.095, -0.025, -0.025]
    inertia: {ixx: 0.0006, iyy: 0.0015, izz: 0.0015}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.19, -0.05, -0.05], rpy: [0.7, -1.0, 0.6]}
  BENT6:
    type: link
    mass: 0.4
    com: [0.105, 0.015, 0.025]
    inertia: {ixx: 0.0006, iyy: 0.0015, izz: 0.0015}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.21, 0.03, 0.05], rpy: [0.3, -1.1, 0.0]}
