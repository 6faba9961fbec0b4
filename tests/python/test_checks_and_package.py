"""The regression checks in YADE's format, run by YADE's own check runner (what `yade --check`
runs), and the Debian package that installs them with the engine: its files, its dependencies,
and the package and checks working from a `dpkg -x` extraction."""
import glob
import os
import shutil
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..', '..'))
CHECKS = sorted(os.path.basename(p) for p in glob.glob(os.path.join(ROOT, 'scripts', 'checks', 'check*.py')))
PACKAGE_DIR = os.path.join(ROOT, 'py', 'simplifiedfluid')
# The package's modules as installed: every one but benchmarking.py, which drives the benchmarks'
# module (_simplifiedfluid_bench), built beside the production one and not installed.
SOURCES = sorted(os.path.relpath(p, PACKAGE_DIR) for pattern in ('*.py', 'output/*.py') for p in glob.glob(os.path.join(PACKAGE_DIR, pattern))
                 if os.path.basename(p) != 'benchmarking.py')
YADE_CHECKS = glob.glob('/usr/lib/*/yade-double/py/yade/tests/checks')[0]
DOC_DIR = '/usr/share/doc/yade-simplifiedfluid'
DOCS = sorted(os.path.basename(p) for pattern in ('*.md', '*.png') for p in glob.glob(os.path.join(ROOT, 'doc', pattern)))
EXAMPLES = sorted(os.path.basename(p) for p in glob.glob(os.path.join(ROOT, 'scripts', 'examples', '*.py')))


def buildTree():
    """The build tree the tests import (SFE_PYTHONPATH is its py/), else build/."""
    tree = os.path.dirname(os.path.normpath(os.environ.get('SFE_PYTHONPATH', '')))
    return tree if os.path.isfile(os.path.join(tree, 'CPackConfig.cmake')) else os.path.join(ROOT, 'build')


def runChecks(folder, pythonPath):
    """YADE's check runner on the scripts of folder: (return code, output)."""
    run = subprocess.run(['yade', '-n', '-x', os.path.join(ROOT, 'scripts', 'run_checks.py'), folder],
                         env=dict(os.environ, PYTHONPATH=pythonPath), capture_output=True, text=True, timeout=300)
    return run.returncode, run.stdout + run.stderr


def test_the_checks_pass_in_yades_check_runner():
    assert CHECKS == ['checkSimplifiedFluidErgun.py', 'checkSimplifiedFluidLevelBalance.py', 'checkSimplifiedFluidSaveLoad.py',
                      'checkSimplifiedFluidSettling.py']
    code, out = runChecks(os.path.join(ROOT, 'scripts', 'checks'), os.environ['SFE_PYTHONPATH'])
    assert code == 0 and '*** ALL CHECKS PASSED ***' in out, out[-3000:]
    for name in CHECKS:
        assert f'running:  {name}\nStatus:\x1b[92m success' in out, name
    assert 'Warning' not in out and 'SimplifiedFluidWarning' not in out  # quiet when they pass


def test_a_failing_check_is_reported_by_the_runner(tmp_path):
    """A check whose tolerance no run can meet raises, and the runner names it and exits with 1."""
    source = open(os.path.join(ROOT, 'scripts', 'checks', 'checkSimplifiedFluidSettling.py')).read()
    assert source.count('> 1e-3:') == 1
    (tmp_path / 'checkSimplifiedFluidSettling.py').write_text(source.replace('> 1e-3:', '> 1e-12:'))
    code, out = runChecks(str(tmp_path), os.environ['SFE_PYTHONPATH'])
    assert code == 1 and '1  tests are failed' in out and 'checkSimplifiedFluidSettling.py  failure' in out, out[-3000:]
    assert 'terminal velocity' in out and 'analytic' in out


@pytest.fixture(scope='module')
def package(tmp_path_factory):
    """The .deb that `cpack -G DEB` builds from the build tree."""
    out = tmp_path_factory.mktemp('deb')
    build = buildTree()
    run = subprocess.run(['cpack', '-G', 'DEB', '--config', os.path.join(build, 'CPackConfig.cmake'), '-B', str(out)],
                         cwd=build, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    debs = glob.glob(str(out / 'yade-simplifiedfluid_*_amd64.deb'))
    assert len(debs) == 1, os.listdir(out)
    return debs[0]


def test_the_package_holds_the_engine_and_the_checks_and_nothing_else(package):
    listed = subprocess.run(['dpkg-deb', '-c', package], capture_output=True, text=True, check=True).stdout
    files = sorted(line.split()[-1].lstrip('.') for line in listed.splitlines() if not line.startswith('d'))
    expected = sorted([f'/usr/lib/python3/dist-packages/simplifiedfluid/{n}' for n in SOURCES + ['_simplifiedfluid.so']]
                      + [f'{YADE_CHECKS}/{n}' for n in CHECKS]
                      + [f'{DOC_DIR}/{n}' for n in DOCS] + [f'{DOC_DIR}/examples/{n}' for n in EXAMPLES])
    assert files == expected
    assert 'output/vtk.py' in SOURCES and not any('bench' in f for f in files if 'dist-packages' in f)
    assert {'model.md', 'user-guide.md', 'attributes.md', 'bench-runtime-vs-error-sphere.png'} <= set(DOCS) and 'piston_tank.py' in EXAMPLES
    fields = subprocess.run(['dpkg-deb', '-f', package, 'Package', 'Depends'], capture_output=True, text=True, check=True).stdout
    assert 'Package: yade-simplifiedfluid' in fields
    depends = [d.split()[0] for d in fields.split('Depends:', 1)[1].split(',')]
    for needed in ('yade', 'python3-numpy', 'python3-vtk9', 'libboost-python1.74.0', 'libgomp1'):
        assert needed in depends, depends
    control = subprocess.run(['dpkg-deb', '-I', package], capture_output=True, text=True, check=True).stdout
    assert 'postinst' in control and 'prerm' in control  # byte-compiles on install, cleans before removal


def test_the_extracted_package_imports_and_passes_its_checks(package, tmp_path):
    subprocess.run(['dpkg', '-x', package, str(tmp_path)], check=True)
    site = str(tmp_path / 'usr' / 'lib' / 'python3' / 'dist-packages')
    where = subprocess.run(['yade', '-n', '-x', os.path.join(HERE, 'yade_scripts', 'where_is_the_engine.py')],
                           env=dict(os.environ, PYTHONPATH=site), capture_output=True, text=True, timeout=120)
    assert f'simplifiedfluid at {site}/simplifiedfluid/__init__.py, bridge native' in where.stdout, where.stdout[-2000:] + where.stderr[-2000:]
    assert f'simplifiedfluid help names {tmp_path}{DOC_DIR}/model.md' in where.stdout, where.stdout[-2000:]
    checks = str(tmp_path) + YADE_CHECKS
    assert sorted(os.listdir(checks)) == CHECKS
    code, out = runChecks(checks, site)
    assert code == 0 and '*** ALL CHECKS PASSED ***' in out, out[-3000:]
