"""gait: a two-stage humanoid walking-pattern generator."""
from ._gait import __version__

__all__ = ["__version__"]
