# A Delta robot (three parallelograms, a translating platform).
# Base: motor axes at radius 0.20 m in the plane z = 0, arms at 0, 120 and 240
# degrees about z, each motor axis tangential, (-sin phi, cos phi, 0). Upper
# arms 0.30 m; each forearm is a parallelogram of two connecting rods 0.80 m
# long, their ends 0.04 m either side of the arm's plane along the motor axis,
# at the elbow and at the platform; platform joints at radius 0.05 m from the
# platform centre in the direction of their arm. The platform hangs below the
# base and, held by the parallelograms, keeps its orientation.
# Coordinates: motor1, motor2, motor3 (arms at 0, 120, 240 degrees), 0 with
# the upper arm horizontal pointing radially out, positive when the elbow
# goes down. The platform is a DEPENDENT free-flyer (6 coordinates) that the
# six rods determine, solved numerically; its neutral pose is the home pose,
# every motor at 0: centre sqrt(0.8^2 - 0.45^2) = 0.6614378278 m below the base.
# The branch: elbows out (the arms' default), platform below the base.
# Home (the middle of the workspace): every motor at 0.3 rad, the platform
# centre 0.759 m below the base; every point within 0.25 m of it is reachable
# within the motor limits (-1.2 .. 1.6 rad).
# Masses (kg): upper arms 0.40 (slender, centre of mass mid-arm), forearm rods
# 0.08 each (uniform slender rods), platform 0.25 (a disc of radius 0.06 m,
# 0.01 m thick); inertias about the centre of mass from those shapes.
# Frame `platform`: the platform centre, axes parallel to the world's.
name: delta
components:
  - {name: base, type: base}
  - {name: mount1, type: fixed, placement: {xyz: [0.2, 0, 0], rpy: [0, 0, 0]}}
  - {name: motor1, type: revolute, axis: y, limits: {lower: -1.2, upper: 1.6, velocity: 8.0, effort: 40}}
  - name: upper_arm1
    type: link
    placement: {xyz: [0.3, 0, 0]}            # frame_b: the elbow
    mass: 0.40
    com: [0.15, 0, 0]
    inertia: {ixx: 0.0001, iyy: 0.003, izz: 0.003}
    ports:
      elbow_a: {xyz: [0.3, 0.04, 0]}
      elbow_b: {xyz: [0.3, -0.04, 0]}
  - {name: mount2, type: fixed, placement: {xyz: [-0.1, 0.1732050807568878, 0], rpy: [0, 0, 2.0943951023931953]}}
  - {name: motor2, type: revolute, axis: y, limits: {lower: -1.2, upper: 1.6, velocity: 8.0, effort: 40}}
  - name: upper_arm2
    type: link
    placement: {xyz: [0.3, 0, 0]}            # frame_b: the elbow
    mass: 0.40
    com: [0.15, 0, 0]
    inertia: {ixx: 0.0001, iyy: 0.003, izz: 0.003}
    ports:
      elbow_a: {xyz: [0.3, 0.04, 0]}
      elbow_b: {xyz: [0.3, -0.04, 0]}
  - {name: mount3, type: fixed, placement: {xyz: [-0.1000000000000001, -0.1732050807568877, 0], rpy: [0, 0, 4.1887902047863905]}}
  - {name: motor3, type: revolute, axis: y, limits: {lower: -1.2, upper: 1.6, velocity: 8.0, effort: 40}}
  - name: upper_arm3
    type: link
    placement: {xyz: [0.3, 0, 0]}            # frame_b: the elbow
    mass: 0.40
    com: [0.15, 0, 0]
    inertia: {ixx: 0.0001, iyy: 0.003, izz: 0.003}
    ports:
      elbow_a: {xyz: [0.3, 0.04, 0]}
      elbow_b: {xyz: [0.3, -0.04, 0]}
  - {name: platform_mount, type: fixed, placement: {xyz: [0, 0, -0.6614378277661477]}}
  - {name: platform_joint, type: free_flyer, mode: dependent}
  - name: platform
    type: link
    mass: 0.25
    inertia: {ixx: 0.000227, iyy: 0.000227, izz: 0.00045}
    ports:
      joint1a: {xyz: [0.05, 0.04, 0]}
      joint1b: {xyz: [0.05, -0.04, 0]}
      joint2a: {xyz: [-0.0596410161513775, 0.0233012701892219, 0]}
      joint2b: {xyz: [0.0096410161513776, 0.0633012701892219, 0]}
      joint3a: {xyz: [0.0096410161513775, -0.0633012701892219, 0]}
      joint3b: {xyz: [-0.0596410161513776, -0.0233012701892219, 0]}
  - {name: forearm1a, type: connecting_rod, length: 0.8, mass: 0.08}
  - {name: forearm1b, type: connecting_rod, length: 0.8, mass: 0.08}
  - {name: forearm2a, type: connecting_rod, length: 0.8, mass: 0.08}
  - {name: forearm2b, type: connecting_rod, length: 0.8, mass: 0.08}
  - {name: forearm3a, type: connecting_rod, length: 0.8, mass: 0.08}
  - {name: forearm3b, type: connecting_rod, length: 0.8, mass: 0.08}
connect:
  - [base, mount1, motor1, upper_arm1]
  - [base, mount2, motor2, upper_arm2]
  - [base, mount3, motor3, upper_arm3]
  - [base, platform_mount, platform_joint, platform]
  - [upper_arm1.elbow_a, forearm1a.frame_a1]
  - [platform.joint1a, forearm1a.frame_a2]
  - [upper_arm1.elbow_b, forearm1b.frame_a1]
  - [platform.joint1b, forearm1b.frame_a2]
  - [upper_arm2.elbow_a, forearm2a.frame_a1]
  - [platform.joint2a, forearm2a.frame_a2]
  - [upper_arm2.elbow_b, forearm2b.frame_a1]
  - [platform.joint2b, forearm2b.frame_a2]
  - [upper_arm3.elbow_a, forearm3a.frame_a1]
  - [platform.joint3a, forearm3a.frame_a2]
  - [upper_arm3.elbow_b, forearm3b.frame_a1]
  - [platform.joint3b, forearm3b.frame_a2]
