# SimplifiedFluidEngine: a glass sphere settling from rest in water (Schiller-Naumann drag,
# hydrostatic buoyancy) follows the analytic settling history and reaches the analytic terminal
# velocity. A check in YADE's format (yade --check): it raises on failure and is quiet when it passes.
from yade import utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid import analytic

try:
    CheckError = YadeCheckError  # defined by YADE's check runner
except NameError:
    CheckError = RuntimeError

rhoP, rhoF, nu, g = 2500.0, 1000.0, 1e-6, 9.81
d = analytic.diameterForReynolds(1.0, rhoP, rhoF, nu, g)  # terminal Reynolds number 1
slip = analytic.terminalSlip('SchillerNaumann', d, rhoP, rhoF, nu, g, buoyancy=True)
relaxation = slip / (g * (1 - rhoF / rhoP))
O.reset()
glass = O.materials.append(wrapper.FrictMat(density=rhoP))
width, height = 100 * d, 30 * slip * relaxation + 20 * d
O.bodies.append(utils.sphere((width / 2, width / 2, height - 5 * d), d / 2, material=glass))
fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (width, width, height)), dragLaw='SchillerNaumann', fluidDensity=rhoF,
                                 fluidViscosity=nu, buoyancy='hydrostatic')
O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -g), damping=0)]
O.dt = relaxation / 40
times, speeds = [], []
for _ in range(15):
    O.run(40, True)
    times.append(O.time)
    speeds.append(-O.bodies[0].state.vel[2])
expected = analytic.settlingHistory('SchillerNaumann', d, rhoP, rhoF, nu, times, g, buoyancy=True)
worst = max(abs(v - e) / slip for v, e in zip(speeds, expected))
if worst > 1e-2:
    raise CheckError(f"settling history off the analytic one by {worst:.3g} of the terminal velocity")
if abs(speeds[-1] / slip - 1) > 1e-3:
    raise CheckError(f"terminal velocity {speeds[-1]:.6g} m/s, analytic {slip:.6g} m/s")
