"""Where the documentation is, for help() to name: the Debian package installs doc/*.md and
scripts/examples/ under /usr/share/doc/yade-simplifiedfluid; a build tree uses its source tree's doc/."""
import os

from .attributes import ATTRIBUTES
from .outputs import OUTPUTS

__all__ = ['INSTALLED_DOC_DIR', 'documentationDir', 'documentPath', 'engineHelp']

INSTALLED_DOC_DIR = '/usr/share/doc/yade-simplifiedfluid'
_PACKAGE = os.path.dirname(os.path.abspath(__file__))


def _sourceDocOfBuildTree():
    """<source>/doc when this package is a build tree's py/simplifiedfluid (its CMakeCache.txt names the
    source), else None."""
    cache = os.path.join(_PACKAGE, '..', '..', 'CMakeCache.txt')
    try:
        with open(cache) as f:
            for line in f:
                if line.startswith('CMAKE_HOME_DIRECTORY:'):
                    doc = os.path.join(line.split('=', 1)[1].strip(), 'doc')
                    return doc if os.path.isdir(doc) else None
    except OSError:
        pass
    return None


def documentationDir():
    """The folder that holds model.md: beside an installed package (<prefix>/lib/python3/dist-packages
    -> <prefix>/share/doc/yade-simplifiedfluid), the source doc/ of a build tree, or INSTALLED_DOC_DIR."""
    prefix = os.path.normpath(os.path.join(_PACKAGE, '..', '..', '..', '..'))
    beside = os.path.join(prefix, 'share', 'doc', 'yade-simplifiedfluid')
    if os.path.isfile(os.path.join(beside, 'model.md')):
        return beside
    return _sourceDocOfBuildTree() or INSTALLED_DOC_DIR


def documentPath(name):
    """The path of one page, e.g. documentPath('model.md')."""
    return os.path.join(documentationDir(), name)


def engineHelp():
    """What help(SimplifiedFluidEngine) says: the engine, then its attributes and outputs, each in one line."""
    lines = [
        "Drag on particles from a simplified fluid field: one-dimensional per grid level (flowModel='level'), or "
        f"three-dimensional from one potential solve (flowModel='pressure') ({documentPath('model.md')}).",
        "",
        "Put it in O.engines after ForceResetter and before NewtonIntegrator (O.engines refuses other places), e.g.",
        "    SimplifiedFluidEngine(region=((0,0,0),(1,1,1)), fluidDensity=1000, fluidViscosity=1e-6, label='fluid')",
        "",
        "Every step it bins the group's spheres on a regular grid over the region (every fieldUpdateInterval",
        "steps), solves the mass balance of each level along `direction` for the fluid velocity (or, with",
        "flowModel='pressure', of each cell in three dimensions), and adds",
        "F = attenuate * 1/2 rho_f C_d (pi r^2) |w| w, w = u_f - v_p, to every group sphere inside the region.",
        "",
        "Attributes (set in the constructor or later; checked when set):",
    ]
    lines += ['  ' + a.describe() for a in ATTRIBUTES]
    lines += ["", "Outputs and methods (name (kind; shape; [unit]): meaning; the fields after the first step):"]
    lines += ['  ' + o.describe() for o in OUTPUTS]
    lines += ["", f"The attributes and outputs as tables: {documentPath('attributes.md')}."]
    return "\n".join(lines)
