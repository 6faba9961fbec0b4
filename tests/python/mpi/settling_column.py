# A dilute settling column run serially and then under yade.mpy on NP ranks (master + workers),
# written so the two runs can be compared (tests/python/test_mpi.py runs it). Every rank runs this
# script: yade.mpy spawns the workers with the same command line.
#   SFE_MPI_OUT=dir SFE_MPI_NP=3 yade -n -x tests/python/mpi/settling_column.py
# (optional: SFE_MPI_STEPS, SFE_MPI_INTERVAL, SFE_MPI_MODE, SFE_MPI_INTEGRATION, SFE_MPI_MESH,
#  SFE_MPI_PRESTEPS: serial steps before mpy splits the scene, SFE_MPI_FLOW: the flowModel)
import json
import os
import warnings

import numpy as np

from yade import mpy as mp
from yade import geom, utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid.benchmarking import haloValues, storedBlock

OUT, NP, STEPS = os.environ['SFE_MPI_OUT'], int(os.environ.get('SFE_MPI_NP', '3')), int(os.environ.get('SFE_MPI_STEPS', '50'))
INTERVAL = int(os.environ.get('SFE_MPI_INTERVAL', '1'))
PRESTEPS = int(os.environ.get('SFE_MPI_PRESTEPS', '0'))
INTEGRATION = os.environ.get('SFE_MPI_INTEGRATION', 'explicit')
# 'owners': set here by x; 'decomposition': mpy's DOMAIN_DECOMPOSITION; 'migration': owners by x,
# bodies crossing between ranks and mpy reallocating them (REALLOCATE_FREQUENCY = 1).
MODE = os.environ.get('SFE_MPI_MODE', 'owners')
# sourceMesh: 'plate', a plate of facets below the spheres, rising; 'closed', a closed box of facets
# just below them, rising, with volumeCorrection (its interior leaves the effective cell volumes).
MESH = os.environ.get('SFE_MPI_MESH', 'none')
FLOW = os.environ.get('SFE_MPI_FLOW', 'level')  # the engine's flowModel
SOLVER = os.environ.get('SFE_MPI_SOLVER', 'auto')  # its pressureSolver
# 'cell': fieldInterpolation='cell' and voidFractionRefinement=1, the cells' own values; 'continuous':
# 'trilinear' and 2 (the finer void fraction exchanged on its halo), what 'auto' chooses for DiFelice
FIELDS = os.environ.get('SFE_MPI_FIELDS', 'cell')
SIDEWAYS = 4.0 if MODE == 'migration' else 0.001  # x speed [m/s]
records = []


def record():
    """Per step: the drag of the bodies this rank owns, the fields with the cells this rank owns, and
    the level residuals (summed over the ranks, so every rank asks for them)."""
    rank = mp.rank or 0
    O = wrapper.Omega()
    fluid = next(sf.engineOf(e) for e in O.engines if sf.engineOf(e))
    # On a worker the scene arrived serialized (O.stringToScene): the engine, not its saved PyRunner, stands in O.engines.
    hosted = any(e is fluid for e in O.engines) and utils.typedEngine('SimplifiedFluidEngine') is fluid
    step = {'iter': O.iter, 'hosted': hosted, 'forces': {b.id: tuple(fluid.fluidForce(b.id)) for b in O.bodies
                                        if b is not None and isinstance(b.shape, wrapper.Sphere) and (not mp.O.splitted or b.subdomain == rank)}}
    step['volumeFraction'] = fluid.volumeFraction.ravel().tolist()
    step['fluidVelocity'] = fluid.fluidVelocity.reshape(fluid.volumeFraction.size, -1).tolist()  # (cells, 1) or, pressure, (cells, 3)
    step['particleVelocity'] = fluid.particleVelocity.reshape(-1, 3).tolist()
    step['meshFraction'] = fluid.meshFraction.ravel().tolist()
    step['effectiveVolume'] = fluid.effectiveVolume.ravel().tolist()
    step['owned'] = fluid.ownedCells.ravel().tolist()
    step['levelResiduals'] = fluid.levelResiduals().tolist()
    step['profile'] = {k: v.tolist() for k, v in fluid.profile().items()}
    step['plotData'] = fluid.plotData()
    lo, hi = storedBlock(fluid)
    step['halo'] = (haloValues(fluid), 4 * int(np.prod(np.array(hi) - lo + 1)))  # sent, and 4 per stored cell
    records.append(step)


