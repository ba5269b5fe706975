#!/usr/bin/env bash
# Fails when a C++ file of the tree is not formatted as .clang-format says (clang-format 14).
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || command -v clang-format) || { echo "format: clang-format not found" >&2; exit 1; }
git ls-files "*.cpp" "*.hpp" | xargs "$fmt" --dry-run --Werror
echo "format: clean"
