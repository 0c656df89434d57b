# A 6-SPS (Gough-Stewart) platform with six linear actuators.
# Base joint centres a_k at radius 0.50 m in the plane z = 0, at -12, 12, 108,
# 132, 228 and 252 degrees; platform joint centres b_k at radius 0.30 m in the
# platform's own z = 0 plane, at -48, 48, 72, 168, 192 and 288 degrees; leg k
# (k = 1..6) joins a_k to b_k.
# Each leg is an actuated rod legK (a universal joint at a_k, a prismatic
# actuator, a spherical joint at b_k): its coordinate legK is the leg length,
# the distance between the two joint centres. Its frame_a1 is legK_mount, at
# a_k with axes [u1 u2 d_k]: d_k the leg's home direction, u1 = z x d_k
# normalised, u2 = d_k x u1; the rod's universal joint turns about u1 and u2
# (its dependent angles legK.u1, legK.u2) and its spherical cut legK.cut joins
# the piston to the platform point b_k. The platform is a DEPENDENT
# free-flyer; the six cuts (18 constraints) determine it and the twelve
# universal-joint angles (18 dependent coordinates), solved by Newton together.
# Coordinates: leg1 .. leg6, metres. Home: platform centre 0.80 m above the
# base, axes parallel to the world's, every leg 0.8586587807083299 m (the
# assembly values). Limits 0.65 .. 1.10 m cover poses within 0.08 m and 10
# degrees of home.
# Masses (kg): platform 4.0 (a disc of radius 0.30 m, 0.02 m thick); each leg
# a cylinder of 1.2 (0.30 m long, radius 0.03 m, centre 0.15 m from a_k along
# the leg) and a piston of 0.8 (0.30 m long, radius 0.02 m, centre 0.15 m
# behind the tip), in rod axes (z along the leg). Their numbers are those of
# tests/data/yaml/stewart_explicit.yaml (the same platform, each leg written
# out joint by joint, its inertias in world axes rounded to 6 digits) turned
# into rod axes (R^T com, R^T I R), hence not round: the two models agree to
# 1e-9 (tests/test_actuated_rod.cpp).
# Frame `platform`: the platform centre, axes parallel to the world's at home.
name: stewart
components:
  - {name: base, type: base}
  - {name: leg1_mount, type: fixed, placement: {xyz: [0.4890738003669028, -0.1039558454088797, 0], rotation: [[0.3814667341048968, 0.8612339039363901, -0.3357965060595905], [-0.9243825673233695, 0.3554070535820667, -0.1385737907858843], [0, 0.3632657277732082, 0.9316855751944436]]}}
  - name: leg1
    type: actuated_rod
    assembly: 0.8586587807083299
    limits: {lower: 0.65, upper: 1.1, velocity: 0.5, effort: 2000}
    cylinder:
      mass: 1.2
      com: [0, 0, 0.15]
      inertia: {ixx: 0.009000004807041297, iyy: 0.009000005270733396, izz: 0.0005399999222253056, ixy: -1.0055720269582418e-09, ixz: -1.9170011057399715e-09, iyz: 1.3964417083615899e-09}
    piston:
      mass: 0.8
      com: [0, 0, -0.15]
      inertia: {ixx: 0.006000003569827096, iyy: 0.0060000016619194095, izz: 0.00016000276825349277, ixy: -5.213839587030914e-10, ixz: -1.1639727057397722e-09, iyz: -3.896994355250677e-09}
  - {name: leg2_mount, type: fixed, placement: {xyz: [0.4890738003669028, 0.1039558454088797, 0], rotation: [[-0.3814667341048968, 0.8612339039363901, -0.3357965060595905], [-0.9243825673233695, -0.3554070535820667, 0.1385737907858843], [0, 0.3632657277732082, 0.9316855751944436]]}}
  - name: leg2
    type: actuated_rod
    assembly: 0.8586587807083299
    limits: {lower: 0.65, upper: 1.1, velocity: 0.5, effort: 2000}
    cylinder:
      mass: 1.2
      com: [0, 0, 0.15]
      inertia: {ixx: 0.009000004807041297, iyy: 0.009000005270733396, izz: 0.0005399999222253056, ixy: 1.0055720269582418e-09, ixz: 1.9170011057399715e-09, iyz: 1.3964417083615899e-09}
    piston:
      mass: 0.8
      com: [0, 0, -0.15]
      inertia: {ixx: 0.006000003569827096, iyy: 0.0060000016619194095, izz: 0.00016000276825349277, ixy: 5.213839587030914e-10, ixz: 1.1639727057397722e-09, iyz: -3.896994355250677e-09}
  - {name: leg3_mount, type: fixed, placement: {xyz: [-0.1545084971874737, 0.4755282581475768, 0], rotation: [[0.609805419065069, -0.7384084890544418, 0.287906676149081], [0.7925511660952089, 0.5681469126183276, -0.2215214093567186], [0, 0.3632657277732083, 0.9316855751944436]]}}
  - name: leg3
    type: actuated_rod
    assembly: 0.8586587807083299
    limits: {lower: 0.65, upper: 1.1, velocity: 0.5, effort: 2000}
    cylinder:
      mass: 1.2
      com: [0, 0, 0.15]
      inertia: {ixx: 0.0089999990127709, iyy: 0.009000002990813789, izz: 0.0005399979964153098, ixy: -1.28531840729887e-09, ixz: 3.2124446107733198e-09, iyz: 4.310523960774498e-09}
    piston:
      mass: 0.8
      com: [0, 0, -0.15]
      inertia: {ixx: 0.005999999416241434, iyy: 0.005999998224270289, izz: 0.00016000035948827607, ixy: 1.1181788460349377e-09, ixz: 3.3839641041825015e-09, iyz: -1.3788222039817777e-10}
  - {name: leg4_mount, type: fixed, placement: {xyz: [-0.3345653031794291, 0.3715724127386971, 0], rotation: [[0.9912721531699655, -0.1228254148819482, 0.04788982991050954], [0.1318314012281605, 0.923553966200394, -0.3600952001426028], [0, 0.3632657277732083, 0.9316855751944436]]}}
  - name: leg4
    type: actuated_rod
    assembly: 0.8586587807083299
    limits: {lower: 0.65, upper: 1.1, velocity: 0.5, effort: 2000}
    cylinder:
      mass: 1.2
      com: [0, 0, 0.15]
      inertia: {ixx: 0.009000002396683781, iyy: 0.008999995489319576, izz: 0.0005400021139966376, ixy: -9.148471055346792e-10, ixz: -4.409263768593965e-10, iyz: 4.92664162504014e-10}
    piston:
      mass: 0.8
      com: [0, 0, -0.15]
      inertia: {ixx: 0.006000003623806987, iyy: 0.006000001330053055, izz: 0.0001600030461399548, ixy: -4.0125424989757255e-10, ixz: -7.345282891087848e-10, iyz: -4.188651314251252e-09}
  - {name: leg5_mount, type: fixed, placement: {xyz: [-0.3345653031794291, -0.3715724127386972, 0], rotation: [[-0.9912721531699656, -0.122825414881948, 0.04788982991050948], [0.1318314012281603, -0.9235539662003941, 0.3600952001426028], [0, 0.3632657277732083, 0.9316855751944436]]}}
  - name: leg5
    type: actuated_rod
    assembly: 0.8586587807083299
    limits: {lower: 0.65, upper: 1.1, velocity: 0.5, effort: 2000}
    cylinder:
      mass: 1.2
      com: [0, 0, 0.15]
      inertia: {ixx: 0.009000002396683785, iyy: 0.008999995489319578, izz: 0.0005400021139966376, ixy: 9.148471053176177e-10, ixz: 4.409263773065508e-10, iyz: 4.92664162504014e-10}
    piston:
      mass: 0.8
      com: [0, 0, -0.15]
      inertia: {ixx: 0.006000003623806989, iyy: 0.006000001330053056, izz: 0.00016000304613995476, ixy: 4.012542497298533e-10, ixz: 7.34528289458629e-10, iyz: -4.188651314251252e-09}
  - {name: leg6_mount, type: fixed, placement: {xyz: [-0.1545084971874738, -0.4755282581475768, 0], rotation: [[-0.6098054190650687, -0.738408489054442, 0.2879066761490811], [0.7925511660952093, -0.5681469126183273, 0.2215214093567184], [0, 0.3632657277732083, 0.9316855751944436]]}}
  - name: leg6
    type: actuated_rod
    assembly: 0.8586587807083299
    limits: {lower: 0.65, upper: 1.1, velocity: 0.5, effort: 2000}
    cylinder:
      mass: 1.2
      com: [0, 0, 0.15]
      inertia: {ixx: 0.008999999012770902, iyy: 0.009000002990813789, izz: 0.0005399979964153096, ixy: 1.285318406747475e-09, ixz: -3.2124446126211904e-09, iyz: 4.3105239603408174e-09}
    piston:
      mass: 0.8
      com: [0, 0, -0.15]
      inertia: {ixx: 0.005999999416241434, iyy: 0.005999998224270289, izz: 0.0001600003594882762, ixy: -1.1181788463894056e-09, ixz: -3.3839641055253043e-09, iyz: -1.378822199644969e-10}
  - {name: platform_mount, type: fixed, placement: {xyz: [0, 0, 0.8]}}
  - {name: platform_joint, type: free_flyer, mode: dependent}
  - name: platform
    type: link
    mass: 4.0
    inertia: {ixx: 0.09013333, iyy: 0.09013333, izz: 0.18}
    ports:
      joint1: {xyz: [0.2007391819076575, -0.2229434476432183, 0]}
      joint2: {xyz: [0.2007391819076575, 0.2229434476432183, 0]}
      joint3: {xyz: [0.09270509831248423, 0.285316954888546, 0]}
      joint4: {xyz: [-0.2934442802201417, 0.06237350724532779, 0]}
      joint5: {xyz: [-0.2934442802201417, -0.06237350724532785, 0]}
      joint6: {xyz: [0.09270509831248416, -0.2853169548885461, 0]}
connect:
  - [base, leg1_mount, leg1.frame_a1]
  - [base, leg2_mount, leg2.frame_a1]
  - [base, leg3_mount, leg3.frame_a1]
  - [base, leg4_mount, leg4.frame_a1]
  - [base, leg5_mount, leg5.frame_a1]
  - [base, leg6_mount, leg6.frame_a1]
  - [base, platform_mount, platform_joint, platform]
  - [platform.joint1, leg1.frame_a2]
  - [platform.joint2, leg2.frame_a2]
  - [platform.joint3, leg3.frame_a2]
  - [platform.joint4, leg4.frame_a2]
  - [platform.joint5, leg5.frame_a2]
  - [platform.joint6, leg6.frame_a2]
