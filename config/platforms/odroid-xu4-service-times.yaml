# Per-process service times of the SLAM pipeline on the ODROID-XU4, in the
# format `slam-bench --service-times` writes (version 1, docs/dse.md).
#
# DERIVED FROM THE PAPER'S FIGURES, NOT MEASURED: no XU4 was available.
#  - T: map1 runs every process on its own A15 core at 2.0 GHz and reaches
#    7.1 fps, so its bottleneck, tracking, costs 1000 / 7.1 = 140.8 ms.
#  - LI: stock ORB-SLAM2 extracts features in the tracking thread and reaches
#    4.9 fps, so LI + T = 1000 / 4.9 = 204.1 ms and LI = 63.3 ms.
#  - LM, LC, keyframe_ratio: the paper gives no per-stage figure; these are
#    plausible starting values (ORB-SLAM2 inserts a keyframe every few frames
#    on EuRoC).
# The shipped calibration (odroid-xu4-dse.yaml) frees T, LI and LM: map1's and
# stock's frame rates cannot be matched together with map3's by CPU capacity
# (docs/dse.md), so it fits them to the map3 points and reports map1/stock as
# residuals; `slam-dse predict` prints the fitted values (T 61.4, LI 52.4,
# LM 307.1 ms per keyframe).
# Replace this file with slam-bench's output measured on the board
# (`slam-bench SEQUENCE --sequential-only --service-times FILE
# --reference-capacity 1024`, docs/dse.md).
version: 1
source: derived-from-paper
reference:
  machine: "odroid-xu4 Cortex-A15 @ 2.0 GHz (derived from the paper's map1 and stock figures)"
  capacity: 1024
  freq_mhz: 2000
keyframe_ratio: 0.2
processes:
  LI: {ms_per_frame: 63.3}
  T:  {ms_per_frame: 140.8}
  LM: {ms_per_keyframe: 400.0}
  LC: {ms_per_keyframe: 60.0}
