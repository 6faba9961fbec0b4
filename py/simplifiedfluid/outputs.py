"""The engine's outputs and methods: name, kind, shape, unit and meaning.

This table is the single source of what ``help(SimplifiedFluidEngine)`` says of its outputs (the
class doc and each output's own doc) and of the outputs table of doc/attributes.md. Every public name
of the engine that is neither an attribute (attributes.py) nor YADE's own has a row (a test checks).
"""

__all__ = ['Output', 'OUTPUTS', 'referenceTable', 'referencePage']

KINDS = ('attribute', 'method')


class Output:
    """kind: 'attribute' (read-only, read as engine.name) or 'method' (called). shape: what it
    returns (a numpy shape, a type or a dict's keys); unit: '-' for none."""

    def __init__(self, name, kind, shape, unit, meaning):
        if kind not in KINDS:
            raise ValueError(f"{name}: kind {kind!r} is not one of {KINDS}")
        self.name, self.kind, self.shape, self.unit, self.meaning = name, kind, shape, unit, meaning

    @property
    def call(self):
        """How it is read: name, or name(arguments) for a method."""
        return self.name if self.kind == 'attribute' else self.name + _ARGUMENTS.get(self.name, '()')

    def describe(self):
        """The output in one line, as help(SimplifiedFluidEngine) shows it."""
        return f"{self.call} ({self.kind}; {self.shape}; [{self.unit}]): {self.meaning}"


_ARGUMENTS = {'fluidForce': '(id)', 'dragForce': '(id)', 'plotData': "(prefix='')", 'set': '(**values)', 'writeVTK': '(path)'}

_FIELD = 'numpy (nx, ny, nz)'

