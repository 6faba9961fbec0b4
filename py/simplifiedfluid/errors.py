"""What the engine raises and warns with."""

__all__ = ['SimplifiedFluidError', 'SimplifiedFluidWarning']


class SimplifiedFluidError(RuntimeError):
    """A model assertion failed with verbosity=2, or the scene is inconsistent with the settings."""


class SimplifiedFluidWarning(UserWarning):
    """Something the engine recovered from (reported once per kind)."""
