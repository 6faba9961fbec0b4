#!/usr/bin/env bash
# Configures and builds into build/ (against YADE's /usr/bin/python3, whatever is on PATH).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
