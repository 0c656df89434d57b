# The two-branch tree robot of models/two_branch_tree.yaml, assembled from
# models/two_branch_catalog.yaml by its AIM: a prismatic base module (the
# lifting column) carries the torso; on its ports 2 and 3 two identical
# branches of revolute (yaw), revolute (pitch) and prismatic (slide) modules.
# Joint order: lift, left_yaw, left_pitch, left_slide, right_yaw, right_pitch,
# right_slide -- that of two_branch_tree.yaml.
name: two_branch_aim
catalog: two_branch_catalog.yaml
base: base

links:
  - {name: base, module: TB_BASE}
  - {name: torso, module: TB_TORSO}
  - {name: left_upper, module: TB_UPPER}
  - {name: left_fore, module: TB_FORE}
  - {name: left_finger, module: TB_FINGER}
  - {name: right_upper, module: TB_UPPER}
  - {name: right_fore, module: TB_FORE}
  - {name: right_finger, module: TB_FINGER}

joints:
  - {name: lift, module: TB_LIFT}
  - {name: left_yaw, module: TB_YAW}
  - {name: left_pitch, module: TB_PITCH}
  - {name: left_slide, module: TB_SLIDE}
  - {name: right_yaw, module: TB_YAW}
  - {name: right_pitch, module: TB_PITCH}
  - {name: right_slide, module: TB_SLIDE}

aim:
  # lift  l_yaw l_pitch l_slide r_yaw r_pitch r_slide
  - [1,    0,    0,      0,      0,    0,      0]   # base
  - [1,    2,    0,      0,      3,    0,      0]   # torso
  - [0,    1,    2,      0,      0,    0,      0]   # left_upper
  - [0,    0,    1,      2,      0,    0,      0]   # left_fore
  - [0,    0,    0,      1,      0,    0,      0]   # left_finger
  - [0,    0,    0,      0,      1,    2,      0]   # right_upper
  - [0,    0,    0,      0,      0,    1,      2]   # right_fore
  - [0,    0,    0,      0,      0,    0,      1]   # right_finger
