# slam-dse configuration for the ODROID-XU4 (format version 1, docs/dse.md).
# Paths are relative to this file.
version: 1
platform: odroid-xu4.yaml
service_times: odroid-xu4-service-times.yaml
mappings: odroid-xu4-mappings.yaml

# The paper's drone: 1800 mAh 4S battery, 71 W of motors.
flight: {battery_mah: 1800, battery_v: 14.8, motor_power_w: 71}
# Tracking needs 10-20 fps; the power budget is 9-12 W.
constraints: {fps: [10, 20], power_w: [9, 12]}

# 3 mappings x 7 x 4 frequencies = 84 configurations.
explore:
  mappings: [map1, map2, map3]
  freq_mhz:
    big: [800, 1000, 1200, 1400, 1600, 1800, 2000]
    little: [800, 1000, 1200, 1400]

# The fastest Pareto point inside the box, then each next one buying at least
# min_flight_gain_s more flight time for the least frame rate.
choice: {names: [A, B, C], min_flight_gain_s: 5}

calibration:
  # The paper's published points. fps and power weigh alike (relative residuals).
  points:
    - {name: A, mapping: map3, freq_mhz: {big: 1800, little: 1000}, fps: 17.24, power_w: 11.70}
    - {name: B, mapping: map3, freq_mhz: {big: 1800, little: 800}, fps: 16.70, power_w: 11.00}
    - {name: C, mapping: map3, freq_mhz: {big: 1600, little: 800}, fps: 15.60, power_w: 9.57}
    - {name: map3-max, mapping: map3, freq_mhz: {big: 2000, little: 1400}, fps: 18.21}
    # Reported, not fitted (weight 0): with the A7 at its kernel capacity no
    # CPU-capacity model reaches both map1's 7.1 fps and map3's 18.21 fps (three
    # replicas of which two are A7 give at most 1.74x, the paper shows 2.56x);
    # fitting them anyway drives the A7 to 90 % of an A15 per clock (docs/dse.md).
    - {name: map1-max, mapping: map1, freq_mhz: {big: 2000, little: 1400}, fps: 7.1, weight: 0}
    - {name: stock-orbslam2, mapping: stock, freq_mhz: {big: 2000, little: 1400}, fps: 4.9, weight: 0}
    # Board anchors measured at the wall on the same SoC.
    - {name: idle, busy_cores: {}, power_w: 3.9}
    - {name: 4xA15-2GHz, busy_cores: {big: 4}, freq_mhz: {big: 2000}, power_w: 12.6}
  # Physical bounds: the A7 keeps its kernel capacity (539); no more than 60 %
  # of a stage's time is memory-bound; the A7's wall-power scale stays within
  # 2x of the A15's.
  free:
    - {name: static_power_w, min: 3.0, max: 5.0}
    - {name: core_types.a15.dyn_scale, min: 0.5, max: 5.0}
    - {name: core_types.a7.dyn_scale, min: 0.5, max: 4.0}
    - {name: core_types.a15.mem_fraction, min: 0.0, max: 0.6}
    - {name: core_types.a7.mem_fraction, min: 0.0, max: 0.6}
    - {name: processes.T.ms_per_frame, min: 30, max: 400}
    - {name: processes.LI.ms_per_frame, min: 5, max: 200}
    - {name: processes.LM.ms_per_keyframe, min: 20, max: 2000}

measure:
  sysfs_root: /sys
  warmup_s: 10
  duration_s: 60
  sample_interval_s: 0.5
  thermal_zones: [thermal_zone0, thermal_zone1, thermal_zone2, thermal_zone3]
  # An INA231-style hwmon sensor; alternatives:
  #   {type: hwmon_vi, current_path: .../curr1_input, voltage_path: .../in1_input}
  #   {type: command, command: "smartpower-read --watts"}
  #   {type: serial, path: /dev/ttyUSB0, column: 2}
  power: {type: hwmon, path: /sys/class/hwmon/hwmon0/power1_input}
  workload: {type: burn, iterations_per_ms: 100000, pin: true, queue_capacity: 2}
