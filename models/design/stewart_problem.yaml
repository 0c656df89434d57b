# A Gough-Stewart platform for a small positioning stage (docs/design.md#parallel-robots):
# the attachment radii and pair separations, and which of two leg modules, for
# which every pose of the box below is reachable and free of type II
# singularities with the smallest worst condition number.
#   modyn design-parallel models/design/stewart_problem.yaml --out stewart_design
family: stewart
design:
  base_radius: [0.35, 0.6]         # m
  platform_radius: [0.15, 0.4]     # m
  base_separation: [10, 60]        # deg, between the two joints of a pair
  platform_separation: [10, 110]   # deg
actuators:                         # leg modules: length between the joint centres
  - {name: LA250, min: 0.65, max: 0.90, cylinder_mass: 1.2, piston_mass: 0.8}
  - {name: LA400, min: 0.70, max: 1.10, cylinder_mass: 1.6, piston_mass: 1.0}
platform: {mass: 4.0}              # kg
workspace:
  center: [0, 0, 0.8]              # m, in the base frame
  half_extents: [0.05, 0.05, 0.04] # m
  samples: [3, 3, 3]               # per axis: the corners, the face and edge centres
  orientation:
    half_angles: [5, 5, 10]        # deg: roll, pitch, yaw
    samples: [3, 3, 3]
limits:
  max_condition: 50                # of the length-scaled Jacobian
  joint_angle: 45                  # deg, between a leg and the base's / platform's z axis
  length_scale: 0.3                # m
search: {grid: 5, starts: 3, iterations: 200, tolerance: 1e-4}
