# Power profiles for odroid-xu4, as slamd's governor chooses among them.
# Format version 1 (docs/profiles.md). Written by slam-dse (predicted) from
# config/platforms/odroid-xu4-dse.yaml (exploration and choice rule: docs/dse.md).
# Regenerate this file with
#   slam-dse predict --config config/platforms/odroid-xu4-dse.yaml --out config/profiles/xu4.yaml
# expected_fps and expected_power_w are PREDICTIONS of that file's platform
# model, its free parameters fitted to that file's calibration points (the
# residual of each is in slam-dse predict's report), not measurements of a board.
# `slam-dse measure` on the board, then `slam-dse analyze --out`, replace them
# with measured points (docs/dse.md).
version: 1
platform:
  name: odroid-xu4
  clusters:
    # cpufreq policy directory under <sysfs>/devices/system/cpu/cpufreq/
    big:    {cpus: [4, 5, 6, 7], cpufreq_policy: policy4}
    little: {cpus: [0, 1, 2, 3], cpufreq_policy: policy0}
profiles:
  - name: A
    mapping: map3          # a KPN topology under config/kpn/<mapping>.yaml
    freq_khz: {big: 2000000, little: 1000000}
    expected_fps: 18.36
    expected_power_w: 11.03
  - name: B
    mapping: map3
    freq_khz: {big: 1800000, little: 1000000}
    expected_fps: 17.33
    expected_power_w: 9.84
  - name: C
    mapping: map3
    freq_khz: {big: 1800000, little: 800000}
    expected_fps: 16.07
    expected_power_w: 9.30
