name: fuzz_chain
catalog: fuzz_catalog.yaml
base: b
links:
  - {name: b, module: B}
  - {name: l1, module: L}
  - {name: e, module: E}
joints:
  - {name: j1, module: R}
  - {name: j2, module: P}
aim:
  - [2, 0]
  - [1, 2]
  - [0, 1]
