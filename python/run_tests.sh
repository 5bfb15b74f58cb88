#!/usr/bin/env bash
# Builds and installs the shipcargo Python package (maturin, release profile, through `pip install ./python`)
# and runs its pytest suite. Installs what is missing first (scripts/setup.sh). Idempotent: re-running rebuilds
# incrementally (cargo reuses the workspace's target/ directory) and reinstalls.
#
# Needs: a Rust toolchain and Python >= 3.9 with pip; on Debian, scripts/setup.sh installs the HDF5 C library
# (libhdf5-dev, pkg-config) and the Python packages when they are missing.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
PY="${PYTHON:-python3}"

# The project's one list of what to install (apt: libhdf5-dev, pkg-config; pip: maturin, numpy, h5py, ...).
source "$here/../scripts/setup.sh"

echo "python/run_tests.sh: building and installing shipcargo (maturin, release)"
# --no-build-isolation: use the maturin installed above instead of fetching one per build.
"$PY" -m pip install -q --no-build-isolation --force-reinstall --no-deps "$here"

# Run from outside the source tree so that the installed package (with its compiled _core) is imported.
cd "$here/tests"
exec "$PY" -m pytest -q -p no:cacheprovider "$@" .
