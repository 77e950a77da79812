# The demo network mapped the way the paper maps SLAM on the ODROID-XU4
# (little cores 0-3, big cores 4-7): the source on a big core, one replica
# per remaining core set, the sink on a little core. policy: fold lets the
# same file run on a machine with fewer cores (core c -> the (c mod n)-th
# allowed core); drop it to insist on real XU4 cores.
policy: fold
defaults: {capacity: 4, wait: blocking}
processes:
  - {name: source, type: frames, cores: [4], params: {count: 1000, pixels: 4096}}
  - name: work
    type: checksum
    replicas: 3
    cores: [[5], [6], [7]]
    params: {rounds: 64}
  - {name: sink, type: collect, cores: [0]}
channels:
  - {from: source.out, to: work.in, capacity: 8, wait: spin}
  - {from: work.out, to: sink.in, capacity: 8}
