# Live plots the YADE way: glass beads settling onto the floor of a closed tank of water.
# yade.plot draws the history of the engine's plotData() as the run goes, and
# simplifiedfluid.plots.showProfile draws its profile() along z: the volume fraction, the fluid
# velocity and the pressure gradient.
#   In the yade shell:  yade scripts/examples/live_plot.py
#                       (the history follows the run; call showProfile(water) at the prompt at any time)
#   Headless:           yade -n -x scripts/examples/live_plot.py [--steps 6000] [--out DIR]
#                       (writes DIR/history.png and DIR/profile.png, making DIR if needed, and prints
#                       RESULT lines)
import argparse
import os
import random
import sys

from yade import O, plot, runtime, utils
from yade.wrapper import (Bo1_Sphere_Aabb, Bo1_Wall_Aabb, ForceResetter, FrictMat, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
                          InsertionSortCollider, InteractionLoop, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                          NewtonIntegrator, PyRunner)

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.plots import showProfile
from simplifiedfluid.progress import Progress

parser = argparse.ArgumentParser(prog='live_plot.py')
parser.add_argument('--steps', type=int, default=6000)
parser.add_argument('--out', default='.', help='folder of the PNG files (headless runs)')
args = parser.parse_args(sys.argv[1:])
headless = runtime.opts.nogui

O.reset()
rng = random.Random(3)
glass = O.materials.append(FrictMat(density=2500, young=1e5))  # soft: a time step that sees the beads land
O.bodies.append(utils.wall(0, axis=2, material=glass))
for _ in range(1500):
    O.bodies.append(utils.sphere((rng.uniform(0.005, 0.095), rng.uniform(0.005, 0.095), rng.uniform(0.04, 0.19)),
                                 rng.uniform(0.0012, 0.0018), material=glass))
water = SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.1, 0.2)), dragLaw='DiFelice', fluidDensity=1000, fluidViscosity=1e-6,
                              buoyancy='pressureGradient', dragIntegration='implicit', fieldUpdateInterval=5, label='water')
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                             [Law2_ScGeom_FrictPhys_CundallStrack()]),
             water, NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.2),
             PyRunner(command='addPlotData()', iterPeriod=25, initRun=True)]
O.dt = 0.5 * utils.PWaveTimeStep()


def addPlotData():
    plot.addData(t=O.time, **water.plotData())


plot.plots = {'t': ('meanFluidVelocity', None, 'pressureDrop'), 't ': ('maxLevelResidual', None, 'clippedCells')}


if not headless:
    plot.plot()  # follows the run
    O.run(args.steps)
else:
    import matplotlib
    matplotlib.use('Agg')
    stages = 10
    progress = Progress('live_plot', stages)
    for stage in range(stages):
        O.run(args.steps // stages, True)
        progress.done(f'iteration {O.iter}')
    os.makedirs(args.out, exist_ok=True)
    plot.plot(noShow=True, subPlots=True).savefig(os.path.join(args.out, 'history.png'))
    showProfile(water, os.path.join(args.out, 'profile.png'))
    data = water.plotData()
    profile = water.profile()
    print(f"RESULT maxLevelResidual {data['maxLevelResidual']:.3g}")
    print(f"RESULT pressureDrop {data['pressureDrop']:.6g}   (Pa)")
    print(f"RESULT bottomVolumeFraction {profile['volumeFraction'][0]:.4f}")
    print(f"RESULT samples {len(plot.data['t'])}")
