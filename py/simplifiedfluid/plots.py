"""Figures of an engine's outputs with matplotlib, which is imported only when a figure is drawn
(importing simplifiedfluid needs no matplotlib).

    from simplifiedfluid.plots import showProfile
    showProfile(water)                     # a window with the current level profiles
    showProfile(water, path='profile.png')  # the same figure, to a file
"""

__all__ = ['showProfile', 'PROFILE_KEYS']

# profile() key -> axis label; {d} is the engine's direction.
PROFILE_KEYS = {'volumeFraction': 'volume fraction [-]', 'fluidVelocity': 'fluid velocity [m/s]',
                'pressureGradient': 'dp/d{d} [Pa/m]'}


def showProfile(engine, path=None, keys=tuple(PROFILE_KEYS), title=None):
    """Draws engine.profile() along the engine's direction: one panel per key of `keys` that the
    profile has ('pressureGradient' only with buoyancy='pressureGradient'), the level coordinate
    on the shared vertical axis. path: the file to write (the figure is then closed), else the
    figure is shown in a window. title: the figure's title, by default the time, O.time. Returns
    the matplotlib Figure."""
    import matplotlib.pyplot as plt

    profile = engine.profile()
    unknown = [k for k in keys if k not in PROFILE_KEYS]
    if unknown:
        raise ValueError(f"showProfile: unknown key {unknown[0]!r}; valid: {', '.join(PROFILE_KEYS)}")
    drawn = [k for k in keys if k in profile]
    if not drawn:
        raise ValueError(f"showProfile: the profile has none of {', '.join(keys)} (pressureGradient needs "
                         "buoyancy='pressureGradient')")
    d = engine.direction
    figure, axes = plt.subplots(1, len(drawn), sharey=True, figsize=(3 * len(drawn), 4), squeeze=False)
    for ax, key in zip(axes[0], drawn):
        ax.plot(profile[key], profile['coordinate'], 'o-')
        ax.set_xlabel(PROFILE_KEYS[key].format(d=d))
    axes[0][0].set_ylabel(f'{d} [m]')
    if title is None:
        from yade import wrapper
        title = f't = {wrapper.Omega().time:.3f} s'
    figure.suptitle(title)
    figure.tight_layout()
    if path:
        figure.savefig(path)
        plt.close(figure)
    else:
        figure.show()
    return figure
