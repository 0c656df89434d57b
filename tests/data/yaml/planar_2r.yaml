# A planar 2R arm in the world's x-y plane (joint axes along z), for the
# singularity tests: upper arm l1 = 0.7 m, forearm l2 = 0.4 m. Frame `tip`
# (the forearm's frame_b) is the end point: p = l1 (c1, s1) + l2 (c12, s12).
name: planar_2r
components:
  - {name: base, type: base}
  - {name: j1, type: revolute, axis: z, limits: {lower: -3.14159265359, upper: 3.14159265359}}
  - name: upper
    type: link
    placement: {xyz: [0.7, 0, 0]}
    mass: 1.0
    com: [0.35, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.04, izz: 0.04}
  - {name: j2, type: revolute, axis: z, limits: {lower: -3.14159265359, upper: 3.14159265359}}
  - name: tip
    type: link
    placement: {xyz: [0.4, 0, 0]}
    mass: 0.5
    com: [0.2, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.007, izz: 0.007}
connect:
  - [base, j1, upper, j2, tip]
