#!/usr/bin/env bash
# Installs, builds, and maps the bundled demo object (YCB tomato soup can) with the default
# gripper (Robotiq 2F-85) standing on its base: prints a summary and writes
# out/demo/tomato_soup_can.map.h5 (out/ is git-ignored).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
mkdir -p out/demo
./build/graspmap compute examples/005_tomato_soup_can.obj --gripper robotiq-2f85 -o out/demo/tomato_soup_can.map.h5
./build/graspmap best out/demo/tomato_soup_can.map.h5 -k 3
