"""lagrange_lib: the shared library of the Lagrangian Formalism course companion.

The public contract (see the README and the API page of the book):

>>> from lagrange_lib import t, coordinates, Particle, System
>>> (phi,) = coordinates("phi")
"""

from .constraints import (
    ConstraintKind,
    classify_constraint,
    degrees_of_freedom,
    independent_constraints,
    is_integrable,
)
from .coordinates import (
    cartesian,
    check_coordinates,
    coordinates,
    cylindrical,
    dotted,
    polar,
    spherical,
    t,
)
from .equations import (
    energy_function,
    generalized_forces,
    lagrange_equations,
    metric_tensor,
    solve_accelerations,
)
from .errors import (
    ConstraintError,
    CoordinateError,
    LagrangeError,
    LagrangeTypeError,
    ParameterError,
    PositionError,
    SingularMassMatrixError,
    StateError,
)
from .system import Particle, System

__all__ = [
    "t",
    "coordinates",
    "check_coordinates",
    "dotted",
    "cartesian",
    "polar",
    "cylindrical",
    "spherical",
    "Particle",
    "System",
    "lagrange_equations",
    "solve_accelerations",
    "metric_tensor",
    "generalized_forces",
    "energy_function",
    "degrees_of_freedom",
    "independent_constraints",
    "classify_constraint",
    "ConstraintKind",
    "is_integrable",
    "LagrangeError",
    "LagrangeTypeError",
    "CoordinateError",
    "PositionError",
    "ConstraintError",
    "ParameterError",
    "SingularMassMatrixError",
    "StateError",
]

__version__ = "0.1.0"
