#!/usr/bin/env bash
# Installs graspmap from BUILD into a fresh prefix, builds tests/consumer against it (CMake
# package, COMPONENTS core io) and with pkg-config, checks that neither link line names MuJoCo or
# Embree, runs the consumer, and imports the installed Python module.
#   usage: tests/consumer/check.sh BUILD_DIR
set -euo pipefail
build=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null

cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" >/dev/null
link=$(grep "LINK_LIBRARIES" "$work/build/build.ninja")
if grep -Eqi "mujoco|embree" <<<"$link"; then
  echo "consumer: the CMake link line names MuJoCo or Embree: $link" >&2
  exit 1
fi
"$work/build/consumer" "$prefix/share/graspmap/grippers/robotiq-2f85.yaml" "$work/map.h5"

export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
flags=$(pkg-config --cflags --libs --static graspmap-io)
if grep -Eqi "mujoco|embree" <<<"$flags"; then
  echo "consumer: pkg-config graspmap-io names MuJoCo or Embree: $flags" >&2
  exit 1
fi
# shellcheck disable=SC2086
g++ -std=c++20 -O1 "$here/consumer.cpp" -o "$work/consumer_pc" $flags
"$work/consumer_pc" "$prefix/share/graspmap/grippers/robotiq-2f85.yaml" "$work/map_pc.h5"

# The installed CLI finds its grippers relative to itself.
"$prefix/bin/graspmap" compute "$here/../../examples/005_tomato_soup_can.obj" -g franka-hand --resolution 0.01 \
  -q -o "$work/cli.h5"
"$prefix/bin/graspmap" info "$work/cli.h5" >/dev/null
# The installed Python module (when it was built) imports and finds the installed grippers.
module=$(find "$prefix" -name 'graspmap.*.so' -path '*dist-packages*' | head -n 1)
if [ -n "$module" ]; then
  found=$(cd "$work" && PYTHONPATH=$(dirname "$module") /usr/bin/python3 -c \
    'import graspmap; print(graspmap.gripper_dir()); graspmap.load_gripper("robotiq-2f85")')
  if [ "$found" != "$prefix/share/graspmap/grippers" ]; then
    echo "consumer: the installed Python module finds its grippers in '$found'" >&2
    exit 1
  fi
fi
echo "consumer: installed package OK ($prefix)"
