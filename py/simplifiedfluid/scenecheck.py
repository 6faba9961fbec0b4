"""A change checked against the scene when it is set. Some checks need the scene: a region thinner
than the largest sphere, region='cell' where the scene is not periodic, a grid over the cell limit,
a sourceMesh that selects no facet, ids that name no sphere. Where the current scene already holds
bodies, a change of a setting those checks read is tried at once on a model of its own, made
from the values the next step would read, so that a refusal that names what was set comes from the
user's line and not from a later step. The engine's own model and scene are not touched. An empty scene (the fluid
set up before the particles) leaves the checks to the first step, as does yade.mpy, where a
worker holds only its own bodies."""
import re
import warnings

from yade import wrapper

from .attributes import LEVEL_OF, LEVELS
from .distributed import mpiContext
from .errors import SimplifiedFluidError
from .scene import idsWithoutSphere
from .settings import Settings
from .stepper import Stepper

__all__ = ['checkAgainstScene']

# The levels whose attributes the scene's checks read: the group (ids, mask, sourceMesh) and the grid
# (region, direction, cellSizeRelative, referenceDiameter).
_SCENE_LEVELS = (LEVELS.index('group'), LEVELS.index('grid'))


def checkAgainstScene(stepper, values, names):
    """Raises what the first step would raise for `values` in the current scene, when one of `names`
    is read by a check that needs the scene and the scene can tell (see the module's text)."""
    if not any(LEVEL_OF[name] in _SCENE_LEVELS for name in names) or values['region'] is None:
        return
    O = wrapper.Omega()
    if len(O.bodies) == 0 or mpiContext(None) is not None:
        return
    if values['ids'] is not None:
        missing = idsWithoutSphere(O.bodies, values['ids'])
        if missing:
            raise ValueError(f"ids: {', '.join(map(str, missing[:5]))}{' ...' if len(missing) > 5 else ''} name no sphere "
                             f"in O.bodies ({len(O.bodies)} bodies), so they would get no drag; give the ids of Sphere bodies")
    def stepperOf(entry):  # the engine's entry in O.engines stands for the trial
        found = stepper.stepperOf(entry)
        return trial if found is stepper else found
    trial = Stepper(stepper.engine, Settings.holding(values), stepperOf)
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')  # the step warns of what it finds; the trial only refuses
        try:
            trial.checkScene()
        except (ValueError, SimplifiedFluidError) as refusal:
            # Refused here when the refusal names what was set; what else the scene holds against the
            # engine (a sheared cell, say) is the first step's to raise, as it would be unchanged.
            text = str(refusal)
            if any(re.search(rf'\b{re.escape(name)}\b', text) for name in names):
                raise ValueError(text) from None
