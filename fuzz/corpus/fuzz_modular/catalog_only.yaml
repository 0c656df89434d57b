name: modkit

modules:
  BASE_PLATE:
    type: base
    mass: 5.0
    com: [0, 0, 0.01]
    inertia: {ixx: 0.0565, iyy: 0.0565, izz: 0.1125}
    ports:
      - {xyz: [0, 0, 0.02]}

  RD80:
    type: revolute
    axis: z
    input: {xyz: [0, 0, -0.05], rpy: [3.141592653589793, 0, 0]}
    output: {xyz: [0, 0, 0.05]}
    housing: {mass: 1.6, com: [0, 0, -0.01], inertia: {ixx: 0.0019, iyy: 0.0019, izz: 0.0013}}
    rotor: {mass: 0.3, com: [0, 0, 0.035], inertia: {ixx: 0.00012, iyy: 0.00012, izz: 0.0002}}
    gear: {ratio: 100, rotor_inertia: 3.3e-5, viscous: 0.8, coulomb: 1.5}
    limits: {lower: -2.967, upper: 2.967, velocity: 2.1, effort: 120}

  RD60:
    type: revolute
    axis: z
    input: {xyz: [0, 0, -0.04], rpy: [3.141592653589793, 0, 0]}
    output: {xyz: [0, 0, 0.04]}
    housing: {mass: 0.9, com: [0, 0, -0.008], inertia: {ixx: 0.00075, iyy: 0.00075, izz: 0.0005}}
    rotor: {mass: 0.18, com: [0, 0, 0.028], inertia: {ixx: 5.0e-5, iyy: 5.0e-5, izz: 8.0e-5}}
    gear: {ratio: 120, rotor_inertia: 1.2e-5, viscous: 0.4, coulomb: 0.8}
    limits: {lower: -3.05, upper: 3.05, velocity: 2.6, effort: 40}

  LA300:
    type: prismatic
    axis: z
    input: {xyz: [0, 0, -0.06], rpy: [3.141592653589793, 0, 0]}
    output: {xyz: [0, 0, 0.06]}
    housing: {mass: 3.2, com: [0, 0, -0.02], inertia: {ixx: 0.012, iyy: 0.012, izz: 0.004}}
    rotor: {mass: 0.8, com: [0, 0, 0.03], inertia: {ixx: 0.0009, iyy: 0.0009, izz: 0.0012}}
    gear: {ratio: 1570.7963267948965, rotor_inertia: 2.0e-6, viscous: 40, coulomb: 15}
    limits: {lower: 0, upper: 0.3, velocity: 0.25, effort: 800}

  CUBE100:
    type: link
    mass: 0.8
    inertia: {ixx: 0.0012, iyy: 0.0012, izz: 0.0012}
    ports:
      - {xyz: [0, 0, -0.05], rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0, 0, 0.05]}
      - {xyz: [0.05, 0, 0], rpy: [0, 1.5707963267948966, 0]}
      - {xyz: [-0.05, 0, 0], rpy: [0, -1.5707963267948966, 0]}
      - {xyz: [0, 0.05, 0], rpy: [-1.5707963267948966, 0, 0]}
      - {xyz: [0, -0.05, 0], rpy: [1.5707963267948966, 0, 0]}

  EXT150:
    type: link
    mass: 0.45
    com: [0, 0, 0.075]
    inertia: {ixx: 0.0009, iyy: 0.0009, izz: 0.0001}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0, 0, 0.15]}

  ELBOW90:
    type: link
    mass: 0.5
    com: [0.025, 0, 0.025]
    inertia: {ixx: 0.0004, iyy: 0.0006, izz: 0.0004}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.07, 0, 0.07], rpy: [0, 1.5707963267948966, 0]}

  OFFSET300:
    type: link
    mass: 1.4
    com: [0.15, 0, 0]
    inertia: {ixx: 0.0008, iyy: 0.011, izz: 0.011}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.3, 0, 0]}

  OFFSET250:
    type: link
    mass: 1.1
    com: [0.125, 0, 0]
    inertia: {ixx: 0.0006, iyy: 0.0058, izz: 0.0058}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.25, 0, 0]}

  GRIPPER:
    type: end_effector
    mass: 0.7
    com: [0, 0, 0.05]
    inertia: {ixx: 0.0008, iyy: 0.0008, izz: 0.0004}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
    tool: {xyz: [0, 0, 0.12]}
