# A sphere shot across its rank's block of cells under yade.mpy (master + 2 workers, ghostBins 2):
# between two field updates it leaves the block its rank stores, which the binning assertion
# reports at the next field update, by the command's verbosity_level (SFE_MPI_VERBOSITY: 2 raises on every rank, 1 warns on the
# sphere's rank, 0 counts). tests/python/test_mpi.py runs it; every rank runs this script.
#   SFE_MPI_OUT=dir SFE_MPI_VERBOSITY=2 yade -n -x tests/python/mpi/shot_sphere.py
import json
import os
import warnings

from yade import mpy as mp
from yade import utils, wrapper

import simplifiedfluid as sf

OUT, VERBOSITY = os.environ['SFE_MPI_OUT'], int(os.environ['SFE_MPI_VERBOSITY'])
SHOT_SPEED = float(os.environ.get('SFE_MPI_SHOT_SPEED', '100'))  # [m/s] along x; 0: it stays
INTERVAL, STEPS = 20, 30  # field updates at iterations 0 and 20; the sphere leaves its block before 20

mat = O.materials.append(wrapper.FrictMat(density=2500))
O.bodies.append(utils.wall(-1.0, axis=2))  # the master's body, far below
for i in range(8):  # two halves of a layer of still spheres: x < 0.08 on rank 1, above on rank 2
    for j in range(5):
        b = utils.sphere((0.01 + 0.02 * i, 0.01 + 0.02 * j, 0.02), 0.004, material=mat)
        b.subdomain = 1 if i < 4 else 2
        O.bodies.append(b)
shot = utils.sphere((0.01, 0.05, 0.07), 0.004, material=mat)  # above the layer, nothing in its way
shot.subdomain = 1
shot.state.vel = (SHOT_SPEED, 0, 0)
shotId = O.bodies.append(shot)
O.engines = [wrapper.ForceResetter(),
             wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb()], label='collider'),
             wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom()],
                                     [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
             wrapper.NewtonIntegrator(gravity=(0, 0, 0), damping=0, label='newton')]
sf.enable_simplified_fluid_model(f'id fluid Schiller_Naumann fluid_viscosity 1.5e-5 fluid_density 1.2 region air cell_size_relative 2 '
                                 f'field_update_timestep {INTERVAL} nbins_comm 2 verbosity_level {VERBOSITY}',
                                 regions={'air': ((0, 0, 0), (0.32, 0.1, 0.1))}, insert=True)
O.dt = 1e-4
error = None
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter('always')
    try:
        mp.mpirun(STEPS, 3)
    except RuntimeError as e:
        error = str(e)
engine = sf.engineOf(next(e for e in O.engines if sf.engineOf(e)))
result = {'iter': O.iter, 'error': error, 'counts': engine.assertionCounts,
          'warnings': [str(w.message) for w in caught if issubclass(w.category, sf.SimplifiedFluidWarning)],
          'shotX': O.bodies[shotId].state.pos[0] if mp.rank == 1 else None}
with open(os.path.join(OUT, f'shot{mp.rank}.json'), 'w') as f:
    json.dump(result, f)
mp.comm.Barrier()
if mp.rank == 0:
    mp.disconnect()
