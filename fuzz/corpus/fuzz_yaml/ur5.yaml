name: ur5
gravity: [0, 0, -9.81]

components:
  - {name: base, type: base}

  - name: base_link
    type: link
    placement: {xyz: [0, 0, 0.089159]}
    mass: 4.0
    inertia: {ixx: 0.00443333156, iyy: 0.00443333156, izz: 0.0072}

  - name: shoulder_pan_joint
    type: revolute
    axis: z
    limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.15, effort: 150}

  - name: shoulder
    type: link
    placement: {rpy: [0, 1.57079632679, 0]}
    mass: 3.7
    inertia: {ixx: 0.010267495893, iyy: 0.010267495893, izz: 0.00666}

  - name: shoulder_lift_joint
    type: revolute
    axis: y
    limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.15, effort: 150}

  - name: upper_arm
    type: link
    placement: {xyz: [0, 0, 0.425]}
    mass: 8.393
    com: [0, 0.13585, 0.28]
    inertia: {ixx: 0.22689067591, iyy: 0.22689067591, izz: 0.0151074}

  - name: elbow_joint
    type: revolute
    axis: y
    limits: {lower: -3.14159265359, upper: 3.14159265359, velocity: 3.15, effort: 150}

  - name: forearm
    type: link
    placement: {xyz: [0, 0, 0.39225], rpy: [0, 1.57079632679, 0]}
    mass: 2.275
    com: [0, 0.01615, 0.25]
    inertia: {ixx: 0.049443313556, iyy: 0.049443313556, izz: 0.004095}

  - name: wrist_1_joint
    type: revolute
    axis: y
    limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.2, effort: 28}

  - name: wrist_1
    type: link
    placement: {xyz: [0, 0.10915, 0]}
    mass: 1.219
    com: [0, 0.01615, 0]
    inertia: {ixx: 0.111172755531, iyy: 0.111172755531, izz: 0.21942}

  - name: wrist_2_joint
    type: revolute
    axis: z
    limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.2, effort: 28}

  - name: wrist_2
    type: link
    placement: {xyz: [0, 0, 0.09465]}
    mass: 1.219
    inertia: {ixx: 0.111172755531, iyy: 0.111172755531, izz: 0.21942}

  - name: wrist_3_joint
    type: revolute
    axis: y
    limits: {lower: -6.28318530718, upper: 6.28318530718, velocity: 3.2, effort: 28}

  - name: wrist_3
    type: link
    placement: {xyz: [0, 0.0823, 0], rpy: [-1.57079632679, 0, 0]}
    mass: 0.1879
    inertia: {ixx: 0.0171364731454, iyy: 0.0171364731454, izz: 0.033822}

  - {name: tool0, type: fixed}

connect:
  - [base, base_link, shoulder_pan_joint, shoulder, shoulder_lift_joint, upper_arm, elbow_joint, forearm,
     wrist_1_joint, wrist_1, wrist_2_joint, wrist_2, wrist_3_joint, wrist_3, tool0]
