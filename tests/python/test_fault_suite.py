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
