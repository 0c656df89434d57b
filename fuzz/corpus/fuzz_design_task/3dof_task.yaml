# A design task (docs/design.md): four tool positions of a 3-dof arm (a yaw
# drive, a cube carrying a shoulder drive on its +y face, the 300 mm tube, the
# linear axis, the gripper at q = (0.3, 0.5, 0.05), (-1.0, 0.9, 0.12),
# (2.0, -0.4, 0.2), (0.8, 1.1, 0.25)), to be reached by the fewest modules of
# this inventory of models/modules_catalog.yaml:
#   modyn design models/modules_catalog.yaml models/design/3dof_task.yaml --out design3 --objective dof
base: {module: BASE_PLATE}
tool: {module: GRIPPER}
inventory: {RD60: 2, RD80: 1, LA300: 1, CUBE100: 1, OFFSET300: 1, ELBOW90: 1}
poses:
  - {xyz: [0.127398, 0.479044, 0.006172]}
  - {xyz: [0.513078, 0.107828, -0.084998]}
  - {xyz: [-0.633289, 0.014052, 0.266826]}
  - {xyz: [-0.349954, 0.529575, -0.117362]}
tolerance: {position: 1.0e-4}
ik: {restarts: 4}
