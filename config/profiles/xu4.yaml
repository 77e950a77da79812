# Pareto power profiles for the ODROID-XU4 (Exynos5422), as slamd's governor
# chooses among them. Format version 1 (docs/profiles.md). slam-dse writes files
# of exactly this shape; A/B/C are the paper's design-space exploration points.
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
    freq_khz: {big: 1800000, little: 1000000}
    expected_fps: 17.24
    expected_power_w: 11.70
  - name: B
    mapping: map3
    freq_khz: {big: 1800000, little: 800000}
    expected_fps: 16.70
    expected_power_w: 11.00
  - name: C
    mapping: map3
    freq_khz: {big: 1600000, little: 800000}
    expected_fps: 15.60
    expected_power_w: 9.57
