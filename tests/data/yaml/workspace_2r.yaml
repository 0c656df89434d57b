# A planar 2R arm in the horizontal plane: two revolute joints about z without
# limits, links of 0.5 m and 0.3 m along x. The tip reaches the annulus
# 0.2 m <= r <= 0.8 m about the base: area pi (0.8^2 - 0.2^2) = 0.6 pi m^2.
name: workspace_2r
components:
  - {name: base, type: base}
  - {name: j1, type: revolute, axis: z}
  - {name: l1, type: link, placement: {xyz: [0.5, 0, 0]}, mass: 1.0, com: [0.25, 0, 0],
     inertia: {ixx: 0.001, iyy: 0.02, izz: 0.02}}
  - {name: j2, type: revolute, axis: z}
  - {name: l2, type: link, placement: {xyz: [0.3, 0, 0]}, mass: 0.5, com: [0.15, 0, 0],
     inertia: {ixx: 0.0005, iyy: 0.004, izz: 0.004}}
  - {name: tip, type: fixed}
connect:
  - [base, j1, l1, j2, l2, tip]
