name: two_branch_tree

assemblies:
  branch:
    components:
      - {name: yaw, type: revolute, axis: z, limits: {lower: -2.5, upper: 2.5, velocity: 2.0, effort: 40}}
      - name: upper
        type: link
        placement: {xyz: [0.30, 0, 0.05]}
        mass: 1.6
        com: [0.15, 0, 0.025]
        inertia: {ixx: 0.00128, iyy: 0.01264, izz: 0.01264}
      - {name: pitch, type: revolute, axis: y, limits: {lower: -2.0, upper: 2.0, velocity: 2.0, effort: 25}}
      - name: fore
        type: link
        placement: {xyz: [0.25, 0, 0]}
        mass: 1.1
        com: [0.125, 0, 0]
        inertia: {ixx: 0.00067375, iyy: 0.00606604, izz: 0.00606604}
      - {name: slide, type: prismatic, axis: x, limits: {lower: 0, upper: 0.15, velocity: 0.5, effort: 100}}
      - name: finger
        type: link
        placement: {xyz: [0.10, 0, 0]}
        mass: 0.3
        com: [0.05, 0, 0]
        inertia: {ixx: 0.00006, iyy: 0.00039, izz: 0.00039}
        ports:
          tip: {xyz: [0.12, 0, -0.02]}
    connect:
      - [yaw, upper, pitch, fore, slide, finger]
    expose: {frame_a: yaw.frame_a, frame_b: finger.frame_b, tip: finger.tip}

components:
  - {name: base, type: base}
  - {name: lift, type: prismatic, axis: z, limits: {lower: 0, upper: 0.6, velocity: 0.3, effort: 500}}
  - name: torso
    type: link
    placement: {xyz: [0, 0, 0.8]}
    mass: 12.0
    com: [0, 0, 0.4]
    inertia: {ixx: 0.8, iyy: 0.73, izz: 0.25}
    ports:
      left_shoulder: {xyz: [0, 0.2, 0.75], rpy: [0, 0, 1.5707963267948966]}
      right_shoulder: {xyz: [0, -0.2, 0.75], rpy: [0, 0, -1.5707963267948966]}
  - {name: left, type: branch}
  - {name: right, type: branch}

connect:
  - [base, lift, torso]
  - [torso.left_shoulder, left]
  - [torso.right_shoulder, right]
