#!/usr/bin/env bash
# A fresh Debian 12 machine to a working engine: packages, build, the Debian package
# yade-simplifiedfluid installed with apt (remove it with `apt-get remove yade-simplifiedfluid`),
# then the main example (a settling sphere against its analytic terminal velocity).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
(cd build && rm -f yade-simplifiedfluid_*.deb && cpack -G DEB >/dev/null)
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --reinstall ./build/yade-simplifiedfluid_*.deb >/dev/null
yade -n -x scripts/settling_sphere.py
