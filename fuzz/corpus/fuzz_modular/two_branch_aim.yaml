name: two_branch_kit

modules:
  TB_BASE:
    type: base
    ports:
      - {}
  TB_LIFT:
    type: prismatic
    axis: z
    input: {rpy: [3.141592653589793, 0, 0]}
    output: {}
    limits: {lower: 0, upper: 0.6, velocity: 0.3, effort: 500}
  TB_TORSO:
    type: link
    mass: 12.0
    com: [0, 0, 0.4]
    inertia: {ixx: 0.8, iyy: 0.73, izz: 0.25}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0, 0.2, 0.75], rpy: [0, 0, 1.5707963267948966]}
      - {xyz: [0, -0.2, 0.75], rpy: [0, 0, -1.5707963267948966]}
  TB_YAW:
    type: revolute
    axis: z
    input: {rpy: [3.141592653589793, 0, 0]}
    output: {}
    limits: {lower: -2.5, upper: 2.5, velocity: 2.0, effort: 40}
  TB_PITCH:
    type: revolute
    axis: y
    input: {rpy: [3.141592653589793, 0, 0]}
    output: {}
    limits: {lower: -2.0, upper: 2.0, velocity: 2.0, effort: 25}
  TB_SLIDE:
    type: prismatic
    axis: x
    input: {rpy: [3.141592653589793, 0, 0]}
    output: {}
    limits: {lower: 0, upper: 0.15, velocity: 0.5, effort: 100}
  TB_UPPER:
    type: link
    mass: 1.6
    com: [0.15, 0, 0.025]
    inertia: {ixx: 0.00128, iyy: 0.01264, izz: 0.01264}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.30, 0, 0.05]}
  TB_FORE:
    type: link
    mass: 1.1
    com: [0.125, 0, 0]
    inertia: {ixx: 0.00067375, iyy: 0.00606604, izz: 0.00606604}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.25, 0, 0]}
  TB_FINGER:
    type: link
    mass: 0.3
    com: [0.05, 0, 0]
    inertia: {ixx: 0.00006, iyy: 0.00039, izz: 0.00039}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.12, 0, -0.02]}

--- 8< ---
name: two_branch_aim
catalog: two_branch_catalog.yaml
base: base

links:
  - {name: base, module: TB_BASE}
  - {name: torso, module: TB_TORSO}
  - {name: left_upper, module: TB_UPPER}
  - {name: left_fore, module: TB_FORE}
  - {name: left_finger, module: TB_FINGER}
  - {name: right_upper, module: TB_UPPER}
  - {name: right_fore, module: TB_FORE}
  - {name: right_finger, module: TB_FINGER}

joints:
  - {name: lift, module: TB_LIFT}
  - {name: left_yaw, module: TB_YAW}
  - {name: left_pitch, module: TB_PITCH}
  - {name: left_slide, module: TB_SLIDE}
  - {name: right_yaw, module: TB_YAW}
  - {name: right_pitch, module: TB_PITCH}
  - {name: right_slide, module: TB_SLIDE}

aim:
  - [1,    0,    0,      0,      0,    0,      0]
  - [1,    2,    0,      0,      3,    0,      0]
  - [0,    1,    2,      0,      0,    0,      0]
  - [0,    0,    1,      2,      0,    0,      0]
  - [0,    0,    0,      1,      0,    0,      0]
  - [0,    0,    0,      0,      1,    2,      0]
  - [0,    0,    0,      0,      0,    1,      2]
  - [0,    0,    0,      0,      0,    0,      1]
