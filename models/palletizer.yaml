# A 4-axis palletizing robot (in the class of 180 kg palletizers, about 3 m
# reach). The primary chain is R1 (turret, z), R2 (shoulder, y), R3 (elbow, y),
# R4 (wrist, y, dependent) and R5 (flange, z). Two coupled parallelograms keep
# the flange parallel to the ground:
#   - lower_rod ties the turret to a plate at the elbow (joint R6, dependent, on
#     the lower arm): the plate keeps the turret's orientation (R6 = -R2);
#   - upper_rod ties that plate to the wrist: the wrist keeps the plate's
#     orientation (R4 = -R2 - R3).
# Loop 1 (lower_rod) gives R6, then loop 2 (upper_rod) gives R4.
# Zero configuration: lower arm vertical, upper arm horizontal, a mid-range pose
# from which R2 and R3 move +-0.5 rad (and R1, R5 any angle) with both
# parallelograms far from their folded (singular) poses.
# Dimensions (m): shoulder 0.35 ahead of and 0.75 above the turret axis base;
# lower arm 1.25; upper arm 1.40; flange 0.25 below the wrist axis; rod pivots
# 0.30 behind the shoulder (lower parallelogram) and 0.25 above the elbow
# (upper parallelogram). Masses (kg): turret 350, lower arm 90, upper arm 70,
# plate 12, wrist 25, flange 8, rods 10 and 8 (uniform slender rods). Inertias
# about the centre of mass, from boxes and rods of those sizes.
name: palletizer
components:
  - {name: base, type: base}
  - {name: R1, type: revolute, axis: z, limits: {lower: -3.14, upper: 3.14, velocity: 2.1, effort: 9000}}
  - name: turret
    type: link
    placement: {xyz: [0.35, 0, 0.75]}          # frame_b: the shoulder axis
    mass: 350.0
    com: [0.10, 0, 0.40]
    inertia: {ixx: 38.0, iyy: 42.0, izz: 30.0}
    ports:
      rod_pivot: {xyz: [0.05, 0, 0.75]}        # 0.30 behind the shoulder
  - {name: R2, type: revolute, axis: y, limits: {lower: -0.9, upper: 0.9, velocity: 2.0, effort: 12000}}
  - name: lower_arm
    type: link
    placement: {xyz: [0, 0, 1.25]}             # frame_b: the elbow axis
    mass: 90.0
    com: [0, 0, 0.625]
    inertia: {ixx: 12.0, iyy: 12.0, izz: 0.6}
  - {name: R3, type: revolute, axis: y, limits: {lower: -0.9, upper: 0.9, velocity: 2.0, effort: 8000}}
  - name: upper_arm
    type: link
    placement: {xyz: [1.40, 0, 0]}             # frame_b: the wrist axis
    mass: 70.0
    com: [0.60, 0, 0]
    inertia: {ixx: 0.5, iyy: 11.5, izz: 11.5}
  - {name: R6, type: revolute, axis: y, mode: dependent}
  - name: plate                                # the elbow plate of both parallelograms
    type: link
    placement: {xyz: [-0.30, 0, 0]}            # frame_b: lower_rod's upper pivot
    mass: 12.0
    com: [-0.10, 0, 0.08]
    inertia: {ixx: 0.15, iyy: 0.20, izz: 0.10}
    ports:
      upper_pivot: {xyz: [0, 0, 0.25]}         # upper_rod's pivot, 0.25 above the elbow
  # R4 = -(R2 + R3): its limits are the arm's R2 + R3 stop, which keeps the
  # upper parallelogram from folding flat (at R2 + R3 = +-pi/2, inside the R2
  # and R3 limits); a simulation stops the arm there.
  - {name: R4, type: revolute, axis: y, mode: dependent, limits: {lower: -1.3, upper: 1.3}}
  - name: wrist
    type: link
    placement: {xyz: [0, 0, -0.25]}            # frame_b: the flange axis
    mass: 25.0
    com: [0, 0, -0.10]
    inertia: {ixx: 0.30, iyy: 0.30, izz: 0.20}
    ports:
      rod_pivot: {xyz: [0, 0, 0.25]}           # upper_rod's wrist pivot
  - {name: R5, type: revolute, axis: z, limits: {lower: -6.28, upper: 6.28, velocity: 5.0, effort: 1500}}
  - name: flange
    type: link
    mass: 8.0
    com: [0, 0, -0.05]
    inertia: {ixx: 0.05, iyy: 0.05, izz: 0.08}
  - {name: lower_rod, type: connecting_rod, mass: 10.0}   # length from the zero configuration (1.25)
  - {name: upper_rod, type: connecting_rod, mass: 8.0}    # (1.40)
connect:
  - [base, R1, turret, R2, lower_arm, R3, upper_arm, R4, wrist, R5, flange]
  - [lower_arm.frame_b, R6, plate]
  - [turret.rod_pivot, lower_rod.frame_a1]
  - [plate.frame_b, lower_rod.frame_a2]
  - [plate.upper_pivot, upper_rod.frame_a1]
  - [wrist.rod_pivot, upper_rod.frame_a2]
