"""The run-time-against-error sweep, run small through yade-batch as its README line runs it: the
errors it records are those of the physics (first order in the time step, the terminal velocity
and the hindered settling velocity of the model), and the plot script turns them into PNGs and a
table."""
import json
import os
import subprocess

import pytest

from simplifiedfluid import analytic

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
TABLE = """description         problem     cellSizeRelative  fieldUpdateInterval  dtFraction  method      integration
sphere_dt0.05       'sphere'    5                 1                    0.05        'centroid'  'explicit'
sphere_dt0.01       'sphere'    5                 1                    0.01        'centroid'  'explicit'
hindered_every10    'hindered'  5                 10                   0.2         'centroid'  'explicit'
"""


@pytest.fixture(scope='module')
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp('sweep')
    (out / 'sweep.table').write_text(TABLE)
    env = dict(os.environ, PYTHONPATH=os.environ['SFE_PYTHONPATH'], SFE_SWEEP_OUT=str(out))
    run = subprocess.run(['yade-batch', '-j', '2', '--log', str(out / '@.log'), str(out / 'sweep.table'),
                          os.path.join(REPO, 'scripts', 'bench', 'sweep.py')], cwd=out, capture_output=True, text=True, env=env, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    rows = {(r['problem'], r['dtFraction']): r for r in map(json.loads, (out / 'results.jsonl').read_text().splitlines())}
    assert len(rows) == 3, rows
    return out, rows


def test_sphere_history_error_is_first_order_in_the_time_step(sweep):
    _, rows = sweep
    coarse, fine = rows['sphere', 0.05], rows['sphere', 0.01]
    assert coarse['historyError'] / fine['historyError'] == pytest.approx(5, rel=0.1)
    assert fine['historyError'] < 3e-3
    for r in (coarse, fine):
        assert r['terminalError'] < 5e-5 and r['defaults']
    assert (coarse['steps'], fine['steps']) == (200, 1000)


def test_hindered_settling_matches_the_model_balance_and_richardson_zaki(sweep):
    _, rows = sweep
    r = rows['hindered', 0.2]
    assert r['balanceError'] < 3e-3
    # DiFelice's own balance lies 3.2% off Rowe's correlation here; the run must show that difference
    single = analytic.terminalSlip('DiFelice', 1e-4, 2500.0, 1000.0, 1e-6, 9.81)
    rz = analytic.richardsonZakiRowe(single, 1e-4, 0.2, 1e-6)
    balance = analytic.hinderedSettlingVelocity('DiFelice', 1e-4, 0.2, 2500.0, 1000.0, 1e-6, 9.81)
    assert r['richardsonZakiError'] == pytest.approx(abs(balance - rz) / rz, abs=3e-3)
    assert not r['defaults'] and r['steps'] == 200 and r['particles'] == 4 * 11 ** 3


def test_plot_script_writes_the_figures_and_the_table(sweep):
    out, rows = sweep
    run = subprocess.run(['/usr/bin/python3', os.path.join(REPO, 'scripts', 'bench', 'plot_sweep.py'), str(out / 'results.jsonl'), str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    for problem in ('sphere', 'hindered'):
        assert (out / f'bench-runtime-vs-error-{problem}.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    table = [line for line in (out / 'bench-runtime-vs-error.md').read_text().splitlines() if line.startswith('| ') and line[2].isdigit()]
    assert len(table) == len(rows)
