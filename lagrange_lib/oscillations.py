"""Small oscillations about an equilibrium: M₀ δq̈ + K δq = 0  (normal modes).

Near an equilibrium q* at rest the equations of motion M(q) q̈ = F(q, q̇) linearise to

    M₀ δq̈ + K δq = 0,   M₀ = M(q*),   K = −∂F/∂q (q*, q̇ = 0),

and a trial motion δq = A cos(ω t) turns them into the generalized eigenproblem
K A = ω² M₀ A, solved here with ``scipy.linalg.eigh`` (M₀ symmetric positive definite, K
symmetric for forces with a potential). Each eigenvalue ω² > 0 is a mode oscillating at the
frequency ω; ω² = 0 a neutral direction (a free translation or rotation); ω² < 0 an unstable
direction, along which a small displacement grows as e^{γ t} with the growth rate γ = √(−ω²).

Followed through a sweep of a parameter, the equilibria and their modes make branches
(:class:`EquilibriumBranch`, joined by :func:`follow_branches`): drawn against the parameter, the
bifurcation diagram, where an equilibrium's stability changes and new ones are born.

This module works on numbers only; :meth:`lagrange_lib.system.System.normal_modes` builds M₀
and K from the symbolic equations, and :meth:`lagrange_lib.system.System.equilibrium_branches`
sweeps.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from .errors import LagrangeError, SingularMassMatrixError

__all__ = [
    "NormalModes",
    "normal_modes",
    "NEUTRAL",
    "EquilibriumBranch",
    "join_branches",
    "follow_branches",
]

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


@dataclass(frozen=True)
class EquilibriumBranch:
    """One equilibrium followed through a sweep of a parameter, with its modes at each value.

    Attributes
    ----------
    parameter : str
        The name of the swept parameter.
    values : ndarray, shape (k,)
        The parameter's values along the branch, in the order of the sweep.
    configurations : ndarray, shape (k, n)
        The equilibrium q* at each value (angles continued from one value to the next, so
        that a branch near ±π does not jump between the two ends of (−π, π]).
    modes : tuple of NormalModes
        The small oscillations about each configuration.
    """

    parameter: str
    values: np.ndarray
    configurations: np.ndarray
    modes: tuple

    @property
    def stable(self) -> np.ndarray:
        """Whether each point of the branch is stable (no ω² < 0), shape (k,)."""
        return np.array([m.stable for m in self.modes], dtype=bool)

    @property
    def squared_frequencies(self) -> np.ndarray:
        """ω² of each point's modes, ascending, shape (k, n)."""
        return np.array([m.squared_frequencies for m in self.modes])

    def pieces(self) -> list[EquilibriumBranch]:
        """The branch cut where its stability changes: runs of stable or of unstable points.

        A run starts at the last point of the run before it, so that the pieces, drawn one
        after the other (stable solid, unstable dashed), leave no gap where they meet.

        >>> m = NormalModes(("q",), np.zeros(1), np.eye(1), np.eye(1), np.ones(1), np.eye(1))
        >>> u = NormalModes(("q",), np.zeros(1), np.eye(1), -np.eye(1), -np.ones(1), np.eye(1))
        >>> b = EquilibriumBranch("a", np.arange(4.0), np.zeros((4, 1)), (m, m, u, u))
        >>> [(p.values.tolist(), bool(p.stable[-1])) for p in b.pieces()]
        [([0.0, 1.0], True), ([1.0, 2.0, 3.0], False)]
        """
        stable = self.stable
        starts = [0, *(k for k in range(1, len(stable)) if stable[k] != stable[k - 1])]
        ends = [*starts[1:], len(stable)]
        return [
            EquilibriumBranch(
                self.parameter,
                self.values[max(a - 1, 0) : b],
                self.configurations[max(a - 1, 0) : b],
                self.modes[max(a - 1, 0) : b],
            )
            for a, b in zip(starts, ends, strict=True)
        ]

    def __repr__(self) -> str:
        k = len(self.values)
        span = f"{self.values[0]:.4g} to {self.values[-1]:.4g}" if k else "empty"
        runs = ", ".join("stable" if p.stable[-1] else "unstable" for p in self.pieces())
        return f"EquilibriumBranch({self.parameter} from {span}, {k} point(s): {runs})"


