#!/usr/bin/env bash
# The whole test suite: formatting, lints, every Rust test (unit, integration, validation, CLI) and the
# Python package's pytest suite. Installs what it needs first (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== cargo test"
cargo test --workspace
echo "== docs/validation.md names existing tests"
"${PYTHON:-python3}" scripts/validation.py --check
if [ -f python/run_tests.sh ]; then
    echo "== python"
    bash python/run_tests.sh
fi
