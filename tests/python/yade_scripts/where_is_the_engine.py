# Prints where `import simplifiedfluid` found the package, the bridge one step uses, and the
# model page help() names.
from yade import O, utils
from yade.wrapper import ForceResetter, NewtonIntegrator

import simplifiedfluid

O.bodies.append(utils.sphere((0.5, 0.5, 0.5), 0.01))
fluid = simplifiedfluid.SimplifiedFluidEngine(region=((0, 0, 0), (1, 1, 1)), fluidDensity=1000, fluidViscosity=1e-6)
O.engines = [ForceResetter(), fluid, NewtonIntegrator()]
O.step()
print(f'simplifiedfluid at {simplifiedfluid.__file__}, bridge {fluid.bridgeInUse}')
model = simplifiedfluid.documentation.documentPath('model.md')
if model in simplifiedfluid.SimplifiedFluidEngine.__doc__:
    print(f'simplifiedfluid help names {model}')
