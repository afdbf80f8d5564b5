r"""The links of a Kaleidocycle as tetrahedra (disphenoids), section sec:hinged-linkage.

Which hinge sits where. In the Darboux form (eqn:Darboux_form)
:math:`\gamma_{n+1} - \gamma_n = \varepsilon\, T_n` with
:math:`T_n = (b_{n+1} \times b_n) / |b_{n+1} \times b_n|`, so the segment
:math:`[\gamma_n, \gamma_{n+1}]` is perpendicular to both :math:`b_n` and :math:`b_{n+1}`: it is
the *core segment* of the link joining the hinge along :math:`b_n` to the hinge along
:math:`b_{n+1}`, and its end points are the *marked points*. Hence

* hinge :math:`n` (:math:`0 \le n < N`) is the segment of length ``h`` centred at
  :math:`\gamma_n` along :math:`b_n`, with end points :math:`P_n^\pm = \gamma_n \pm (h/2) b_n`;
* link :math:`n` is the tetrahedron :math:`P_n^+ P_n^- P_{n+1}^+ P_{n+1}^-` spanned by hinges
  :math:`n` and :math:`n+1`, where hinge :math:`N` is hinge 0 (:math:`\gamma_N = \gamma_0`,
  :math:`b_N = s\, b_0`: for ``'anti'`` the labels :math:`\pm` of hinge 0 are swapped in the last
  link, the segment is the same).

Because :math:`T_n \perp b_n, b_{n+1}` the edge lengths of link :math:`n` are

* :math:`|P_n^+ P_n^-| = |P_{n+1}^+ P_{n+1}^-| = h` (the two hinge edges),
* :math:`|P_n^\pm P_{n+1}^\pm| = \sqrt{\varepsilon^2 + h^2 (1 - c)/2}`  (``'short'`` pair),
* :math:`|P_n^\pm P_{n+1}^\mp| = \sqrt{\varepsilon^2 + h^2 (1 + c)/2}`  (``'long'`` pair),

and its volume is :math:`h^2 \varepsilon \sin\nu / 6`: with :math:`\langle b_n, b_{n+1}\rangle = c`
constant every link is the same disphenoid (opposite edges equal, four congruent faces with
sides :math:`h`, :math:`l_-`, :math:`l_+`), which is what makes the hinged network homogeneous.

The default hinge length is ``HINGE_RATIO * eps`` with ``HINGE_RATIO = 1``: for the Bricard
ring (N = 6, c = 0) the faces are isosceles triangles with base :math:`h` and legs
:math:`\sqrt{3/2}\, h`, the proportions of the classic paper toy (Schattschneider & Walker,
*M. C. Escher Kaleidocycles*), and neighbouring links do not collide in the turning-over motion
of the rings drawn here (see :func:`link_collisions`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from ..moduli.configuration import Configuration

__all__ = [
    "HINGE_RATIO", "Linkage", "linkage", "link_edge_lengths", "disphenoid_edge_lengths",
    "TETRA_FACES", "TETRA_EDGES", "link_collisions",
]

#: default hinge length / segment length eps
HINGE_RATIO = 1.0

#: faces of a tetrahedron (P_n^+, P_n^-, P_{n+1}^+, P_{n+1}^-) = (0, 1, 2, 3), outward when the
#: signed volume det(v1 - v0, v2 - v0, v3 - v0) is positive
TETRA_FACES = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
#: edges of a tetrahedron and their kind
TETRA_EDGES = ((0, 1), (2, 3), (0, 2), (1, 3), (0, 3), (1, 2))
EDGE_KINDS = ("hinge", "hinge", "short", "short", "long", "long")


def disphenoid_edge_lengths(c: float, eps: float = 1.0, hinge_length: float | None = None
                            ) -> dict[str, float]:
    """Edge lengths of the link disphenoid: 'hinge', 'short' (P^+-P^+), 'long' (P^+-P^-).

    See the module docstring (section sec:hinged-linkage) for the formulas.
    """
    h = HINGE_RATIO * eps if hinge_length is None else float(hinge_length)
    return {"hinge": h, "short": float(np.sqrt(eps**2 + h**2 * (1 - c) / 2)),
            "long": float(np.sqrt(eps**2 + h**2 * (1 + c) / 2))}


@dataclass(frozen=True, eq=False)
class Linkage:
    """The N tetrahedral links of a configuration in R^3.

    Attributes
    ----------
    gamma : ndarray (N+1, 3)
        Marked points gamma_0..gamma_N (Darboux form), translated by ``origin``.
    hinges : ndarray (N+1, 3)
        b_0..b_N with b_N = s b_0.
    tetrahedra : ndarray (N, 4, 3)
        Link n: (P_n^+, P_n^-, P_{n+1}^+, P_{n+1}^-), relabelled so that the signed volume is
        positive (then :data:`TETRA_FACES` are outward).
    eps, hinge_length : float
    """

    gamma: np.ndarray
    hinges: np.ndarray
    tetrahedra: np.ndarray
    eps: float
    hinge_length: float
    orientation: str

    @property
    def n(self) -> int:
        return int(self.tetrahedra.shape[0])

    @property
    def volumes(self) -> np.ndarray:
        """Signed volumes of the links (all positive by construction)."""
        t = self.tetrahedra
        return np.linalg.det(np.stack([t[:, 1] - t[:, 0], t[:, 2] - t[:, 0],
                                       t[:, 3] - t[:, 0]], axis=1)) / 6.0

    @property
    def centre(self) -> np.ndarray:
        """Mean of the marked points gamma_0..gamma_{N-1}."""
        return self.gamma[:-1].mean(axis=0)

    def boundary(self) -> np.ndarray:
        """The boundary curve gamma_n + (h/2) b_n, n = 0..N (fig:twisting), shape (N+1, 3)."""
        return self.gamma + 0.5 * self.hinge_length * self.hinges

    def to_dict(self) -> dict:
        return {"n": self.n, "orientation": self.orientation, "eps": self.eps,
                "hinge_length": self.hinge_length, "gamma": self.gamma.tolist(),
                "tetrahedra": self.tetrahedra.tolist(),
                "edge_lengths": link_edge_lengths(self).tolist()}


def linkage(config: Configuration, eps: float = 1.0, hinge_length: float | None = None,
            origin: np.ndarray | None = None, centred: bool = False) -> Linkage:
    """The tetrahedral links of ``config`` (section sec:hinged-linkage, eqn:Darboux_form).

    Parameters
    ----------
    config : Configuration
    eps : float
        Segment length (length of the core segments), > 0.
    hinge_length : float, optional
        Length h of the hinge edges; default ``HINGE_RATIO * eps``.
    origin : array (3,), optional
        Position of gamma_0 (default 0).
    centred : bool
        Translate so that the mean of the marked points is 0 (overrides ``origin``).

    Examples
    --------
    >>> import numpy as np
    >>> from kaleidospace.moduli import Configuration
    >>> from kaleidospace.viz.geometry import linkage, link_edge_lengths
    >>> t = np.arange(6) * np.pi / 3
    >>> b = np.stack([np.cos(t), np.sin(t), 0 * t], axis=1)
    >>> L = linkage(Configuration(b, "oriented"))
    >>> L.tetrahedra.shape
    (6, 4, 3)
    """
    if not isinstance(config, Configuration):
        raise InvalidInputError("linkage needs a Configuration")
    if not (np.isfinite(eps) and eps > 0):
        raise InvalidInputError(f"eps must be a positive number, got {eps!r}")
    h = HINGE_RATIO * eps if hinge_length is None else float(hinge_length)
    if not (np.isfinite(h) and h > 0):
        raise InvalidInputError(f"hinge_length must be a positive number, got {hinge_length!r}")
    gamma = config.curve(eps)
    if centred:
        gamma = gamma - gamma[:-1].mean(axis=0)
    elif origin is not None:
        gamma = gamma + np.asarray(origin, dtype=float)
    b = np.vstack([config.hinges, config.sign * config.hinges[:1]])
    plus, minus = gamma + 0.5 * h * b, gamma - 0.5 * h * b
    tets = np.stack([plus[:-1], minus[:-1], plus[1:], minus[1:]], axis=1)
    vol = np.linalg.det(np.stack([tets[:, 1] - tets[:, 0], tets[:, 2] - tets[:, 0],
                                  tets[:, 3] - tets[:, 0]], axis=1))
    flip = vol < 0
    # swapping the two ends of the second hinge reverses the orientation of the simplex
    tets[flip] = tets[flip][:, [0, 1, 3, 2]]
    return Linkage(gamma, b, tets, float(eps), h, config.orientation)


def link_edge_lengths(link: Linkage) -> np.ndarray:
    """Edge lengths of every link, shape (N, 6), in the order of :data:`TETRA_EDGES`."""
    t = link.tetrahedra
    return np.stack([np.linalg.norm(t[:, i] - t[:, j], axis=1) for i, j in TETRA_EDGES], axis=1)


def _separated(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """Separating-axis test for two tetrahedra (4, 3): True if their interiors are disjoint."""
    axes = []
    for t in (a, b):
        for f in TETRA_FACES:
            axes.append(np.cross(t[f[1]] - t[f[0]], t[f[2]] - t[f[0]]))
    ea = [a[j] - a[i] for i, j in TETRA_EDGES]
    eb = [b[j] - b[i] for i, j in TETRA_EDGES]
    axes.extend(np.cross(u, v) for u in ea for v in eb)
    for ax in axes:
        nrm = np.linalg.norm(ax)
        if nrm < 1e-12:
            continue
        ax = ax / nrm
        pa, pb = a @ ax, b @ ax
        if pa.max() <= pb.min() + tol or pb.max() <= pa.min() + tol:
            return True
    return False


def link_collisions(link: Linkage, tol: float = 1e-9) -> list[tuple[int, int]]:
    """Pairs (i, j) of links whose interiors overlap (separating-axis test).

    Neighbouring links share a hinge edge and touch along it; they count as overlapping only if
    they penetrate by more than ``tol``.
    """
    out = []
    t = link.tetrahedra
    for i in range(link.n):
        for j in range(i + 1, link.n):
            if not _separated(t[i], t[j], tol):
                out.append((i, j))
    return out
