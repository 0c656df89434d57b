# The modules of the two-branch tree robot (models/two_branch_tree.yaml) as a
# catalogue, for models/two_branch_aim_assembly.yaml: idealised joint modules
# without length or mass (the links carry all of it), link modules with the
# geometry and mass of the tree's links. Conventions: docs/modular.md.
name: two_branch_kit

modules:
  TB_BASE:
    type: base
    ports:
      - {}                                            # 1: the lifting column's foot
  TB_LIFT:                                            # lifting column
    type: prismatic
    axis: z
    input: {rpy: [3.141592653589793, 0, 0]}
    output: {}
    limits: {lower: 0, upper: 0.6, velocity: 0.3, effort: 500}
  TB_TORSO:                                           # a 0.3 x 0.4 x 0.8 m box
    type: link
    mass: 12.0
    com: [0, 0, 0.4]
    inertia: {ixx: 0.8, iyy: 0.73, izz: 0.25}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}              # 1: on the column
      - {xyz: [0, 0.2, 0.75], rpy: [0, 0, 1.5707963267948966]}    # 2: left shoulder
      - {xyz: [0, -0.2, 0.75], rpy: [0, 0, -1.5707963267948966]}  # 3: right shoulder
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
  TB_UPPER:                                           # 0.3 m upper arm
    type: link
    mass: 1.6
    com: [0.15, 0, 0.025]
    inertia: {ixx: 0.00128, iyy: 0.01264, izz: 0.01264}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.30, 0, 0.05]}
  TB_FORE:                                            # 0.25 m forearm
    type: link
    mass: 1.1
    com: [0.125, 0, 0]
    inertia: {ixx: 0.00067375, iyy: 0.00606604, izz: 0.00606604}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.25, 0, 0]}
  TB_FINGER:                                          # telescopic finger; port 2 is the tool point
    type: link
    mass: 0.3
    com: [0.05, 0, 0]
    inertia: {ixx: 0.00006, iyy: 0.00039, izz: 0.00039}
    ports:
      - {rpy: [3.141592653589793, 0, 0]}
      - {xyz: [0.12, 0, -0.02]}