def _gap(a, b, periodic: Sequence[int]) -> np.ndarray:
    """b − a, with the periodic coordinates' differences brought into [−π, π)."""
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    for i in periodic:
        d[..., i] = np.mod(d[..., i] + np.pi, 2 * np.pi) - np.pi
    return d


def join_branches(
    found: Sequence, periodic: Sequence[int] = (), reach: float = 0.5
) -> list[list[tuple[int, int]]]:
    """Join the equilibria of successive values of a parameter into branches.

    ``found[i]`` holds the equilibria at the i-th value of the sweep, one configuration per
    row (shape (k_i, n)). An equilibrium continues the branch whose point at the previous
    value is nearest, the closest pairs first, if it lies within ``reach`` of it in every
    coordinate (the ``periodic`` ones, angles, compared modulo 2π). One that continues no
    branch starts a new one, from the nearest equilibrium of the previous value when that is
    within ``reach`` (where it was born: a bifurcation), or on its own. A branch that finds
    no continuation ends.

    Returns each branch as a list of (i, row) pairs, i ascending.

    >>> found = [np.array([[0.0]]), np.array([[0.0]]), np.array([[-0.2], [0.0], [0.2]])]
    >>> join_branches(found)
    [[(0, 0), (1, 0), (2, 1)], [(1, 0), (2, 0)], [(1, 0), (2, 2)]]
    """
    chains: list[list[tuple[int, int]]] = []
    open_chains: list[int] = []
    before = np.empty((0, 0))
    for i, rows in enumerate(found):
        here = np.asarray(rows, dtype=float)
        here = here.reshape(len(here), -1)
        taken: set[int] = set()
        continued: list[int] = []
        pairs = sorted(
            (float(np.max(np.abs(_gap(before[chains[c][-1][1]], q, periodic)))), c, j)
            for c in open_chains
            for j, q in enumerate(here)
        )
        for gap, c, j in pairs:
            if gap <= reach and c not in continued and j not in taken:
                chains[c].append((i, j))
                continued.append(c)
                taken.add(j)
        for j, q in enumerate(here):
            if j in taken:
                continue
            start: list[tuple[int, int]] = []
            if i and len(before):
                gaps = np.max(np.abs(_gap(before, q, periodic)), axis=1)
                nearest = int(np.argmin(gaps))
                if gaps[nearest] <= reach:
                    start = [(i - 1, nearest)]
            chains.append([*start, (i, j)])
            continued.append(len(chains) - 1)
        open_chains, before = continued, here
    return chains


def follow_branches(
    parameter: str,
    values,
    found: Sequence,
    modes: Sequence[Sequence[NormalModes]],
    periodic: Sequence[int] = (),
    reach: float = 0.5,
) -> list[EquilibriumBranch]:
    """The branches of a sweep: the equilibria ``found[i]`` (shape (k_i, n)) at ``values[i]``.

    ``modes[i][j]`` are the normal modes of ``found[i][j]``. The points are joined by
    :func:`join_branches`; along a branch each periodic coordinate is continued from the
    point before (by its step brought into [−π, π)), so that it does not jump by 2π.
    """
    values = np.asarray(values, dtype=float)
    out = []
    for chain in join_branches(found, periodic, reach):
        points = [np.asarray(found[i][j], dtype=float) for i, j in chain]
        for k in range(1, len(points)):
            points[k] = points[k - 1] + _gap(points[k - 1], points[k], periodic)
        out.append(
            EquilibriumBranch(
                parameter,
                values[[i for i, _ in chain]],
                np.array(points).reshape(len(chain), -1),
                tuple(modes[i][j] for i, j in chain),
            )
        )
    return out
