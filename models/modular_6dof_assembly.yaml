# A 6-DOF arm assembled from models/modules_catalog.yaml (docs/modular.md).
# A vertical yaw drive on the base plate carries a cube; on its +y face a
# shoulder drive, then two arm tubes with elbow and wrist drives whose axes
# are parallel to the shoulder's (as in the UR arms), two elbows that turn
# the last two wrist axes, and a gripper.
#
# AIM: rows are link modules, columns joint modules; an entry is the number
# of the port of the row's module that the column's joint module is attached
# to (0: not attached). The joint order of the model is j1 ... j6.
name: modular_6dof
catalog: modules_catalog.yaml
base: plate

links:
  - {name: plate, module: BASE_PLATE}
  - {name: cube, module: CUBE100}
  - {name: upper_arm, module: OFFSET300}
  - {name: forearm, module: OFFSET250}
  - {name: wrist_elbow1, module: ELBOW90}
  - {name: wrist_elbow2, module: ELBOW90}
  - {name: gripper, module: GRIPPER}

joints:
  - {name: j1, module: RD80}      # base yaw, vertical
  - {name: j2, module: RD80}      # shoulder, on the cube's +y face (port 5)
  - {name: j3, module: RD60}      # elbow
  - {name: j4, module: RD60}      # wrist 1
  - {name: j5, module: RD60}      # wrist 2
  - {name: j6, module: RD60}      # wrist 3

aim:
  #  j1 j2 j3 j4 j5 j6
  - [1, 0, 0, 0, 0, 0]   # plate
  - [1, 5, 0, 0, 0, 0]   # cube
  - [0, 1, 2, 0, 0, 0]   # upper_arm
  - [0, 0, 1, 2, 0, 0]   # forearm
  - [0, 0, 0, 1, 2, 0]   # wrist_elbow1
  - [0, 0, 0, 0, 1, 2]   # wrist_elbow2
  - [0, 0, 0, 0, 0, 1]   # gripper
