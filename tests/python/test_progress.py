"""Progress: one line per finished stage, with the time spent and the time left estimated from the
stages done (by their weights); and a long script printing those lines into a log (no terminal)."""
import io
import os
import re
import subprocess

import pytest

from simplifiedfluid import progress as progressModule
from simplifiedfluid.progress import Progress

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def test_lines_and_estimates(monkeypatch):
    clock = iter([0.0, 10.0, 40.0, 200.0])
    monkeypatch.setattr(progressModule.time, 'perf_counter', lambda: next(clock))
    out = io.StringIO()
    p = Progress('sweep', 3, weights=[1, 3, 6], stream=out)
    p.done('small')   # 10 s for weight 1: 9 left -> 90 s
    p.done('middle')  # 40 s for weight 4: 6 left -> 60 s
    p.done()
    assert out.getvalue().splitlines() == ['[sweep 1/3]: small (10 s so far, about 90 s left)',
                                           '[sweep 2/3]: middle (40 s so far, about 60 s left)',
                                           '[sweep 3/3] (3.3 min so far)']


def test_weights_must_match_the_stages():
    with pytest.raises(ValueError, match='2 weights for 3 stages'):
        Progress('x', 3, weights=[1, 2])


def test_an_example_reports_each_stage_into_a_log(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.environ['SFE_PYTHONPATH'])
    run = subprocess.run(['yade', '-n', '-x', 'scripts/examples/live_plot.py', '--steps', '200', '--out', str(tmp_path)], cwd=REPO,
                         env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    lines = [l for l in run.stderr.splitlines() if l.startswith('[live_plot ')]
    assert [int(re.match(r'\[live_plot (\d+)/10\]', l).group(1)) for l in lines] == list(range(1, 11))
    assert all('left)' in l for l in lines[:-1]) and 'left' not in lines[-1]
    assert re.search(r': iteration 200 \(\d+ s so far\)$', lines[-1]), lines[-1]
