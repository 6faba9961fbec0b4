"""The engine under YADE's MPI mode: a settling column run serially and with yade.mpy on 3 ranks
(master + 2 workers) gives the same fields and drag (tests/python/mpi/settling_column.py)."""
import json
import os
import subprocess

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, 'mpi', 'settling_column.py')


def runColumn(tmp_path, np_, interval=1, mode='owners', integration='explicit', steps=50, mesh='none', presteps=0, flowModel='level',
              solver='auto', fields='cell'):
    env = dict(os.environ, SFE_MPI_OUT=str(tmp_path), SFE_MPI_NP=str(np_), SFE_MPI_STEPS=str(steps), SFE_MPI_INTERVAL=str(interval),
               SFE_MPI_MODE=mode, SFE_MPI_INTEGRATION=integration, SFE_MPI_MESH=mesh, SFE_MPI_PRESTEPS=str(presteps), SFE_MPI_FLOW=flowModel,
               SFE_MPI_SOLVER=solver, SFE_MPI_FIELDS=fields,
               PYTHONPATH=os.environ['SFE_PYTHONPATH'],
               # OpenMPI as root, and more ranks than the 2 cores of CI
               OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1', OMPI_MCA_rmaps_base_oversubscribe='1')
    run = subprocess.run(['yade', '-n', '-j1', '-x', SCRIPT], env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    load = lambda name: json.load(open(tmp_path / name))
    return load('serial.json'), [load(f'rank{r}.json') for r in range(np_)]


def relativeDifference(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.abs(a - b).max() / max(np.abs(b).max(), 1e-300)


@pytest.mark.parametrize('mode, interval, integration, mesh, flowModel, solver, fields', [
    ('owners', 1, 'explicit', 'none', 'level', 'auto', 'cell'), ('owners', 5, 'explicit', 'none', 'level', 'auto', 'cell'),
    ('owners', 1, 'implicit', 'none', 'level', 'auto', 'cell'), ('decomposition', 1, 'explicit', 'none', 'level', 'auto', 'cell'),
    ('migration', 5, 'explicit', 'none', 'level', 'auto', 'cell'), ('owners', 1, 'explicit', 'plate', 'level', 'auto', 'cell'),
    ('owners', 1, 'explicit', 'closed', 'level', 'auto', 'cell'), ('owners', 1, 'explicit', 'none', 'pressure', 'auto', 'cell'),
    ('migration', 5, 'implicit', 'plate', 'pressure', 'auto', 'cell'), ('owners', 1, 'explicit', 'none', 'pressure', 'GAMG', 'cell'),
    ('owners', 1, 'explicit', 'none', 'pressure', 'GMG', 'cell'), ('owners', 1, 'explicit', 'none', 'level', 'auto', 'continuous'),
    ('migration', 5, 'explicit', 'none', 'level', 'auto', 'continuous'), ('owners', 1, 'explicit', 'none', 'pressure', 'auto', 'continuous')])
def test_three_ranks_give_the_serial_fields_and_drag(tmp_path, mode, interval, integration, mesh, flowModel, solver, fields):
    """owners: set by the script; decomposition: mpy.DOMAIN_DECOMPOSITION; migration: bodies cross
    between the workers and mpy reallocates them (REALLOCATE_FREQUENCY = 1); mesh: a rising plate of
    facets on the master drives the flow (sourceMesh), or a rising closed box whose interior leaves
    the effective volumes (volumeCorrection), which the master shares on the halo. In the pressure
    model every rank stores the whole grid, exchanges its sums with the others and solves it; rank 0
    owns every cell; with pressureSolver='GAMG' or 'GMG' PETSc starts on each rank beside mpy's MPI and solves there.
    fields='continuous': the fluid velocity interpolated and the finer void fraction, whose sums the
    ranks complete on the finer cells of their blocks' overlaps."""
    pressure, continuous = flowModel == 'pressure', fields == 'continuous'
    serial, ranks = runColumn(tmp_path, 3, interval, mode, integration, mesh=mesh, flowModel=flowModel, solver=solver, fields=fields)
    # The ranks add the finer cells' sums on their overlaps in another order than the serial run
    # (forces 1e-16 apart at first); once spheres migrate, the contacts amplify that round-off
    # (measured: 1e-16 up to step 31, then 1e-11 in the forces and 5e-10 in the pressure gradient).
    tolerance = 1e-8 if continuous and mode == 'migration' else 1e-10
    assert all(len(serial) == len(r) >= 45 and [s['iter'] for s in serial] == [m['iter'] for m in r] for r in ranks)
    assert all(m['hosted'] for r in ranks for m in r), 'on every rank O.engines holds the engine from the first step on'
    for k, s in enumerate(serial):
        # Each rank holds complete fields on the cells it owns (halo exchange); every cell has one owner.
        owned = np.array([r[k]['owned'] for r in ranks])
        assert (owned.sum(axis=0) == 1).all(), s['iter']
        assert all(owned[r].any() != pressure for r in (1, 2)), 'each worker owns cells (in the level model; none in the pressure model)'
        for name in ('volumeFraction', 'fluidVelocity', 'particleVelocity', 'meshFraction', 'effectiveVolume'):
            fields = np.array([r[k][name] for r in ranks])
            merged = np.choose(owned.argmax(axis=0).reshape(owned.shape[1:2] + (1,) * (fields.ndim - 2)), fields)
            assert relativeDifference(merged, s[name]) < tolerance, (name, s['iter'])
        for r in ranks:  # every level balances mass in the MPI run, summed over the ranks (so the same on each)
            # (to round-off in the level model; to the solve's 1e-10 of its right-hand side in the pressure model)
            assert np.abs(r[k]['levelResiduals']).max() < (1e-8 if pressure else 1e-10)
            # profile() and plotData() sum over the ranks: every rank has the serial run's
            for name, values in s['profile'].items():
                assert relativeDifference(r[k]['profile'][name], values) < tolerance, (name, s['iter'])
            for name in ('meanFluidVelocity', 'pressureDrop'):
                assert r[k]['plotData'][name] == pytest.approx(s['plotData'][name], rel=tolerance), (name, s['iter'])
        if pressure:  # every rank stores the whole grid, and sends its sums to each of the two others
            for r in range(3):
                sent, storedValues = ranks[r][k]['halo']
                assert storedValues == serial[k]['halo'][1] == 4 * len(s['volumeFraction']) and sent >= 2 * storedValues, (r, sent)
            continue
        for r in (1, 2):
            # Each worker stores its own block only, less than the serial run's block of all the spheres
            # (as much, once migrating spheres have spread a worker's over the column).
            sent, storedValues = ranks[r][k]['halo']
            assert storedValues < serial[k]['halo'][1] or (mode == 'migration' and storedValues == serial[k]['halo'][1]), \
                (r, storedValues, serial[k]['halo'][1])
            # The workers' blocks overlap: they exchange that halo, less than their stored cells when
            # the other worker is their only neighbour (with a mesh the master's block is one more;
            # the finer void fraction adds 8 doubles to each overlap cell's 4).
            assert 0 < sent and (mesh != 'none' or sent < storedValues * (3 if continuous else 1)), (r, sent, storedValues)
        # The master holds no particle: no halo, unless it measures a mesh, whose block it then shares.
        assert (ranks[0][k]['halo'][0] > 0) == (mesh != 'none')
    assert np.abs(np.asarray(serial[0]['volumeFraction'])).max() > 0.01
    assert (np.asarray(serial[0]['meshFraction']).max() > 0.01) == (mesh != 'none')
    if mesh == 'closed':  # the box's interior leaves the effective volume of cells that hold spheres, on both workers too
        V = np.asarray(serial[0]['effectiveVolume'])
        cut = (V < V.max() * (1 - 1e-9)) & (np.asarray(serial[0]['volumeFraction']) > 0)
        assert cut.sum() > 10
        for r in (1, 2):
            assert (np.asarray(ranks[r][0]['effectiveVolume'])[cut] < V.max() * (1 - 1e-9)).sum() > 3, r
    ownerAt = []  # per step: body -> the one rank that gave it drag
    for k in range(len(serial)):
        owners = {}
        for r, steps in enumerate(ranks):
            for body in steps[k]['forces']:
                owners.setdefault(body, []).append(r)
        assert sorted(owners) == sorted(serial[k]['forces']) and all(len(o) == 1 and o[0] > 0 for o in owners.values()), \
            'every sphere gets drag on exactly one worker, none on the master'
        ownerAt.append({body: o[0] for body, o in owners.items()})
        reference = serial[k]['forces']
        distributed = {body: f for steps in ranks for body, f in steps[k]['forces'].items()}
        ids = sorted(reference)
        F, Fs = np.array([distributed[i] for i in ids]), np.array([reference[i] for i in ids])
        assert relativeDifference(F, Fs) < tolerance, k
        assert abs(F[:, 2].sum() - Fs[:, 2].sum()) < tolerance * np.abs(Fs[:, 2]).sum()  # no drag counted twice
    moved = sum(ownerAt[0][body] != ownerAt[-1][body] for body in ownerAt[0])
    assert moved > 20 if mode == 'migration' else moved == 0  # in the migration run bodies did change ranks


@pytest.mark.parametrize('presteps', [5, 3])
def test_a_split_between_field_updates_says_how_it_differs(tmp_path, presteps):
    """mpy splits the scene after serial steps: at an update iteration nothing is said; between two
    updates every rank rebuilds its field from the state at the split and says so once."""
    runColumn(tmp_path, 3, interval=5, steps=4, presteps=presteps)
    said = [json.load(open(tmp_path / f'warnings{r}.json')) for r in range(3)]
    between = [[w for w in ws if 'between two field updates' in w] for ws in said]
    if presteps == 5:
        assert between == [[], [], []], said
        return
    for ws in between:
        assert len(ws) == 1 and 'at iteration 3' in ws[0] and 'until the update at iteration 5' in ws[0], said


SHOT = os.path.join(HERE, 'mpi', 'shot_sphere.py')


@pytest.mark.parametrize('verbosity, speed', [(2, 100), (1, 100), (0, 100), (2, 0)])
def test_a_sphere_shot_across_its_block_follows_the_verbosity(tmp_path, verbosity, speed):
    """The binning assertion under yade.mpy (2 workers, ghostBins 2): a sphere that leaves its rank's
    block between field updates is found at the next update, from one sum over the ranks. At
    verbosity 2 every rank raises at that step (none is left waiting in a collective), at 1 the
    sphere's rank warns once, at 0 it counts; a sphere that stays is never reported."""
    env = dict(os.environ, SFE_MPI_OUT=str(tmp_path), SFE_MPI_VERBOSITY=str(verbosity), SFE_MPI_SHOT_SPEED=str(speed),
               PYTHONPATH=os.environ['SFE_PYTHONPATH'], OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1',
               OMPI_MCA_rmaps_base_oversubscribe='1')
    run = subprocess.run(['yade', '-n', '-j1', '-x', SHOT], env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    ranks = [json.load(open(tmp_path / f'shot{r}.json')) for r in range(3)]
    shotX = ranks[1]['shotX']
    if not speed:
        assert shotX == 0.01 and all(r['error'] is None and r['counts'] == {} and r['warnings'] == [] for r in ranks)
        return
    left = "1 spheres (1 of this rank's) left their rank's block of cells between two field updates"
    if verbosity == 2:  # all stop at the field update of iteration 20, where it is found
        assert [r['iter'] for r in ranks] == [20, 20, 20] and shotX > 0.2
        assert all(r['error'].startswith(f"SimplifiedFluidError: rank {k}: 1 spheres") and 'raise ghostBins (now 2)' in r['error']
                   for k, r in enumerate(ranks)), ranks
        assert left in ranks[1]['error']
    else:
        assert [r['iter'] for r in ranks] == [30, 30, 30] and all(r['error'] is None for r in ranks)
        assert [r['warnings'] for r in ranks] == [[], [f'rank 1: {left}, and saw their cells as empty; raise ghostBins '
                                                        '(now 2) or lower fieldUpdateInterval (now 20)'] if verbosity == 1 else [], []]
    assert [r['counts'] for r in ranks] == [{}, {'offOwnBlock': 1}, {}]
