"""The package's layout stays readable: the engine a facade of at most 300 lines, and no module of
the package over 400."""
import glob
import os

PACKAGE = os.path.join(os.path.dirname(__file__), '..', '..', 'py', 'simplifiedfluid')


def lines(path):
    with open(path) as f:
        return sum(1 for _ in f)


def test_the_engine_is_a_facade_and_no_module_is_long():
    sizes = {os.path.relpath(p, PACKAGE): lines(p) for p in glob.glob(os.path.join(PACKAGE, '**', '*.py'), recursive=True)}
    assert sizes['engine.py'] <= 300, sizes['engine.py']
    assert {name: n for name, n in sizes.items() if n > 400} == {}
    assert len(sizes) > 25  # the glob saw the package
