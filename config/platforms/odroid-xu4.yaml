# Platform model of the ODROID-XU4 (Samsung Exynos5422: 4x Cortex-A15 "big",
# 4x Cortex-A7 "LITTLE") for `slam-dse predict`. Format version 1 (docs/dse.md).
#
# Facts and where they come from:
#  - capacity, dyn_coeff_uw_per_mhz_v2: the kernel's exynos5422-cpus.dtsi
#    (capacity-dmips-mhz 1024 / 539, dynamic-power-coefficient 310 / 90).
#  - dvfs_volts: Hardkernel's vendor table (exynos5800.dtsi of hardkernel/linux,
#    which the XU3/XU4 device trees include). A15: 2.0 GHz 1.3125 V (mainline;
#    the vendor tree lists 1.3125 V for its 2.1 GHz entry), 1.8 1.200, 1.6 1.125,
#    1.4 1.0625, 1.2 1.050, 1.0 0.975, 0.8 0.925. A7: 1.4 and 1.2 GHz 1.250 V,
#    1.0 and 0.8 GHz 1.100 V. NOTE: 1.025 V at 0.8 GHz, quoted in issue #8, is
#    the Exynos5420 base table; the 5800 override the 5422 uses (vendor and
#    mainline alike) raises 0.8 GHz to 1.100 V, so the A7 draws the same
#    voltage at 0.8 and 1.0 GHz.
#  - static_power_w: the board at the wall idles near 3.9 W.
#  - dyn_scale: wall watts per kernel-energy-model watt. The energy model is
#    for relative decisions; 12.6 W at the wall with four A15 busy at 2.0 GHz
#    means (12.6 - 3.9) / 4 = 2.18 W per core against the model's
#    310e-6 * 2000 * 1.3125^2 = 1.07 W, hence 2.04 for the A15. The A7's scale
#    has no such anchor and starts at 1.
#  - mem_fraction: the share of a process's reference time that does not
#    scale with core frequency. No published figure: a calibration parameter.
# Values marked (fit) are the starting points of the calibration in
# odroid-xu4-dse.yaml; `slam-dse predict` fits them and prints the fitted values
# with every residual (docs/dse.md).
version: 1
name: odroid-xu4
static_power_w: 3.9           # (fit)
core_types:
  a15:
    capacity: 1024
    mem_fraction: 0.2           # (fit)
    dyn_coeff_uw_per_mhz_v2: 310
    dyn_scale: 2.04             # (fit)
    dvfs_volts: {800: 0.925, 1000: 0.975, 1200: 1.050, 1400: 1.0625, 1600: 1.125, 1800: 1.200, 2000: 1.3125}
  a7:
    capacity: 539               # kept fixed by the shipped fit (docs/dse.md)
    mem_fraction: 0.2           # (fit)
    dyn_coeff_uw_per_mhz_v2: 90
    dyn_scale: 1.0              # (fit)
    dvfs_volts: {800: 1.100, 1000: 1.100, 1200: 1.250, 1400: 1.250}
clusters:
  # cpufreq_policy: directory under <sysfs>/devices/system/cpu/cpufreq/
  big:    {core_type: a15, cpus: [4, 5, 6, 7], cpufreq_policy: policy4}
  little: {core_type: a7,  cpus: [0, 1, 2, 3], cpufreq_policy: policy0}
