"""gait: a two-stage humanoid walking-pattern generator."""
from ._gait import (
    ConvergenceError,
    GaitError,
    IkError,
    InvalidModelError,
    ModelError,
    ModelNotFoundError,
    ParameterError,
    PlanError,
    Robot,
    __version__,
)
from ._models import bundled_models, models_dir

__all__ = [
    "__version__",
    "Robot",
    "models_dir",
    "bundled_models",
    "GaitError",
    "ModelError",
    "ModelNotFoundError",
    "InvalidModelError",
    "ParameterError",
    "PlanError",
    "IkError",
    "ConvergenceError",
]
