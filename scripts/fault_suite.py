"""The randomised fault suite: seeded small scenes with faults injected between steps
(scripts/faults/faultscenes.py says which faults and which checks).

    /usr/bin/python3 scripts/fault_suite.py [--seconds 120] [--first 0] [--chunk 20] [--kinds]

runs chunks of consecutive seeds, each chunk in its own `yade` process, until the time is spent,
and prints one summary line (with --kinds, first the documented errors met, by kind). A fault or a crash is reported with its seed and the command that
reruns that scene alone:

    yade -n -j1 -x scripts/fault_suite.py --scenes SEED 1

The exit status is 1 when a fault or a crash was found.
"""
import json
import os
import subprocess
import sys
import time

# Under `yade -x` __file__ is yade's own; the script is sys.argv[0] there.
SCRIPT = os.path.abspath(sys.argv[0] if sys.argv[0].endswith('fault_suite.py') else __file__)
HERE = os.path.dirname(SCRIPT)


def runScenes(first, count):
    """Inside yade: the scenes first .. first + count - 1, one line each."""
    sys.path.insert(0, os.path.join(HERE, 'faults'))
    import faultscenes
    for seed in range(first, first + count):
        print(f'START {seed}', flush=True)
        try:
            print('SCENE ' + json.dumps(faultscenes.runScene(seed)), flush=True)
        except faultscenes.FaultFound as e:
            print(f'FAULT {seed} {e}', flush=True)


def drive(seconds, first, chunk):
    started, seed = time.perf_counter(), first
    scenes, errors, faults, crashes, kinds = 0, 0, [], [], {}
    while time.perf_counter() - started < seconds:
        command = ['yade', '-n', '-j1', '-x', SCRIPT, '--scenes', str(seed), str(chunk)]
        out = subprocess.run(command, capture_output=True, text=True, timeout=max(600, seconds))
        last = None
        for line in out.stdout.splitlines():
            if line.startswith('START '):
                last = int(line.split()[1])
            elif line.startswith('SCENE '):
                scenes += 1
                for kind in json.loads(line[6:])['errors']:
                    errors += 1
                    kinds[kind] = kinds.get(kind, 0) + 1
                last = None
            elif line.startswith('FAULT '):
                scenes += 1
                faults.append(line[6:])
                last = None
        if last is not None:  # the process died inside that scene
            crashes.append(f'{last} (exit status {out.returncode}): {out.stderr.strip().splitlines()[-1:] or ""}')
            scenes += 1
            seed = last + 1
        elif out.returncode != 0:
            crashes.append(f'{seed}..{seed + chunk - 1} (exit status {out.returncode}): {out.stderr[-500:]}')
            seed += chunk
        else:
            seed += chunk
        elapsed = time.perf_counter() - started
        print(f'  seeds {first}..{seed - 1}: {scenes} scenes, {len(faults)} faults, {len(crashes)} crashes, '
              f'{elapsed:.0f} s, about {max(0.0, seconds - elapsed):.0f} s left', file=sys.stderr, flush=True)
    if '--kinds' in sys.argv:
        for kind, count in sorted(kinds.items(), key=lambda kv: -kv[1]):
            print(f'  {count:6d}  {kind}')
    rerun = 'yade -n -j1 -x scripts/fault_suite.py --scenes {} 1'
    for f in faults:
        print(f'FAULT seed {f}\n  rerun: {rerun.format(f.split()[0])}')
    for c in crashes:
        print(f'CRASH seed {c}\n  rerun: {rerun.format(c.split()[0].split("..")[0])}')
    print(f'fault suite: {scenes} scenes (seeds {first}..{seed - 1}), {len(faults)} faults, {len(crashes)} crashes, '
          f'{errors} documented errors, {time.perf_counter() - started:.0f} s')
    return 1 if faults or crashes else 0


def option(name, default):
    return type(default)(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


if '--scenes' in sys.argv:
    k = sys.argv.index('--scenes')
    runScenes(int(sys.argv[k + 1]), int(sys.argv[k + 2]))
elif __name__ == '__main__':
    sys.exit(drive(option('--seconds', 120.0), option('--first', 0), option('--chunk', 20)))
