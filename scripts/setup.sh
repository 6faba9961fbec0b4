#!/usr/bin/env bash
# A fresh Debian 12 machine to a working engine: packages, build, install into YADE's Python,
# then the main example (a settling sphere against its analytic terminal velocity).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
cmake --install build >/dev/null
yade -n -x scripts/settling_sphere.py
