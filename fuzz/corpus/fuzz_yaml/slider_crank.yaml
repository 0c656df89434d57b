name: slider_crank
components:
  - {name: base, type: base}
  - {name: crank_joint, type: revolute, axis: y}
  - {name: crank, type: link, placement: {xyz: [0.1, 0, 0]}, mass: 0.5, com: [0.05, 0, 0],
     inertia: {ixx: 0.0001, iyy: 0.0005, izz: 0.0005}}
  - {name: guide, type: fixed, placement: {xyz: [0, 0, 0]}}
  - {name: slider_joint, type: prismatic, axis: x, mode: dependent}
  - {name: slider, type: link, mass: 0.3, inertia: {ixx: 0.0002, iyy: 0.0002, izz: 0.0002}}
  - {name: rod, type: connecting_rod, length: 0.3}
connect:
  - [base, crank_joint, crank, rod.frame_a1]
  - [base, guide, slider_joint, slider, rod.frame_a2]
