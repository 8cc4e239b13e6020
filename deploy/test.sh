#!/usr/bin/env bash
# Installs what is missing, configures, builds Release with -j2 into build/, and runs every test through
# CTest. Exits non-zero on any failure. Options: --sanitize (ASan + UBSan build in build-sanitize/),
# any further arguments are passed to ctest (for example -L unit).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build_dir=build-sanitize
  cmake_args+=(-DPLUMBLINE_SANITIZE=ON)
fi

if [ "$(id -u)" -eq 0 ] || command -v sudo >/dev/null 2>&1; then
  deploy/install-deps.sh
else
  echo "test.sh: not root and no sudo: skipping deploy/install-deps.sh (configure names anything missing)"
fi

start=$(date +%s)
cmake -S . -B "$build_dir" -G Ninja "${cmake_args[@]}"
cmake --build "$build_dir" -j2
cd "$build_dir"
ctest --output-on-failure -j2 "$@"
echo "test.sh: build and tests took $(( $(date +%s) - start )) s"
