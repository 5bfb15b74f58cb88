#!/usr/bin/env bash
# The main job on the bundled default scenario (data/scenarios/base-case.toml): the thesis' base case — four
# 74 m monopiles on three saddles aboard the reference vessel, head seas, omega 0.6 rad/s, 3 m waves — two-way
# and one-way, linear and nonlinear. Prints a table like the thesis' Table 6.7 and writes the saddle-force
# figure, the JSON summaries and an HDF5 file into results/base-case/ (or the directory given as $2).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --quiet -p shipcargo-cli
scenario=${1:-data/scenarios/base-case.toml}
out=${2:-results/base-case}
"${PYTHON:-python3}" scripts/base_case.py target/release/shipcargo "$scenario" "$out"
echo
echo "Other examples: target/release/shipcargo modal data/examples/monopile-three-saddles.toml --modes 6"
echo "                target/release/shipcargo static data/examples/monopile-three-saddles.toml"
