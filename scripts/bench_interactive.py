"""Steps per second of interactive `O.run()` in a real `yade` shell, with SimplifiedFluidEngine and,
in its place, YADE's HydroForceEngine, on the same loose cloud (as scripts/bench_step.py builds it).

Run with plain Python (it drives yade itself):
    /usr/bin/python3 scripts/bench_interactive.py [N] [seconds] [repeats] [--table doc/perf/bench_interactive.md]
    (default 3000 10 3; --table also writes the table for doc/performance.md)

For each repeat and each engine, interleaved, it starts `yade -j2` in a detached tmux session with
scripts/bench/interactive_scene.py, types `go()` (which calls O.run() and returns to the prompt),
lets the shell sit at its prompt for `seconds`, types `stop()`, and reads the rate the scene wrote.
The best repeat of each engine is kept, and the ratio engine / HydroForceEngine printed.
"""
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[1:1] = glob.glob('/usr/lib/*-linux-gnu/yade-double/py')  # for the table helpers (plain Python drives yade)
SCENE = os.path.join(HERE, 'bench', 'interactive_scene.py')
ENGINES = ('bare', 'hydro', 'fluid')


def tmux(*args):
    out = subprocess.run(['tmux', *args], capture_output=True, text=True)
    if out.returncode:
        raise RuntimeError(f"tmux {' '.join(args[:3])}: {out.stderr.strip()}")
    return out.stdout


def waitFor(path, seconds):
    end = time.time() + seconds
    while time.time() < end:
        if os.path.exists(path):
            return True
        time.sleep(0.2)
    return False


def rate(engine, n, seconds, folder):
    ready, result = os.path.join(folder, f'{engine}.ready'), os.path.join(folder, f'{engine}.json')
    for path in (ready, result):
        if os.path.exists(path):
            os.remove(path)
    session = f'sfe-bench-{os.getpid()}-{engine}-{time.monotonic_ns()}'  # a session still closing keeps its name a moment
    env = dict(os.environ, SFE_BENCH_ENGINE=engine, SFE_BENCH_N=str(n), SFE_BENCH_READY=ready, SFE_BENCH_RESULT=result)
    command = ' '.join(f'{k}={v}' for k, v in env.items() if k.startswith('SFE_') or k == 'PYTHONPATH') + f' yade -j2 {SCENE}'
    tmux('new-session', '-d', '-s', session, '-x', '200', '-y', '50', command)
    try:
        if not waitFor(ready, 120):
            raise RuntimeError(f'{engine}: the yade shell did not come up:\n' + tmux('capture-pane', '-p', '-t', session))
        time.sleep(1.0)  # the prompt is drawn
        tmux('send-keys', '-t', session, 'go()', 'Enter')
        time.sleep(seconds)
        tmux('send-keys', '-t', session, 'stop()', 'Enter')
        if not waitFor(result, 60):
            raise RuntimeError(f'{engine}: no result:\n' + tmux('capture-pane', '-p', '-t', session))
        time.sleep(0.2)
        with open(result) as f:
            return json.load(f)
    finally:
        subprocess.run(['tmux', 'kill-session', '-t', session], capture_output=True)


def main():
    from simplifiedfluid.benchmarking import Table, tableOption, writeFragment
    from simplifiedfluid.progress import Progress
    table = tableOption(sys.argv)
    args = [a for a in sys.argv[1:] if a not in ('--table', table)]
    n = int(float(args[0])) if len(args) > 0 else 3000
    seconds = float(args[1]) if len(args) > 1 else 10.0
    repeats = int(args[2]) if len(args) > 2 else 3
    if not shutil.which('tmux') or not shutil.which('yade'):
        sys.exit('bench_interactive: needs tmux and yade on PATH')
    folder = tempfile.mkdtemp(prefix='sfe-interactive-')
    # One idle session for the whole run keeps the tmux server up between the measured ones: a
    # server that exits with its last session refuses the next one while it shuts down.
    anchor = f'sfe-bench-{os.getpid()}-anchor'
    tmux('new-session', '-d', '-s', anchor, 'sleep 86400')
    best, ratios = {e: None for e in ENGINES}, []
    print(f'N = {n}, {seconds:g} s of O.run() at the yade prompt, {repeats} interleaved repeats', flush=True)
    progress = Progress('bench_interactive', repeats * len(ENGINES))
    for k in range(repeats):
        rates = {}
        for engine in ENGINES:
            r = rate(engine, n, seconds, folder)
            progress.done(f'repeat {k + 1} {engine:>5}: {r["stepsPerSecond"]:9.1f} steps/s ({r["steps"]} steps, stepMode {r["stepMode"]})')
            if best[engine] is None or r['stepsPerSecond'] > best[engine]['stepsPerSecond']:
                best[engine] = r
            rates[engine] = r['stepsPerSecond']
        ratios.append(rates['fluid'] / rates['hydro'])
    subprocess.run(['tmux', 'kill-session', '-t', anchor], capture_output=True)
    shutil.rmtree(folder, ignore_errors=True)
    bare, hydro, fluid = (best[e]['stepsPerSecond'] for e in ENGINES)
    # The machine's speed drifts over a run: the ratio is taken within each repeat, whose engines run
    # back to back, and the median of the repeats' ratios is kept.
    median = sorted(ratios)[len(ratios) // 2]
    result = Table(f'Steps per second of O.run() at a yade prompt, {n} spheres (the best of {repeats} interleaved repeats; the '
                   'ratio is the median of the ratios within each repeat)',
                   ('N', 'bare', 'HydroForceEngine', 'engine', 'engine / HydroForceEngine', 'ratios of the repeats'))
    result.add(str(n), f'{bare:.0f}', f'{hydro:.0f}', f'{fluid:.0f}', f'{median:.3f}', ', '.join(f'{r:.2f}' for r in ratios))
    print(result.text())
    if table:
        writeFragment(table, f'/usr/bin/python3 scripts/bench_interactive.py {n} {seconds:g} {repeats}', [result])


if __name__ == '__main__':
    main()
