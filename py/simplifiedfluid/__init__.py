"""SimplifiedFluidEngine for YADE: drag on particles from a simplified one-dimensional fluid field.

    from simplifiedfluid import SimplifiedFluidEngine
    O.engines = [..., SimplifiedFluidEngine(region=box, fluidDensity=1000, fluidViscosity=1e-6), NewtonIntegrator(...)]
"""
import yade  # noqa: F401  (YADE's converters must be registered before the extension module loads)

from ._simplifiedfluid import dragLawDescriptions, dragLawNames, flowModelNames, flowModelTraits, lawParameters, stepReasonNames, voidFractionLawNames
from .attributes import ATTRIBUTES, ZASTAWNY_SHAPES
from .engine import SimplifiedFluidEngine, SimplifiedFluidError, SimplifiedFluidWarning, engineOf
from .bridges import nativeMissingSymbols
from .command import SimplifiedFluidCommandError, enable_simplified_fluid_model
from .hosting import followSceneChanges, hostLoadedEngines

followSceneChanges()
hostLoadedEngines()

__all__ = ['SimplifiedFluidEngine', 'SimplifiedFluidError', 'SimplifiedFluidWarning', 'engineOf', 'dragLawNames', 'dragLawDescriptions', 'flowModelNames', 'flowModelTraits', 'lawParameters', 'stepReasonNames', 'voidFractionLawNames', 'ATTRIBUTES',
           'ZASTAWNY_SHAPES', 'nativeMissingSymbols', 'enable_simplified_fluid_model', 'SimplifiedFluidCommandError']
