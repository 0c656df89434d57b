# A 6-SPS (Gough-Stewart) platform with six linear actuators, each leg written
# out joint by joint: the fixture models/stewart.yaml (the same platform with
# six actuated rods) is checked against (tests/test_actuated_rod.cpp), and
# whose first leg tests/test_universal_joint.cpp rewrites as a universal joint.
# Base joint centres a_k at radius 0.50 m in the plane z = 0, at -12, 12, 108,
# 132, 228 and 252 degrees; platform joint centres b_k at radius 0.30 m in the
# platform's own z = 0 plane, at -48, 48, 72, 168, 192 and 288 degrees; leg k
# (k = 1..6) joins a_k to b_k.
# Each leg: a universal joint at a_k (two DEPENDENT revolute joints legK_u1,
# legK_u2 whose axes meet at a_k, both perpendicular to the leg's home
# direction d_k: u1 = z x d_k normalised, u2 = d_k x u1), then the actuator
# legK, a prismatic joint along d_k whose coordinate is the leg length (the
# distance between the two joint centres: the prismatic joint sits at a_k and
# the leg's tip is the origin of its moving body), and a spherical cut joint
# legK_top between the tip and the platform point b_k. The platform is a
# DEPENDENT free-flyer; the six cuts (18 constraints) determine it and the
# twelve universal-joint angles (18 dependent coordinates), solved by Newton
# together.
# Coordinates: leg1 .. leg6, metres. Home: platform centre 0.80 m above the
# base, axes parallel to the world's, every leg 0.8586587807083299 m (the assembly values).
# Limits 0.65 .. 1.10 m cover poses within 0.08 m and 10 degrees of home.
# Masses (kg): platform 4.0 (a disc of radius 0.30 m, 0.02 m thick); each leg
# a cylinder of 1.2 (0.30 m long, radius 0.03 m, centre 0.15 m from a_k along
# the leg, moving with the universal joint) and a piston of 0.8 (0.30 m long,
# radius 0.02 m, centre 0.15 m behind the tip); inertias about the centres of
# mass from those shapes. The axes given below are world directions: every
# frame is parallel to the world's at the home configuration.
# Frame `platform`: the platform centre, axes parallel to the world's at home.
name: stewart
components:
  - {name: base, type: base}
  - {name: leg1_mount, type: fixed, placement: {xyz: [0.4890738003669028, -0.1039558454088797, 0]}}
  - {name: leg1_u1, type: revolute, mode: dependent, axis: [0.3814667341048968, -0.9243825673233695, 0]}
  - {name: leg1_u2, type: revolute, mode: dependent, axis: [0.8612339039363901, 0.3554070535820667, 0.3632657277732082]}
  - name: leg1_cylinder
    type: link
    mass: 1.2
    com: [-0.05036947590893858, -0.02078606861788264, 0.1397528362791665]
    inertia: {ixx: 0.00804606, iyy: 0.00883755, izz: 0.0016564, ixy: -0.000393666, ixz: 0.00264677, iyz: 0.00109225}
  - {name: leg1, type: prismatic, axis: [-0.3357965060595905, -0.1385737907858843, 0.9316855751944436], assembly: 0.8586587807083299, limits: {lower: 0.65, upper: 1.10, velocity: 0.5, effort: 2000}}
  - name: leg1_piston
    type: link
    mass: 0.8
    com: [0.05036947590893858, 0.02078606861788264, -0.1397528362791665]
    inertia: {ixx: 0.00534149, iyy: 0.00588786, izz: 0.000930658, ixy: -0.00027175, ixz: 0.00182708, iyz: 0.000753986}
  - {name: leg1_top, type: cut_joint, kind: spherical}
  - {name: leg2_mount, type: fixed, placement: {xyz: [0.4890738003669028, 0.1039558454088797, 0]}}
  - {name: leg2_u1, type: revolute, mode: dependent, axis: [-0.3814667341048968, -0.9243825673233695, 0]}
  - {name: leg2_u2, type: revolute, mode: dependent, axis: [0.8612339039363901, -0.3554070535820667, 0.3632657277732082]}
  - name: leg2_cylinder
    type: link
    mass: 1.2
    com: [-0.05036947590893858, 0.02078606861788264, 0.1397528362791665]
    inertia: {ixx: 0.00804606, iyy: 0.00883755, izz: 0.0016564, ixy: 0.000393666, ixz: 0.00264677, iyz: -0.00109225}
  - {name: leg2, type: prismatic, axis: [-0.3357965060595905, 0.1385737907858843, 0.9316855751944436], assembly: 0.8586587807083299, limits: {lower: 0.65, upper: 1.10, velocity: 0.5, effort: 2000}}
  - name: leg2_piston
    type: link
    mass: 0.8
    com: [0.05036947590893858, -0.02078606861788264, -0.1397528362791665]
    inertia: {ixx: 0.00534149, iyy: 0.00588786, izz: 0.000930658, ixy: 0.00027175, ixz: 0.00182708, iyz: -0.000753986}
  - {name: leg2_top, type: cut_joint, kind: spherical}
  - {name: leg3_mount, type: fixed, placement: {xyz: [-0.1545084971874737, 0.4755282581475768, 0]}}
  - {name: leg3_u1, type: revolute, mode: dependent, axis: [0.609805419065069, 0.7925511660952089, 0]}
  - {name: leg3_u2, type: revolute, mode: dependent, axis: [-0.7384084890544418, 0.5681469126183276, 0.3632657277732083]}
  - name: leg3_cylinder
    type: link
    mass: 1.2
    com: [0.04318600142236215, -0.03322821140350778, 0.1397528362791665]
    inertia: {ixx: 0.00829875, iyy: 0.00858485, izz: 0.0016564, ixy: 0.000539558, ixz: -0.0022693, iyz: 0.00174605}
  - {name: leg3, type: prismatic, axis: [0.287906676149081, -0.2215214093567186, 0.9316855751944436], assembly: 0.8586587807083299, limits: {lower: 0.65, upper: 1.10, velocity: 0.5, effort: 2000}}
  - name: leg3_piston
    type: link
    mass: 0.8
    com: [-0.04318600142236215, 0.03322821140350778, -0.1397528362791665]
    inertia: {ixx: 0.00551592, iyy: 0.00571342, izz: 0.000930658, ixy: 0.000372461, ixz: -0.00156651, iyz: 0.00120531}
  - {name: leg3_top, type: cut_joint, kind: spherical}
  - {name: leg4_mount, type: fixed, placement: {xyz: [-0.3345653031794291, 0.3715724127386971, 0]}}
  - {name: leg4_u1, type: revolute, mode: dependent, axis: [0.9912721531699655, 0.1318314012281605, 0]}
  - {name: leg4_u2, type: revolute, mode: dependent, axis: [-0.1228254148819482, 0.923553966200394, 0.3632657277732083]}
  - name: leg4_cylinder
    type: link
    mass: 1.2
    com: [0.007183474486576432, -0.05401428002139042, 0.1397528362791665]
    inertia: {ixx: 0.0089806, iyy: 0.007903, izz: 0.0016564, ixy: 0.000145892, ixz: -0.000377471, iyz: 0.00283829}
  - {name: leg4, type: prismatic, axis: [0.04788982991050954, -0.3600952001426028, 0.9316855751944436], assembly: 0.8586587807083299, limits: {lower: 0.65, upper: 1.10, velocity: 0.5, effort: 2000}}
  - name: leg4_piston
    type: link
    mass: 0.8
    com: [-0.007183474486576432, 0.05401428002139042, -0.1397528362791665]
    inertia: {ixx: 0.00598661, iyy: 0.00524274, izz: 0.000930658, ixy: 0.00010071, ixz: -0.000260571, iyz: 0.00195929}
  - {name: leg4_top, type: cut_joint, kind: spherical}
  - {name: leg5_mount, type: fixed, placement: {xyz: [-0.3345653031794291, -0.3715724127386972, 0]}}
  - {name: leg5_u1, type: revolute, mode: dependent, axis: [-0.9912721531699656, 0.1318314012281603, 0]}
  - {name: leg5_u2, type: revolute, mode: dependent, axis: [-0.122825414881948, -0.9235539662003941, 0.3632657277732083]}
  - name: leg5_cylinder
    type: link
    mass: 1.2
    com: [0.007183474486576421, 0.05401428002139042, 0.1397528362791665]
    inertia: {ixx: 0.0089806, iyy: 0.007903, izz: 0.0016564, ixy: -0.000145892, ixz: -0.000377471, iyz: -0.00283829}
  - {name: leg5, type: prismatic, axis: [0.04788982991050948, 0.3600952001426028, 0.9316855751944436], assembly: 0.8586587807083299, limits: {lower: 0.65, upper: 1.10, velocity: 0.5, effort: 2000}}
  - name: leg5_piston
    type: link
    mass: 0.8
    com: [-0.007183474486576421, -0.05401428002139042, -0.1397528362791665]
    inertia: {ixx: 0.00598661, iyy: 0.00524274, izz: 0.000930658, ixy: -0.00010071, ixz: -0.000260571, iyz: -0.00195929}
  - {name: leg5_top, type: cut_joint, kind: spherical}
  - {name: leg6_mount, type: fixed, placement: {xyz: [-0.1545084971874738, -0.4755282581475768, 0]}}
  - {name: leg6_u1, type: revolute, mode: dependent, axis: [-0.6098054190650687, 0.7925511660952093, 0]}
  - {name: leg6_u2, type: revolute, mode: dependent, axis: [-0.738408489054442, -0.5681469126183273, 0.3632657277732083]}
  - name: leg6_cylinder
    type: link
    mass: 1.2
    com: [0.04318600142236215, 0.03322821140350776, 0.1397528362791665]
    inertia: {ixx: 0.00829875, iyy: 0.00858485, izz: 0.0016564, ixy: -0.000539558, ixz: -0.0022693, iyz: -0.00174605}
  - {name: leg6, type: prismatic, axis: [0.2879066761490811, 0.2215214093567184, 0.9316855751944436], assembly: 0.8586587807083299, limits: {lower: 0.65, upper: 1.10, velocity: 0.5, effort: 2000}}
  - name: leg6_piston
    type: link
    mass: 0.8
    com: [-0.04318600142236215, -0.03322821140350776, -0.1397528362791665]
    inertia: {ixx: 0.00551592, iyy: 0.00571342, izz: 0.000930658, ixy: -0.000372461, ixz: -0.00156651, iyz: -0.00120531}
  - {name: leg6_top, type: cut_joint, kind: spherical}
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
  - [base, leg1_mount, leg1_u1, leg1_u2, leg1_cylinder, leg1, leg1_piston]
  - [base, leg2_mount, leg2_u1, leg2_u2, leg2_cylinder, leg2, leg2_piston]
  - [base, leg3_mount, leg3_u1, leg3_u2, leg3_cylinder, leg3, leg3_piston]
  - [base, leg4_mount, leg4_u1, leg4_u2, leg4_cylinder, leg4, leg4_piston]
  - [base, leg5_mount, leg5_u1, leg5_u2, leg5_cylinder, leg5, leg5_piston]
  - [base, leg6_mount, leg6_u1, leg6_u2, leg6_cylinder, leg6, leg6_piston]
  - [base, platform_mount, platform_joint, platform]
  - [leg1_piston, leg1_top.frame_a1]
  - [platform.joint1, leg1_top.frame_a2]
  - [leg2_piston, leg2_top.frame_a1]
  - [platform.joint2, leg2_top.frame_a2]
  - [leg3_piston, leg3_top.frame_a1]
  - [platform.joint3, leg3_top.frame_a2]
  - [leg4_piston, leg4_top.frame_a1]
  - [platform.joint4, leg4_top.frame_a2]
  - [leg5_piston, leg5_top.frame_a1]
  - [platform.joint5, leg5_top.frame_a2]
  - [leg6_piston, leg6_top.frame_a1]
  - [platform.joint6, leg6_top.frame_a2]
