#!/usr/bin/env bash
# Every test: the C++ unit tests (GoogleTest via ctest), the type check of the Python package (Debian's
# mypy, mypy.ini) and the Python tests inside YADE's Python (pytest), all against the build tree.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure
mypy --config-file mypy.ini py/simplifiedfluid
SFE_PYTHONPATH="$PWD/build/py" /usr/bin/python3 -m pytest -p no:cacheprovider -W ignore::DeprecationWarning tests/python
