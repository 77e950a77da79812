# The paper's map1 (Table I) for the ODROID-XU4: one process per big core
# (cpu4-7 are the Cortex-A15 "big" cores, cpu0-3 the Cortex-A7 "LITTLE").
# A kpn topology (docs/kpn.md). On a machine with fewer cores use
# policy: fold (slam-bench folds by default), core c -> allowed[c mod n].
policy: strict
defaults: {capacity: 8, wait: blocking}
processes:
  - {name: LI, type: load_images, cores: [4]}
  - {name: T, type: tracking, cores: [5]}
  - {name: LM, type: local_mapping, cores: [6]}
  - {name: LC, type: loop_closing, cores: [7]}
channels:
  - {from: LI.out, to: T.in, capacity: 4}
  - {from: T.out, to: LM.in}
  - {from: LM.out, to: LC.in}
