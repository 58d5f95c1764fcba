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
    cross_z,
    cylindrical,
    dotted,
    lines,
    polar,
    spherical,
    t,
    total_time_derivative,
)
from .equations import (
    christoffel_forcing,
    energy_function,
    energy_function_from_parts,
    generalized_forces,
    kinetic_energy_parts,
    lagrange_equations,
    linear_in_accelerations,
    metric_tensor,
    pfaffian_form,
    solve_accelerations,
    solve_with_multipliers,
    variation,
)
from .errors import (
    ConstraintError,
    CoordinateError,
    LagrangeError,
    LagrangeTypeError,
    MassError,
    ParameterError,
    PositionError,
    SingularMassMatrixError,
    StateError,
)
from .oscillations import EquilibriumBranch, NormalModes
from .sketch import Circle, Pulley, Rod, Rope, Spring, Support, Track, View
from .system import Particle, System

__all__ = [
    "t",
    "coordinates",
    "check_coordinates",
    "dotted",
    "lines",
    "total_time_derivative",
    "cross_z",
    "cartesian",
    "polar",
    "cylindrical",
    "spherical",
    "Particle",
    "System",
    "Rod",
    "Rope",
    "Track",
    "Spring",
    "Support",
    "Pulley",
    "Circle",
    "View",
    "lagrange_equations",
    "linear_in_accelerations",
    "solve_accelerations",
    "metric_tensor",
    "generalized_forces",
    "variation",
    "kinetic_energy_parts",
    "christoffel_forcing",
    "energy_function",
    "energy_function_from_parts",
    "pfaffian_form",
    "solve_with_multipliers",
    "NormalModes",
    "EquilibriumBranch",
    "degrees_of_freedom",
    "independent_constraints",
    "classify_constraint",
    "ConstraintKind",
    "is_integrable",
    "LagrangeError",
    "LagrangeTypeError",
    "CoordinateError",
    "PositionError",
    "MassError",
    "ConstraintError",
    "ParameterError",
    "SingularMassMatrixError",
    "StateError",
]

__version__ = "0.1.0"
