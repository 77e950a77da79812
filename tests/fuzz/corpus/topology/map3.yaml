# The paper's map3 (its fastest): Tracking and LocalMapping replicated three
# times over all eight cores.
# serial_on: faster: tracking's ordered part (one frame at a time, whichever
# replica's turn) and the adjustment solves (one at a time at the default
# lag) run on the first replica's big core, not on the LITTLE core of
# whichever replica's turn it is; the others' extraction stays where it is.
# On a machine of equal cores nothing moves (docs/determinism.md, "What the
# fixed schedule costs").
policy: strict
defaults: {capacity: 8, wait: blocking}
processes:
  - {name: LI, type: load_images, cores: [4]}
  - {name: T, type: tracking, replicas: 3, cores: [[5], [0], [2]], serial_on: faster}
  - {name: LM, type: local_mapping, replicas: 3, cores: [[6], [1], [3]], serial_on: faster}
  - {name: LC, type: loop_closing, cores: [7]}
channels:
  - {from: LI.out, to: T.in, capacity: 4}
  - {from: T.out, to: LM.in}
  - {from: LM.out, to: LC.in}
