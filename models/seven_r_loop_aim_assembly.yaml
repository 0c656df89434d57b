# A spatial single-loop parallel mechanism from modules (docs/modular.md#closed-loops):
# seven revolute drives RJ in a ring through six bent links, from port 1 of the base
# bracket back to its port 2. The joint axes are in general position, so the loop has
# 7 - 6 = 1 degree of freedom: j1 is actuated, j2 to j7 are dependent (six coordinates
# for the six constraints of the rigid cut). The kinematic graph's spanning tree is the
# chain plate -j1- l1 - ... - l6; j7 closes the cycle: it hangs from the plate's port 2
# and the rigid cut joint 'j7_cut' ties its output ('j7_output.cut') to port 2 of l6.
# The loop closes with every joint at 0 (the bracket's port 2 was computed for that);
# the dependent joints' assembly values (all 0) pick that branch.
name: seven_r_loop
catalog: seven_r_loop_catalog.yaml
base: plate
links:
  - {name: plate, module: BRACKET}
  - {name: l1, module: BENT1}
  - {name: l2, module: BENT2}
  - {name: l3, module: BENT3}
  - {name: l4, module: BENT4}
  - {name: l5, module: BENT5}
  - {name: l6, module: BENT6}
joints:
  - {name: j1, module: RJ}
  - {name: j2, module: RJ, mode: dependent, assembly: 0}
  - {name: j3, module: RJ, mode: dependent, assembly: 0}
  - {name: j4, module: RJ, mode: dependent, assembly: 0}
  - {name: j5, module: RJ, mode: dependent, assembly: 0}
  - {name: j6, module: RJ, mode: dependent, assembly: 0}
  - {name: j7, module: RJ, mode: dependent, assembly: 0}
aim:
  #  j1 j2 j3 j4 j5 j6 j7
  - [1, 0, 0, 0, 0, 0, 2]   # plate: j1 on port 1, j7 (its input) on port 2
  - [1, 2, 0, 0, 0, 0, 0]   # l1
  - [0, 1, 2, 0, 0, 0, 0]   # l2
  - [0, 0, 1, 2, 0, 0, 0]   # l3
  - [0, 0, 0, 1, 2, 0, 0]   # l4
  - [0, 0, 0, 0, 1, 2, 0]   # l5
  - [0, 0, 0, 0, 0, 1, 2]   # l6: j6 on port 1, j7's output on port 2
