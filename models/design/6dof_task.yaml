# A design task (docs/design.md): three tool poses (position and orientation)
# of the arm of models/modular_6dof_assembly.yaml (at q = (0.4, -0.6, 1.1,
# -0.5, 0.9, 0.3), (-1.2, -1.0, 0.7, 0.4, -0.8, 1.0), (1.0, -0.3, 0.9, 1.2,
# 0.6, -0.7)), to be reached with that arm's modules, no more of them:
#   modyn design models/modules_catalog.yaml models/design/6dof_task.yaml --out design6 --method genetic
base: {module: BASE_PLATE}
tool: {module: GRIPPER}
inventory: {RD80: 2, RD60: 4, CUBE100: 1, OFFSET300: 1, OFFSET250: 1, ELBOW90: 2}
poses:
  - {xyz: [0.550144, 0.462946, 0.008038], rpy: [-2.492922, 0.184747, -2.979322]}
  - {xyz: [0.410454, -0.526192, 0.667077], rpy: [-0.571045, 0.557881, 2.733245]}
  - {xyz: [0.026865, 0.332713, -0.062113], rpy: [1.405871, -0.673899, 0.515781]}
tolerance: {position: 1.0e-4, orientation: 1.0e-3}
limits: {max_modules: 13}
ik: {restarts: 6}
