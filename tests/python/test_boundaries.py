"""The boundaries between modules: no file reaches another module's underscore names (an attribute
`x._name` of anything but self or cls, or an import of `_name` from elsewhere), and the package's
public API type-checks with mypy (Debian's), as the test command also runs it."""
import glob
import os
import re
import shutil
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
SOURCES = sorted(p for folder in ('py', 'scripts', 'tests') for p in glob.glob(os.path.join(ROOT, folder, '**', '*.py'), recursive=True))
REACH = re.compile(r"\b([A-Za-z_]\w*)\._([A-Za-z]\w*)")
PRIVATE_IMPORT = re.compile(r"^\s*(?:from\s+(\S+)\s+)?import\s+(.*)$")
# Names that are other projects' own, not this one's: Python's frame API, the scene object yade.mpy
# keeps on Omega, matplotlib's suptitle (no public getter in Debian's matplotlib 3.6), and the call
# every saved engine's command holds (persistence.py), which scenes saved by any version name.
ALLOWED = {('sys', 'getframe'), ('O', 'sceneObj'), ('figure', 'suptitle'), ('engine', 'runEngine')}


def reaches(line):
    """The (owner, name) pairs of a line that reach an underscore name."""
    code = line.split('#', 1)[0] if "'" not in line and '"' not in line else line
    found = [(owner, name) for owner, name in REACH.findall(code) if owner not in ('self', 'cls') and (owner, name) not in ALLOWED]
    match = PRIVATE_IMPORT.match(code)
    if match and match.group(1) != '.':  # the package imports its own extension modules
        found += [('import', n.strip().split()[0]) for n in match.group(2).split(',') if n.strip().startswith('_')]
    return found


def test_the_rule_finds_what_it_should():
    assert reaches("    forces = engine._model.forces()") == [('engine', 'model')]
    assert reaches("from simplifiedfluid import _simplifiedfluid") == [('import', '_simplifiedfluid')]
    assert reaches("from . import _simplifiedfluid_bench as bench") == []
    assert reaches("        self._stepper.step()") == [] and reaches("frame = sys._getframe(1)") == []
    assert reaches("    x = a.__class__") == []


def test_no_file_reaches_another_modules_underscore_names():
    found = [f"{os.path.relpath(path, ROOT)}:{k}: {line.strip()}" for path in SOURCES
             for k, line in enumerate(open(path), 1) if reaches(line) and 'test_boundaries.py' not in path]
    assert not found, '\n'.join(found)


@pytest.mark.skipif(shutil.which('mypy') is None, reason='Debian mypy is not installed (scripts/install-deps.sh installs it)')
def test_the_public_api_type_checks():
    run = subprocess.run(['mypy', '--config-file', os.path.join(ROOT, 'mypy.ini'), os.path.join(ROOT, 'py', 'simplifiedfluid')],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
