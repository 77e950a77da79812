# kpn-demo's network: a source of frames, a replicated "tracking-like" stage
# whose replicas pass a running checksum around their ring in frame order,
# and a sink that checks the result. Cores are left to the OS here; see
# demo_pipeline_xu4.yaml for a pinned mapping.
defaults: {capacity: 4, wait: blocking}
processes:
  - {name: source, type: frames, params: {count: 1000, pixels: 4096}}
  - name: work
    type: checksum
    replicas: 3
    fan: {capacity: 2, wait: blocking}
    params: {rounds: 64}
  - {name: sink, type: collect}
channels:
  - {from: source.out, to: work.in, capacity: 8}
  - {from: work.out, to: sink.in, capacity: 8}
