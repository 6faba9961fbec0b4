"""The randomised fault suite (scripts/fault_suite.py) on a bounded budget: seeded scenes with
faults injected between steps, each chunk in its own yade process; no fault and no crash."""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SUITE = os.path.join(HERE, '..', '..', 'scripts', 'fault_suite.py')
BUDGET_SECONDS = 100


def test_the_fault_suite_finds_no_fault_and_no_crash():
    env = dict(os.environ, PYTHONPATH=os.environ['SFE_PYTHONPATH'])
    out = subprocess.run([sys.executable, SUITE, '--seconds', str(BUDGET_SECONDS)], env=env, capture_output=True, text=True,
                         timeout=BUDGET_SECONDS + 900)
    summary = out.stdout.strip().splitlines()[-1]
    match = re.match(r'fault suite: (\d+) scenes \(seeds 0\.\.\d+\), (\d+) faults, (\d+) crashes, (\d+) documented errors', summary)
    assert match, out.stdout[-3000:] + out.stderr[-3000:]
    scenes, faults, crashes, documented = map(int, match.groups())
    assert (faults, crashes) == (0, 0), out.stdout[-5000:]
    assert out.returncode == 0
    assert scenes >= 100 and documented > 0  # enough scenes ran, and some of them hit documented errors


def test_a_setting_refused_at_a_step_counts_as_a_fault():
    """What was accepted when it was set must not be refused at a later step: such an error is a
    fault of the suite, while an error the scene decides is documented."""
    sys.path.insert(0, os.path.join(HERE, '..', '..', 'scripts', 'faults'))
    import faultscenes
    late = faultscenes.lateSetting
    assert late(RuntimeError("ValueError: Cd: only dragLaw='constCd' reads it, and dragLaw is 'DiFelice'")) == 'Cd'
    assert late(ValueError("fieldUpdateInterval: bad numeric conversion")) == 'fieldUpdateInterval'
    assert late(RuntimeError("ValueError: inflowMask: expected a number in [0, 1] at every point of the lower face")) is None
    assert late(RuntimeError("SimplifiedFluidError: sourceMesh: 4 selects no facet in the scene")) is None
    assert late(RuntimeError("ValueError: dragIntegration='implicit' needs a positive time step")) is None
    assert faultscenes.documented(RuntimeError("ValueError: Cd: only dragLaw='constCd' reads it"))
