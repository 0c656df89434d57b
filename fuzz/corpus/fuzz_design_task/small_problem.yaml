family: stewart
design: {base_radius: 0.5, platform_radius: [0.2, 0.3], base_separation: 24, platform_separation: [60, 100]}
actuators: [{name: LA, min: 0.65, max: 1.1}]
workspace:
  center: [0, 0, 0.8]
  half_extents: [0.02, 0, 0.01]
  samples: [2, 1, 2]
  orientation: {center: [0, 0, 5], half_angles: [0, 3, 10], samples: [1, 2, 2]}
limits: {max_condition: 100, joint_angle: 40, length_scale: 0.3}
search: {grid: 3, starts: 1, iterations: 10, tolerance: 0.01}
