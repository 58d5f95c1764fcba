"""The library's own errors.

Every misuse the library can detect raises one of these. Each is a ``ValueError``
(or ``TypeError``) so that ordinary ``except ValueError`` code keeps working, and
each message names the offending coordinate, constraint or parameter and says
what to do instead.
"""


class LagrangeError(ValueError):
    """Base class of every error raised on purpose by ``lagrange_lib``."""


class CoordinateError(LagrangeError):
    """A generalized coordinate is malformed: not a function of t, repeated, unknown."""


class PositionError(LagrangeError):
    """A particle position (transformation relation) has the wrong shape or content."""


class MassError(LagrangeError):
    """A particle's mass is not a positive, finite number or symbol."""


class ConstraintError(LagrangeError):
    """A constraint or a Pfaffian form is malformed or inconsistent."""


class ParameterError(LagrangeError):
    """A numeric parameter is missing, unknown or not finite."""


class SingularMassMatrixError(LagrangeError):
    """The mass matrix M(q, t) is singular: some coordinate carries no kinetic energy."""


class StateError(LagrangeError):
    """A numeric state (initial condition, time span) is malformed or not finite."""


class LagrangeTypeError(TypeError):
    """An argument has a type the library cannot use (a string where a sympy object is due)."""
