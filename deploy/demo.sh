#!/usr/bin/env bash
# The main job: the onboard service with the mock robot and a sample plan, dashboard on localhost.
# Installs what is missing and builds first. Stops both processes cleanly on Ctrl-C.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"

if [ "$(id -u)" -eq 0 ] || command -v sudo >/dev/null 2>&1; then
  deploy/install-deps.sh
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2

if [ ! -x build/bin/plumbline-service ]; then
  echo "demo.sh: the onboard service (plumbline-service) has not landed yet; the build and the tests"
  echo "         (deploy/test.sh) are what runs today. See README.md for the state of each part."
  exit 1
fi
exec deploy/run-demo.sh "$@"
