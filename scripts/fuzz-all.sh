#!/usr/bin/env bash
# Runs every fuzz target (docs/fuzzing.md) for SECONDS each (default 600), one after the other, and prints a
# Markdown table: runs, coverage (edges), peak memory, crashes. Needs cargo-fuzz (`cargo install cargo-fuzz`).
# Usage: scripts/fuzz-all.sh [SECONDS] [TARGET ...]
set -uo pipefail
cd "$(dirname "$0")/../fuzz"
secs=${1:-600}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(beam_model hbm_system scenario study wamit_radiation wamit_wave wamit_hydrostatics csv_table)
fi
RUSTC_BOOTSTRAP=1 cargo fuzz build -O -s none >/dev/null 2>&1 || { echo "fuzz build failed" >&2; exit 1; }
mkdir -p ../target/fuzz-logs
echo "| target | seconds | runs | coverage (edges) | peak RSS MB | crashes, timeouts, OOM |"
echo "| --- | --- | --- | --- | --- | --- |"
for t in "${targets[@]}"; do
    log=../target/fuzz-logs/$t.log
    work=../target/fuzz-corpus/$t
    mkdir -p "$work" artifacts/$t
    # new inputs go to a scratch corpus; the committed seeds are read only
    RUSTC_BOOTSTRAP=1 cargo fuzz run -O -s none "$t" "$PWD/$work" "$PWD/corpus/$t" -- \
        -max_total_time="$secs" -max_len=8192 -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
        >"$log" 2>&1
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | awk '{print $2}')
    rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | tail -1 | awk '{print $2}')
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | awk '{print $2}')
    found=$(ls artifacts/$t 2>/dev/null | wc -l)
    echo "| \`$t\` | $secs | ${runs:-?} | ${cov:-?} | ${rss:-?} | $found |"
done
