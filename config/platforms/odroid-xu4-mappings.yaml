# Process-to-core mappings of the paper's exploration (format version 1,
# docs/dse.md). LI: image loading and ORB extraction, T: tracking, LM: local
# mapping, LC: loop closing. Replicas (T2, LM2, ...) share their process's
# frames round-robin. The KPN topologies proper live in config/kpn/.
version: 1
mappings:
  # Stock ORB-SLAM2: the tracking thread extracts features itself, so LI and T
  # share a core (the published 4.9 fps is not pinned; this is the closest
  # pinned equivalent).
  stock:
    - {name: LI, cpu: 4}
    - {name: T, cpu: 4}
    - {name: LM, cpu: 5}
    - {name: LC, cpu: 6}
  map1:
    - {name: LI, cpu: 4}
    - {name: T, cpu: 5}
    - {name: LM, cpu: 6}
    - {name: LC, cpu: 7}
  map2:
    - {name: LI, cpu: 4}
    - {name: T, cpu: 5}
    - {name: LM, cpu: 6}
    - {name: LC, cpu: 7}
    - {name: T2, process: T, cpu: 0}
    - {name: LM2, process: LM, cpu: 1}
  map3:
    - {name: LI, cpu: 4}
    - {name: T, cpu: 5}
    - {name: LM, cpu: 6}
    - {name: LC, cpu: 7}
    - {name: T2, process: T, cpu: 0}
    - {name: LM2, process: LM, cpu: 1}
    - {name: T3, process: T, cpu: 2}
    - {name: LM3, process: LM, cpu: 3}
