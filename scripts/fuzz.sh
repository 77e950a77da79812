#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer, ASan + UBSan) and runs each fuzz
# target for a while (docs/fuzzing.md).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
# SECONDS per target (default 60); TARGETs among topology map_file
# vocabulary dataset_files daemon_config control_request camera_input dse_files
# ctl_reply
# (default all). Each run starts
# from tests/fuzz/corpus/<target>/ and keeps what it discovers in
# build/fuzz/corpus/<target>/; inputs that break a target are written to
# build/fuzz/findings/. Exits 1 when there is a finding.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
if [[ $# -gt 0 && $1 =~ ^[0-9]+$ ]]; then
    seconds=$1
    shift
fi
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(topology map_file vocabulary dataset_files daemon_config control_request camera_input dse_files ctl_reply)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

findings=build/fuzz/findings
mkdir -p "$findings"
status=0
for t in "${targets[@]}"; do
    bin=build/fuzz/tests/fuzz/fuzz_$t
    seeds=tests/fuzz/corpus/$t
    [[ -x $bin && -d $seeds ]] || { echo "fuzz.sh: no fuzz target '$t'" >&2; exit 2; }
    work=build/fuzz/corpus/$t
    mkdir -p "$work"
    echo "== $t: ${seconds} s"
    marker=$(mktemp)
    # New inputs go to the first folder (the working corpus), never to the
    # checked-in seeds.
    "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="$findings/$t-" "$work" "$seeds" 2>&1 | grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY|.*fuzz check failed)' || true
    new=$(find "$findings" -name "$t-*" -newer "$marker")
    rm -f "$marker"
    if [[ -n $new ]]; then
        echo "   findings (replay one with $bin FILE):"
        sed 's/^/     /' <<<"$new"
        status=1
    fi
done
exit $status