def build():
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    O.bodies.append(utils.wall(-1.0, axis=2))  # the master's body, far below
    for i in range(6):
        for j in range(4):
            for k in range(10):
                b = utils.sphere((0.01 + 0.03 * i, 0.01 + 0.03 * j, 0.05 + 0.03 * k), 0.004 + 0.0002 * ((i + j + k) % 5), material=mat)
                b.state.vel = (SIDEWAYS * ((i * 7 + k) % 3 - 1), 0, -0.01 * ((j + k) % 4))
                O.bodies.append(b)
    # The master owns the facets (subdomain 0) and moves them; it alone measures the mesh.
    if MESH == 'plate':
        corners = [(0.02, 0.02, 0.02), (0.14, 0.02, 0.02), (0.14, 0.1, 0.02), (0.02, 0.1, 0.02)]
        facets = [utils.facet([corners[i] for i in tri], wire=False, material=mat) for tri in ((0, 1, 2), (0, 2, 3))]
    elif MESH == 'closed':  # its top shares the cells of the lowest spheres, on both workers
        facets = geom.facetBox((0.08, 0.06, 0.03), (0.06, 0.04, 0.015), wire=False, material=mat)
    else:
        facets = []
    for f in facets:
        f.groupMask = 4
        f.state.vel = (0, 0, 0.02)
        O.bodies.append(f)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.18, 0.12, 0.36)), fluidDensity=1000, fluidViscosity=1e-6,
                                     cellSizeRelative=2, inflowVelocity=0.002, buoyancy='pressureGradient', dragLaw='DiFelice',
                                     fieldUpdateInterval=INTERVAL, dragIntegration=INTEGRATION, sourceMesh=4 if facets else None,
                                     volumeCorrection=MESH == 'closed', flowModel=FLOW, pressureSolver=SOLVER,
                                     label='fluid')
    if FIELDS == 'continuous':
        fluid.set(fieldInterpolation='trilinear', voidFractionRefinement=2)
    else:
        fluid.set(fieldInterpolation='cell', voidFractionRefinement=1)
    O.engines = [wrapper.ForceResetter(),
                 wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb(), wrapper.Bo1_Facet_Aabb()],
                                               label='collider'),
                 wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom(),
                                          wrapper.Ig2_Facet_Sphere_ScGeom()],
                                         [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0, label='newton'),
                 wrapper.PyRunner(command='record()', iterPeriod=1, label='recorder')]
    O.dt = 1e-4


build()
O.saveTmp('initial')
if not mp.rank:  # the serial reference, on the master only
    O.run(STEPS, True)
    with open(os.path.join(OUT, 'serial.json'), 'w') as f:
        json.dump(records, f)
    records.clear()
    O.loadTmp('initial')
# Owners by x: rank 1 on the left, NP - 1 on the right; the master keeps the wall. (Set only now:
# NewtonIntegrator moves only the bodies of the scene's own subdomain, 0 in a serial run.)
if MODE == 'decomposition':
    mp.DOMAIN_DECOMPOSITION = True
else:
    for b in O.bodies:
        if isinstance(b.shape, wrapper.Sphere):
            b.subdomain = 1 + int(b.state.pos[0] / 0.03) * (NP - 1) // 6
if MODE == 'migration':
    mp.REALLOCATE_FREQUENCY = 1
    collider.verletDist = 0.0005  # the collider runs often, and each run may move bodies between ranks
if PRESTEPS:
    O.run(PRESTEPS, True)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter('always')
    mp.mpirun(STEPS, NP)
with open(os.path.join(OUT, f'rank{mp.rank}.json'), 'w') as f:
    json.dump(records, f)
with open(os.path.join(OUT, f'warnings{mp.rank}.json'), 'w') as f:
    json.dump([str(w.message) for w in caught if issubclass(w.category, sf.SimplifiedFluidWarning)], f)
mp.comm.Barrier()
if mp.rank == 0:
    mp.disconnect()
