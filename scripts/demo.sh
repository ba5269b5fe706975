#!/usr/bin/env bash
# Installs, builds, and maps the bundled demo object (YCB tomato soup can) with the default
# gripper (Robotiq 2F-85): prints a summary and writes tomato_soup_can.map.h5.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./build/graspmap compute examples/005_tomato_soup_can.obj --gripper robotiq-2f85 -o tomato_soup_can.map.h5
./build/graspmap best tomato_soup_can.map.h5 -k 3
