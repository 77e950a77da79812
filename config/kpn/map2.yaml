# The paper's map2: Tracking and LocalMapping replicated twice; the second
# replicas on LITTLE cores 0 and 1.
policy: strict
defaults: {capacity: 8, wait: blocking}
processes:
  - {name: LI, type: load_images, cores: [4]}
  - {name: T, type: tracking, replicas: 2, cores: [[5], [0]]}
  - {name: LM, type: local_mapping, replicas: 2, cores: [[6], [1]]}
  - {name: LC, type: loop_closing, cores: [7]}
channels:
  - {from: LI.out, to: T.in, capacity: 4}
  - {from: T.out, to: LM.in}
  - {from: LM.out, to: LC.in}
