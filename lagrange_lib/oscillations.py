"""Small oscillations about an equilibrium: M₀ δq̈ + K δq = 0  (normal modes).

Near an equilibrium q* at rest the equations of motion M(q) q̈ = F(q, q̇) linearise to

    M₀ δq̈ + K δq = 0,   M₀ = M(q*),   K = −∂F/∂q (q*, q̇ = 0),

and a trial motion δq = A cos(ω t) turns them into the generalized eigenproblem
K A = ω² M₀ A, solved here with ``scipy.linalg.eigh`` (M₀ symmetric positive definite, K
symmetric for forces with a potential). Each eigenvalue ω² > 0 is a mode oscillating at the
frequency ω; ω² = 0 a neutral direction (a free translation or rotation); ω² < 0 an unstable
direction, along which a small displacement grows as e^{γ t} with the growth rate γ = √(−ω²).

This module works on numbers only; :meth:`lagrange_lib.system.System.normal_modes` builds M₀ and K
from the symbolic equations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from .errors import LagrangeError, SingularMassMatrixError

__all__ = ["NormalModes", "normal_modes", "NEUTRAL"]

#: An ω² smaller in size than this fraction of the largest (or of 1) is a neutral direction.
NEUTRAL = 1e-10


@dataclass(frozen=True)
class NormalModes:
    """The small oscillations about one equilibrium.

    Attributes
    ----------
    coordinates : tuple of str
        The coordinates' names, the order of the rows of ``shapes``.
    equilibrium : ndarray, shape (n,)
        The configuration q* (at rest).
    mass_matrix : ndarray, shape (n, n)
        M₀ of M₀ δq̈ + K δq = 0.
    stiffness : ndarray, shape (n, n)
        K of M₀ δq̈ + K δq = 0.
    squared_frequencies : ndarray, shape (n,)
        The eigenvalues ω², ascending: negative ones are unstable directions.
    shapes : ndarray, shape (n, n)
        Column i is the mode of ``squared_frequencies[i]``, scaled so that its largest
        component is +1.
    """

    coordinates: tuple
    equilibrium: np.ndarray
    mass_matrix: np.ndarray
    stiffness: np.ndarray
    squared_frequencies: np.ndarray
    shapes: np.ndarray

    @property
    def frequencies(self) -> np.ndarray:
        """ω = √(ω²) of the oscillating and neutral modes (rad/s), ascending."""
        w2 = self.squared_frequencies
        return np.sqrt(w2[w2 >= 0])

    @property
    def oscillation_shapes(self) -> np.ndarray:
        """The shapes of those modes, column i for ``frequencies[i]``."""
        return self.shapes[:, self.squared_frequencies >= 0]

    @property
    def growth_rates(self) -> np.ndarray:
        """γ = √(−ω²) of the unstable directions (1/s), largest first."""
        w2 = self.squared_frequencies
        return np.sqrt(-w2[w2 < 0])

    @property
    def unstable_shapes(self) -> np.ndarray:
        """The unstable directions, column i for ``growth_rates[i]``."""
        return self.shapes[:, self.squared_frequencies < 0]

    @property
    def stable(self) -> bool:
        """True when no direction grows (every ω² ≥ 0), a stable equilibrium to first order."""
        return bool(np.all(self.squared_frequencies >= 0))

    @property
    def periods(self) -> np.ndarray:
        """2π/ω of the oscillating modes (s); infinite for a neutral one."""
        with np.errstate(divide="ignore"):
            return 2 * np.pi / self.frequencies

    def __repr__(self) -> str:
        at = ", ".join(
            f"{c}={v:.4g}" for c, v in zip(self.coordinates, self.equilibrium, strict=True)
        )
        parts = []
        if self.frequencies.size:
            parts.append("ω = " + ", ".join(f"{w:.6g}" for w in self.frequencies) + " rad/s")
        if self.growth_rates.size:
            parts.append("growth γ = " + ", ".join(f"{g:.6g}" for g in self.growth_rates) + " 1/s")
        verdict = "stable" if self.stable else "unstable"
        return f"NormalModes({at}: {'; '.join(parts)}; {verdict})"


def normal_modes(M0, K, coordinates: Sequence[str], equilibrium) -> NormalModes:
    """Solve K A = ω² M₀ A for the modes of M₀ δq̈ + K δq = 0 (``scipy.linalg.eigh``).

    Parameters
    ----------
    M0 : array_like, shape (n, n)
        The mass matrix at the equilibrium (symmetric positive definite).
    K : array_like, shape (n, n)
        The stiffness matrix −∂F/∂q there (symmetric).
    coordinates : sequence of str
        The coordinates' names, for messages and for the result.
    equilibrium : array_like, shape (n,)
        The equilibrium configuration, kept in the result.
    """
    M0, K = np.asarray(M0, dtype=float), np.asarray(K, dtype=float)
    names = tuple(coordinates)
    n = len(names)
    if M0.shape != (n, n) or K.shape != (n, n):
        raise LagrangeError(
            f"M₀ and K must both be {n} × {n} (one row per coordinate), "
            f"got {M0.shape} and {K.shape}."
        )
    if not (np.all(np.isfinite(M0)) and np.all(np.isfinite(K))):
        raise LagrangeError("M₀ or K is not finite at this configuration.")
    mass = np.linalg.eigvalsh((M0 + M0.T) / 2)
    if mass[0] <= 1e-12 * max(abs(mass[-1]), 1e-300):
        raise SingularMassMatrixError(
            "the mass matrix M₀ at the equilibrium is singular (or not positive definite): "
            "some combination of the coordinates "
            f"{', '.join(names)} carries no kinetic energy there; describe the system with "
            "coordinates that all move a mass at that configuration."
        )
    size = max(float(np.max(np.abs(K))), 1e-300)
    if np.max(np.abs(K - K.T)) > 1e-9 * size:
        raise LagrangeError(
            "the stiffness K = −∂F/∂q is not symmetric: a force without a potential acts "
            "(a circulatory force), and the oscillations are not normal modes of "
            "M₀ δq̈ + K δq = 0."
        )
    w2, vectors = eigh((K + K.T) / 2, (M0 + M0.T) / 2)
    w2 = np.where(np.abs(w2) <= NEUTRAL * max(1.0, float(np.max(np.abs(w2)))), 0.0, w2)
    shapes = np.empty_like(vectors)
    for i in range(n):
        v = vectors[:, i]
        big = v[np.argmax(np.abs(v))]
        shapes[:, i] = v / big
    return NormalModes(names, np.asarray(equilibrium, dtype=float).copy(), M0, K, w2, shapes)
