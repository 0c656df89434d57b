# A modular planar five-bar (docs/modular.md#closed-loops): two actuated drives a1,
# a2 on the base (pivots 0.2 m apart), proximal links la, lb (0.15 m), passive
# elbows elbow_a, elbow_b, distal links lc, ld (0.2 m) joined by the passive distal
# joint `distal`, whose frame is the end effector. 2 dof. The spanning tree is the
# chain base -a1- la -elbow_a- lc -distal- ld -elbow_b- lb; a2 closes the cycle and
# is cut rigidly ('a2_cut', between 'a2_output.cut' and 'lb.p1'). A planar loop
# closed rigidly has 6 constraint rows of rank 3: three dependent joints (the
# loop closure keeps 3 rows, docs/model-format.md); tests/test_modular_cycles.cpp
# checks the distal joint against the intersection of the distal circles.
# Assembly: a1 = a2 = 0 (proximal links at 100 and 80 degrees), the distal joint
# above the base, at (0.1, 0.303) m; the elbows' assembly values are the guesses
# of that branch (the distal point on the left of the line from elbow a to elbow b).
name: five_bar
catalog: five_bar_catalog.yaml
base: base
links:
  - {name: base, module: FB_BASE}
  - {name: la, module: PROX_A}
  - {name: lb, module: PROX_B}
  - {name: lc, module: DIST_UP}
  - {name: ld, module: DIST_DOWN}
joints:
  - {name: a1, module: RJ}
  - {name: a2, module: RJ}
  - {name: elbow_a, module: PJ, mode: dependent, assembly: -0.86}
  - {name: elbow_b, module: PJ, mode: dependent, assembly: -2.29}
  - {name: distal, module: PJ, mode: dependent, assembly: -1.78}
aim:
  #  a1 a2 elbow_a elbow_b distal
  - [1, 2, 0, 0, 0]   # base
  - [1, 0, 2, 0, 0]   # la
  - [0, 1, 0, 2, 0]   # lb: a2's output on port 1, elbow_b's output on port 2
  - [0, 0, 1, 0, 2]   # lc
  - [0, 0, 0, 2, 1]   # ld: distal's output on port 1, elbow_b's input on port 2
