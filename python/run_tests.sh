#!/usr/bin/env bash
# Builds and installs the shipcargo Python package (maturin, release profile, through `pip install ./python`)
# and runs its pytest suite. Installs missing pip packages first. Idempotent: re-running rebuilds
# incrementally (cargo reuses the workspace's target/ directory) and reinstalls.
#
# Needs: a Rust toolchain, Python >= 3.9 with pip, and the HDF5 C library (Debian: apt-get install
# libhdf5-dev pkg-config).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
PY="${PYTHON:-python3}"

missing=()
for spec in maturin:maturin numpy:numpy h5py:h5py xarray:xarray h5netcdf:h5netcdf netCDF4:netCDF4 \
            matplotlib:matplotlib pytest:pytest; do
    mod=${spec%%:*}; pkg=${spec##*:}
    "$PY" -c "import $mod" >/dev/null 2>&1 || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "python/run_tests.sh: pip install ${missing[*]}"
    "$PY" -m pip install -q "${missing[@]}"
fi

echo "python/run_tests.sh: building and installing shipcargo (maturin, release)"
# --no-build-isolation: use the maturin installed above instead of fetching one per build.
"$PY" -m pip install -q --no-build-isolation --force-reinstall --no-deps "$here"

# Run from outside the source tree so that the installed package (with its compiled _core) is imported.
cd "$here/tests"
exec "$PY" -m pytest -q -p no:cacheprovider "$@" .
