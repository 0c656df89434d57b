name: palletizer
components:
  - {name: base, type: base}
  - {name: R1, type: revolute, axis: z, limits: {lower: -3.14, upper: 3.14, velocity: 2.1, effort: 9000}}
  - name: turret
    type: link
    placement: {xyz: [0.35, 0, 0.75]}
    mass: 350.0
    com: [0.10, 0, 0.40]
    inertia: {ixx: 38.0, iyy: 42.0, izz: 30.0}
    ports:
      rod_pivot: {xyz: [0.05, 0, 0.75]}
  - {name: R2, type: revolute, axis: y, limits: {lower: -0.9, upper: 0.9, velocity: 2.0, effort: 12000}}
  - name: lower_arm
    type: link
    placement: {xyz: [0, 0, 1.25]}
    mass: 90.0
    com: [0, 0, 0.625]
    inertia: {ixx: 12.0, iyy: 12.0, izz: 0.6}
  - {name: R3, type: revolute, axis: y, limits: {lower: -0.9, upper: 0.9, velocity: 2.0, effort: 8000}}
  - name: upper_arm
    type: link
    placement: {xyz: [1.40, 0, 0]}
    mass: 70.0
    com: [0.60, 0, 0]
    inertia: {ixx: 0.5, iyy: 11.5, izz: 11.5}
  - {name: R6, type: revolute, axis: y, mode: dependent}
  - name: plate
    type: link
    placement: {xyz: [-0.30, 0, 0]}
    mass: 12.0
    com: [-0.10, 0, 0.08]
    inertia: {ixx: 0.15, iyy: 0.20, izz: 0.10}
    ports:
      upper_pivot: {xyz: [0, 0, 0.25]}
  - {name: R4, type: revolute, axis: y, mode: dependent}
  - name: wrist
    type: link
    placement: {xyz: [0, 0, -0.25]}
    mass: 25.0
    com: [0, 0, -0.10]
    inertia: {ixx: 0.30, iyy: 0.30, izz: 0.20}
    ports:
      rod_pivot: {xyz: [0, 0, 0.25]}
  - {name: R5, type: revolute, axis: z, limits: {lower: -6.28, upper: 6.28, velocity: 5.0, effort: 1500}}
  - name: flange
    type: link
    mass: 8.0
    com: [0, 0, -0.05]
    inertia: {ixx: 0.05, iyy: 0.05, izz: 0.08}
  - {name: lower_rod, type: connecting_rod, mass: 10.0}
  - {name: upper_rod, type: connecting_rod, mass: 8.0}
connect:
  - [base, R1, turret, R2, lower_arm, R3, upper_arm, R4, wrist, R5, flange]
  - [lower_arm.frame_b, R6, plate]
  - [turret.rod_pivot, lower_rod.frame_a1]
  - [plate.frame_b, lower_rod.frame_a2]
  - [plate.upper_pivot, upper_rod.frame_a1]
  - [wrist.rod_pivot, upper_rod.frame_a2]
