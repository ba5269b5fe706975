#!/usr/bin/env bash
# clang-tidy (the checks in .clang-tidy) over the library, the CLI and the Python module, using
# build/compile_commands.json (scripts/setup.sh makes it).   usage: scripts/tidy.sh [FILES...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/compile_commands.json ] || { echo "tidy: run ./scripts/setup.sh first" >&2; exit 1; }
files=("$@")
[ ${#files[@]} -gt 0 ] || mapfile -t files < <(git ls-files 'src/*.cpp' 'apps/*.cpp' 'python/*.cpp')
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 4 clang-tidy-14 -p build --quiet
