"""Runs the tests in YADE's own Python (/usr/bin/python3) with YADE's py directory and the
build tree's package on the path (SFE_PYTHONPATH overrides the build tree)."""
import glob
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD_PY = os.environ.get('SFE_PYTHONPATH', os.path.join(HERE, '..', '..', 'build', 'py'))
YADE_PY = sorted(glob.glob('/usr/lib/*-linux-gnu/yade-double/py'))
BUILD_PY = os.path.abspath(BUILD_PY)
os.environ['SFE_PYTHONPATH'] = BUILD_PY  # for subprocesses such as `yade -x`
sys.path[:0] = [BUILD_PY] + YADE_PY

import yade  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture
def O():
    """A fresh, empty scene (YADE has one Omega per process)."""
    omega = yade.wrapper.Omega()
    omega.reset()
    yield omega
    omega.reset()
