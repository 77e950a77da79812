#!/usr/bin/env bash
# Writes a fake sysfs tree with the ODROID-XU4's two cpufreq policies
# (policy0 = LITTLE Cortex-A7 cpus 0-3, policy4 = big Cortex-A15 cpus 4-7),
# because the qemu guest has no cpufreq: slamd's sysfs root points here and
# the test reads back what `slamctl profile set` wrote.
#   qemu/fake-sysfs.sh <dir>
set -euo pipefail
dir=${1:?usage: fake-sysfs.sh <dir>}
policy() {  # policy <name> <cpus> <available kHz...>
    local p="$dir/devices/system/cpu/cpufreq/$1" cpus=$2
    shift 2
    mkdir -p "$p"
    echo "$cpus" >"$p/affected_cpus"
    echo "$cpus" >"$p/related_cpus"
    echo "$*" >"$p/scaling_available_frequencies"
    echo "userspace ondemand performance powersave" >"$p/scaling_available_governors"
    echo ondemand >"$p/scaling_governor"
    echo "<unsupported>" >"$p/scaling_setspeed"
    local min=$1 max=${*: -1}
    echo "$min" >"$p/cpuinfo_min_freq"
    echo "$max" >"$p/cpuinfo_max_freq"
    echo "$min" >"$p/scaling_min_freq"
    echo "$max" >"$p/scaling_max_freq"
    echo "$max" >"$p/scaling_cur_freq"
}
policy policy0 "0 1 2 3" 200000 300000 400000 500000 600000 700000 800000 900000 1000000 1100000 1200000 1300000 1400000
policy policy4 "4 5 6 7" 200000 300000 400000 500000 600000 700000 800000 900000 1000000 1100000 1200000 1300000 1400000 1500000 1600000 1700000 1800000 1900000 2000000
echo 0-7 >"$dir/devices/system/cpu/online"
