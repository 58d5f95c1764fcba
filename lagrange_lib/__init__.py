"""lagrange_lib: the shared library of the Lagrangian Formalism course companion.

The public contract (see the README and the API page of the book):

>>> from lagrange_lib import t, coordinates, Particle, System, degrees_of_freedom
"""

from .constraints import degrees_of_freedom, independent_constraints
from .coordinates import (
    cartesian,
    check_coordinates,
    coordinates,
    cylindrical,
    polar,
    spherical,
    t,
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
    "cartesian",
    "polar",
    "cylindrical",
    "spherical",
    "Particle",
    "System",
    "degrees_of_freedom",
    "independent_constraints",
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
