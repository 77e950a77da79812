# The paper's map3 (its fastest): Tracking and LocalMapping replicated three
# times over all eight cores.
policy: strict
defaults: {capacity: 8, wait: blocking}
processes:
  - {name: LI, type: load_images, cores: [4]}
  - {name: T, type: tracking, replicas: 3, cores: [[5], [0], [2]]}
  - {name: LM, type: local_mapping, replicas: 3, cores: [[6], [1], [3]]}
  - {name: LC, type: loop_closing, cores: [7]}
channels:
  - {from: LI.out, to: T.in, capacity: 4}
  - {from: T.out, to: LM.in}
  - {from: LM.out, to: LC.in}
