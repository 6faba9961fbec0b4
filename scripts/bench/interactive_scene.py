"""The scene of scripts/bench_interactive.py, run by `yade -j2` in a tmux session: a loose cloud of
SFE_BENCH_N spheres with SFE_BENCH_ENGINE ('fluid', 'hydro' or 'bare': none) in a stock DEM step. At the prompt,
go() starts O.run() and returns; stop() pauses and writes the steps per second in between."""
import json
import os
import time

from yade import O

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.benchmarking import demEngines, hydroEngine, looseCloud

n = int(os.environ['SFE_BENCH_N'])
region = looseCloud(O, n)
engine = os.environ['SFE_BENCH_ENGINE']
extra = {'hydro': lambda: hydroEngine(n, region), 'bare': lambda: None,
         'fluid': lambda: SimplifiedFluidEngine(region=region, fluidDensity=1000, fluidViscosity=1e-6)}[engine]()
O.engines = demEngines([extra] if extra is not None else [])
O.run(20, True)  # warm-up: collider, grid, the engine's patch
_start = {}


def go():
    _start.update(iteration=O.iter, time=time.perf_counter(), native=extra.stepReasons['native'] if hasattr(extra, 'stepReasons') else None)
    O.run()


def stop():
    O.pause()
    O.wait()
    seconds, steps = time.perf_counter() - _start['time'], O.iter - _start['iteration']
    mode = getattr(extra, 'stepMode', 'C++' if extra is not None else 'no engine')
    if mode == 'native':
        mode += f", {extra.stepReasons['native'] - _start['native']} native steps"
    with open(os.environ['SFE_BENCH_RESULT'] + '.tmp', 'w') as f:
        json.dump({'steps': steps, 'seconds': seconds, 'stepsPerSecond': steps / seconds, 'stepMode': mode}, f)
    os.replace(os.environ['SFE_BENCH_RESULT'] + '.tmp', os.environ['SFE_BENCH_RESULT'])


with open(os.environ['SFE_BENCH_READY'], 'w') as f:
    f.write('ready')
