#!/usr/bin/env bash
# Installs graspmap's dependencies from Debian 12 packages, builds it into build/ and makes
# `/usr/bin/python3 -c "import graspmap"` work (a .pth file naming build/python, docs/python.md).
# Safe to rerun: apt skips what is installed, CMake rebuilds only what changed, the .pth file is
# rewritten only when it changes. GRASPMAP_PYTHON_SITE=DIR puts the .pth file in DIR instead of
# /usr/bin/python3's site folder; GRASPMAP_PYTHON_SITE=none skips it.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libnanoflann-dev libtbb-dev libqhull-dev libyaml-cpp-dev libhdf5-dev
  libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev libembree-dev libmujoco-dev
  libgtest-dev libgmock-dev libbenchmark-dev clang-format libompl-dev libopenmpi-dev openmpi-bin
  python3-numpy python3-h5py python3-scipy python3-pytest python3-matplotlib python3-yaml python3-jsonschema
  python3-dev pybind11-dev python3-pybind11
  chromium
)

./scripts/install_packages.sh setup "${PACKAGES[@]}"
# Node.js with npm, for the viewer's bundle: Debian's `nodejs npm` where no node is installed (a
# machine whose node comes from elsewhere, e.g. NodeSource's package, has its own npm, and
# Debian's npm package conflicts with it).
if ! command -v npm >/dev/null; then
  ./scripts/install_packages.sh setup nodejs npm || echo "setup: no npm: building without the 3D viewer"
fi

# The 3D viewer's bundle (three.js, esbuild) and the browser tests' driver (playwright-core, which
# drives /usr/bin/chromium and downloads no browser), from web/package-lock.json (docs/viewer.md).
# Without them the build still works: report.html has no 3D view and `graspmap view` says why.
if command -v npm >/dev/null && { [ ! -d web/node_modules ] || [ web/package-lock.json -nt web/node_modules ]; }; then
  (cd web && npm ci --no-audit --no-fund) || echo "setup: npm ci in web/ failed: building without the 3D viewer"
fi

# A unity build (UNITY=ON, the default here: CMake compiles 8 sources as one translation unit)
# takes about a third less CPU than one file at a time (docs/development.md, "Unity build").
BUILD_TYPE="${BUILD_TYPE:-Release}"
UNITY="${UNITY:-ON}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_UNITY_BUILD="$UNITY" >/dev/null
cmake --build build -j"$(nproc)"

# The Python module (build/python/graspmap.*.so) on /usr/bin/python3's path: a .pth file in its
# site folder (/usr/local/lib/python3.X/dist-packages when writable, else the user's site folder).
site_dir="${GRASPMAP_PYTHON_SITE:-}"
if [ "$site_dir" != "none" ] && compgen -G "build/python/graspmap.*.so" >/dev/null; then
  if [ -z "$site_dir" ]; then
    site_dir=$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')
    if ! { mkdir -p "$site_dir" 2>/dev/null && [ -w "$site_dir" ]; }; then
      site_dir=$(/usr/bin/python3 -c 'import site; print(site.getusersitepackages())')
    fi
  fi
  mkdir -p "$site_dir"
  pth="$site_dir/graspmap.pth"
  line="$(pwd)/build/python"
  if [ "$(cat "$pth" 2>/dev/null)" != "$line" ]; then
    echo "$line" > "$pth"
    echo "setup: /usr/bin/python3 imports graspmap from $line ($pth)"
  fi
fi
