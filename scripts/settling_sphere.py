# A glass sphere settling in water: the simulated terminal velocity next to the analytic one.
# Run with:  yade -n -x scripts/settling_sphere.py   (or /usr/bin/python3 with YADE's py dir on the path)
from yade import O, utils
from yade.wrapper import FrictMat, ForceResetter, NewtonIntegrator

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.analytic import terminalSlip

d, rhoP, rhoF, nu, g = 1e-3, 2500.0, 1000.0, 1e-6, 9.81  # [m], [kg/m^3], [kg/m^3], [m^2/s], [m/s^2]
O.reset()
glass = O.materials.append(FrictMat(density=rhoP))
O.bodies.append(utils.sphere((0.05, 0.05, 0.19), d / 2, material=glass))
fluid = SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.1, 0.2)), dragLaw='SchillerNaumann', fluidDensity=rhoF,
                              fluidViscosity=nu, buoyancy='hydrostatic', label='water')
O.engines = [ForceResetter(), fluid, NewtonIntegrator(gravity=(0, 0, -g), damping=0)]
O.dt = 1e-3
O.run(1000, True)

simulated = -O.bodies[0].state.vel[2]
analytic = terminalSlip('SchillerNaumann', d, rhoP, rhoF, nu, g, buoyancy=True)
print(f"grid {fluid.gridShape}, bridge {fluid.bridgeInUse}")
print(f"terminal velocity: simulated {simulated:.6f} m/s, analytic {analytic:.6f} m/s, "
      f"relative error {(simulated - analytic) / analytic:+.2e}")
