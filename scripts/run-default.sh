#!/usr/bin/env bash
# The main job on the bundled default scenario: modal and static analysis of the thesis' base-case
# monopile (74 m, D 8 m, t 80 mm) on three saddles at 0.2/0.5/0.8 L (data/examples/monopile-three-saddles.toml).
set -euo pipefail
cd "$(dirname "$0")/.."
SHIPCARGO_SKIP_PYTHON=1 source scripts/setup.sh
cargo build --release --quiet -p shipcargo-cli
model=${1:-data/examples/monopile-three-saddles.toml}
echo "== shipcargo modal $model --modes 6"
target/release/shipcargo modal "$model" --modes 6
echo
echo "== shipcargo static $model"
target/release/shipcargo static "$model"