OUTPUTS = [
    Output('gridShape', 'attribute', 'tuple (nx, ny, nz)', '-', "Cells per axis."),
    Output('gridOrigin', 'attribute', 'Vector3', 'm', "Lower corner of the grid (it moves with regionMotion)."),
    Output('cellSize', 'attribute', 'Vector3 (hx, hy, hz)', 'm', "Cell size along each axis."),
    Output('periodicAxes', 'attribute', 'tuple of 3 bools', '-', "The axes along which the grid is periodic: where the "
           "region spans the periodic cell's length (O.periodic)."),
    Output('volumeFraction', 'attribute', _FIELD, '-', "Particle volume fraction lambda of each cell, clipped to "
           "volumeFractionMax."),
    Output('particleVelocity', 'attribute', 'numpy (nx, ny, nz, 3)', 'm/s', "Volume-weighted mean particle velocity of each cell."),
    Output('fluidVelocity', 'attribute', _FIELD + ", or (nx, ny, nz, 3) with flowModel='pressure'", 'm/s',
           "Fluid velocity of each cell: along direction in the level model, all three components in the pressure model."),
    Output('effectiveVolume', 'attribute', _FIELD, 'm^3', "Effective volume V_c^eff of each cell (the cell volume unless "
           "volumeCorrection)."),
    Output('meshFraction', 'attribute', _FIELD, '-', "Fraction sigma of each cell the sourceMesh occupies (sweeps, if open)."),
    Output('meshVelocity', 'attribute', _FIELD, 'm/s', "Mesh velocity W along direction in each cell."),
    Output('ownedCells', 'attribute', _FIELD + ' of 0/1', '-', "1 where this process's fields are the ones to read: all 1 "
           "in a serial run; under yade.mpy each cell has one owner, the lowest rank whose block covers it (rank 0 for "
           "empty cells no block covers)."),
    Output('pressureGradient', 'attribute', 'numpy (levels,)', 'Pa/m', "dp/dd of each level at the last step; only with "
           "buoyancy='pressureGradient' (empty otherwise)."),
    Output('meshReport', 'attribute', "dict: measured, closed, container, outsideGrid, volume, area, sampledCells, "
           "nonFiniteTriangles, degenerateTriangles", 'm^3, m^2',
           "Of the last mesh update: measured (False until a field update measured the mesh; the other keys then say "
           "nothing), closed (of the mesh itself), container (a closed mesh holding the fluid, see meshRole), outsideGrid "
           "(the mesh meets no cell), volume [m^3], area [m^2], sampledCells, and the triangles left out (lists of "
           "their indices): nonFiniteTriangles (a NaN or infinite vertex or velocity), degenerateTriangles."),
    Output('solveReport', 'attribute', "dict: iterations, relativeResidual, converged, unknowns, isolatedCells, solver, preconditioner", '-',
           "flowModel='pressure': the linear solve of the last field update; unknowns are the open cells connected to "
           "the outlet, isolatedCells the open cells cut off from it (they move with their particles), solver the "
           "pressureSolver that solved it ('IC', 'GAMG', 'BoomerAMG' or 'GMG'), preconditioner what that solve used: "
           "'IC', or PETSc's name ('gamg', 'hypre', 'mg'), which -sfe_pressure_pc_type in PETSC_OPTIONS may change. "
           "Zeros, and solver and preconditioner None, in the level model (preconditioner also when there was nothing to solve)."),
    Output('fieldsInUse', 'attribute', 'dict: fieldInterpolation, voidFractionRefinement', '-', "What a particle sees of "
           "the fields with the current settings, 'auto' resolved: 'trilinear' and 2 for a law that reads the void fraction "
           "with voidfractionCorrection, 'cell' and 1 for the others; a value set explicitly is kept (doc/model.md section 5)."),
    Output('clippedCells', 'attribute', 'int', '-', "Cells clipped to volumeFractionMax at the last field update."),
    Output('unsolvedCells', 'attribute', 'int', '-', "Cells whose fluid velocity no balance gave at the last field update "
           "(a level with no open cell; in the pressure model also cut off from the outlet or holding no fluid): they "
           "take the volume-weighted mean velocity of their particles and mesh, 0 with neither."),
    Output('unsolvedLevels', 'attribute', 'int', '-', "Levels where no cell's fluid velocity came from the balance at the "
           "last field update."),
    Output('outsideRegion', 'attribute', 'int', '-', "Group spheres that got no force at the last step because their "
           "centre lay outside the region (in a periodic scene, after wrapping into the region's period)."),
    Output('groupSize', 'attribute', 'int', '-', "Number of spheres in the group."),
    Output('assertionCounts', 'attribute', 'dict: kind -> int', '-', "Model assertions counted so far, by kind (see "
           "verbosity)."),
    Output('bridgeInUse', 'attribute', "'native' or 'python'", '-', "The path to YADE this engine uses (before the first "
           "step, the one it will use)."),
    Output('stepMode', 'attribute', "'native' or 'python'", '-', "'native': YADE's loop calls the engine's C++ step and "
           "Python runs only when something changed; 'python': every step runs in Python (bridge='python', or YADE's "
           "loop could not be patched; a warning says why)."),
    Output('stateRead', 'attribute', "'layout', 'function' or 'python'", '-', "How the bridge reads positions and "
           "velocities: 'layout' (directly in YADE's memory, at offsets learned on the group and checked), 'function' "
           "(through getStateValuesFromIds: before the layout is learned, when the law needs orientations, or after a "
           "mismatch), 'python' with the Python bridge."),
    Output('gravityRead', 'attribute', "'native', 'python' or 'none'", '-', "How the engine follows NewtonIntegrator's "
           "gravity while buoyancy or implicit drag reads it: 'native' (each native step reads the gravity and dead flag of "
           "O.engines' NewtonIntegrators directly in YADE's memory, at offsets learned on an integrator of the engine's own "
           "and checked against Python's reads, and a change sends that step to Python), 'python' (a full step reads it "
           "again every 100 steps: the Python bridge, or the layout could not be learned; a warning says why), 'none' "
           "(nothing reads gravity)."),
    Output('meshRead', 'attribute', "'native', 'python' or 'none'", '-', "How the field updates read the sourceMesh: 'native' "
           "(each native field update reads the facets' local vertices directly in YADE's memory, at offsets learned on a facet "
           "of the engine's own and on the mesh's bodies and checked against Python's reads, and their states through "
           "getStateValuesFromIds; a facet erased, given another shape or other vertices sends the update to Python), "
           "'python' (each field update is a step in Python: the Python bridge, a periodic cell, or the layout could not be "
           "learned; a warning says why), 'none' (no sourceMesh)."),
    Output('stepReasons', 'attribute', "dict: reason -> int", '-', "The engine's steps by how they ran: 'native' wholly in "
           "C++; each other key counts the steps that entered its full step in Python for that reason: 'first', "
           "'unfinished' (after an error), 'waiting' (no particle yet), steps kept in Python by the scene "
           "('pythonBridge', 'notPatched', 'distributed', 'predicateRegion', 'regionMotion', 'vtkSeries'), and changes "
           "the native step cannot follow ('settings', 'engines' (O.engines or a dead flag set from Python), 'scene', "
           "'bodyCount', 'gap', 'fieldUpdate' with a deforming cell, or a source mesh where meshRead is 'python' or a facet "
           "changed, 'gravity' (gravity or O.engines' integrators changed, or gravity read again every 100 steps where "
           "gravityRead is 'python'), 'periodicCell' (the cell set from Python, or read again every 100 steps), 'recorder', "
           "'bodiesGone'); 'report' counts native "
           "steps that then entered Python to warn, count or raise."),
    Output('groupIds', 'attribute', 'numpy (groupSize,) of int', '-', "Ids of the group's spheres, ascending, as the last "
           "full step read them."),
    Output('fluidForce', 'method', 'Vector3', 'N', "Force the engine added to O.forces for body id at the last step: drag, "
           "buoyancy and the pressure force; zero when it got none. Equals O.forces.f(id) when no other engine adds "
           "force."),
    Output('dragForce', 'method', 'Vector3', 'N', "Drag alone on body id at the last step, without buoyancy or the "
           "pressure force; zero when it got none. With buoyancy='hydrostatic', fluidForce(id) - dragForce(id) is "
           "-rho_f V_p g."),
    Output('levelResiduals', 'method', 'numpy (levels,)', '-', "Relative mass-balance residual of every level at the last "
           "field update. Under yade.mpy it sums over the ranks: call it on every rank."),
    Output('profile', 'method', "dict of numpy (levels,): coordinate, volumeFraction, fluidVelocity, pressureGradient",
           'm, -, m/s, Pa/m', "Level profiles along direction: 'coordinate' [m], the mean 'volumeFraction' [-], the "
           "fluid-weighted 'fluidVelocity' [m/s] and 'pressureGradient' dp/dd [Pa/m], the last only with "
           "buoyancy='pressureGradient'. No value is NaN. Under yade.mpy call it on every rank."),
    Output('plotData', 'method', "dict of floats: meanFluidVelocity, pressureDrop, maxLevelResidual, groupSize, "
           "clippedCells, unsolvedCells, unsolvedLevels, outsideRegion", 'm/s, Pa, -', "Scalars for yade.plot, e.g. "
           "plot.addData(t=O.time, **fluid.plotData()); prefix goes before each key. 'pressureDrop' [Pa] (the "
           "pressure less hydrostatic, across the region) only with buoyancy='pressureGradient'. No value is NaN. "
           "Under yade.mpy call it on every rank."),
    Output('set', 'method', 'None', '-', "Sets several attributes in one change, in any order, e.g. "
           "set(dragLaw='constCd', Cd=0.5); nothing is set if one value is refused (ValueError naming it)."),
    Output('checkScene', 'method', 'None', '-', "Runs the first step's checks against the current scene at once, "
           "raising what the step would raise."),
    Output('fields', 'method', "dict of numpy: volumeFraction, particleVelocity, fluidVelocity, effectiveVolume, "
           "meshFraction", '-, m/s, m/s, m^3, -', "The fields of every cell at once (as the outputs of the same names), "
           "from one read of the model."),
    Output('writeVTK', 'method', 'None', '-', "Writes the current fields to the ImageData file path (.vti), which ParaView "
           "reads."),
]


def referenceTable():
    """The outputs section of doc/attributes.md (scripts/make_references.py writes it; a test compares)."""
    lines = ['## Outputs and methods', '',
             'Read-only attributes and methods of the engine, from `py/simplifiedfluid/outputs.py`. The fields are',
             'read after a step; before the first one, which builds the grid, they raise RuntimeError.', '',
             '| output | kind | shape | unit | what it is |', '|---|---|---|---|---|']
    for o in OUTPUTS:
        cells = (f'`{o.call}`', o.kind, o.shape, o.unit, o.meaning)
        lines.append('| ' + ' | '.join(str(c).replace('|', '\\|') for c in cells) + ' |')
    return '\n'.join(lines) + '\n'


def referencePage():
    """doc/attributes.md: the attribute table (attributes.referenceTable), then the outputs table."""
    from .attributes import referenceTable as attributeTable
    return attributeTable() + '\n' + referenceTable()
