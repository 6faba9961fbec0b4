# Where a step's time goes, with perf: the settled bed of scripts/bench_bed.py with the engine
# (SchillerNaumann, field every step), perf attached to this process for the stepping only, then the
# symbols of the engine and of the YADE functions it calls, as shares of the whole DEM step.
# Run with:  yade -n -j2 -x scripts/profile_bed.py [N] [steps]     (default 50000 150; needs perf)
import os
import subprocess
import sys
import tempfile
import time

from yade import O, pack
from yade.wrapper import (Bo1_Sphere_Aabb, ForceResetter, FrictMat, InsertionSortCollider, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                          NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine

n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 50000
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 150
RADIUS = 0.001
side = (n * (2 * RADIUS) ** 3 / 0.74 / 2) ** (1 / 3)
O.materials.append(FrictMat(density=2500, young=1e7))
O.bodies.append(pack.regularHexa(pack.inAlignedBox((0, 0, 0), (side, side, 2 * side)), RADIUS, 0))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
             SimplifiedFluidEngine(region=((0, 0, 0), (side, side, 2 * side)), fluidDensity=1000, fluidViscosity=1e-6),
             NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.2)]
O.dt = 1e-6
for _ in range(5):
    O.step()
data = os.path.join(tempfile.mkdtemp(prefix='sfe-perf-'), 'perf.data')
perf = subprocess.Popen(['perf', 'record', '-F', '2999', '-o', data, '-p', str(os.getpid())],
                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
time.sleep(1.5)  # perf attaches
start = time.perf_counter()
for _ in range(steps):
    O.step()
wall = time.perf_counter() - start
perf.send_signal(2)
perf.wait()
report = subprocess.run(['perf', 'report', '-i', data, '--sort', 'dso,symbol', '--stdio'], capture_output=True, text=True).stdout
print(f'\n{len(O.bodies)} spheres, {steps} steps, {wall / steps * 1e3:.1f} ms per step; share of all samples:')
keys = ('_simplifiedfluid', 'getStateValuesFromIds', 'Body::byId', 'BodyContainer::operator', 'force_add', 'force_get',
        'pyGetitem', 'ForceContainer::addForce', 'sp_counted_base::release')
whole = {'libgomp.so.1.0.0': 0.0, 'libm.so.6': 0.0}  # these only as totals
for line in report.splitlines():
    fields = line.split(None, 3)
    if len(fields) < 4 or not fields[0].endswith('%') or line.startswith('#'):
        continue
    share, dso, _, symbol = fields
    if dso in whole:
        whole[dso] += float(share[:-1])
    elif any(k in symbol or k in dso for k in keys) and float(share[:-1]) >= 0.05:
        print(f'  {share:>7}  {dso:<24} {symbol.strip()[:90]}')
for dso, share in whole.items():
    print(f'  {share:6.2f}%  {dso:<24} (all symbols; shared with the DEM engines)')
print('ForceContainer::addForce is shared with the contact law (about 12 calls per particle against the engine\'s 1).')
