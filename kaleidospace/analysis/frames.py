r"""Discrete Frenet frames, curvature and torsion angles of discrete space curves.

Conventions (paper, section "Hinged network and discrete space curve"):

* tangent (def:tangent): :math:`T_n = (\gamma_{n+1} - \gamma_n) / \varepsilon_n`;
* Frenet binormal (def:normal_binormal): :math:`B_n = T_{n-1} \times T_n / |T_{n-1} \times T_n|`,
  or :math:`B_{n-1}` when :math:`T_{n-1} \times T_n = 0` (for :math:`n = 0` we take the first
  non-degenerate :math:`B_k`, :math:`k > 0`: the paper's rule for :math:`n < 0` read forwards
  round the closed curve);
* the **modified frame** :math:`\Phi_n = [T_n, \widetilde N_n, b_n] \in SO(3)`,
  :math:`b_0 = B_0`, :math:`b_n = \pm B_n` such that
  :math:`\langle b_n \times b_{n-1}, T_{n-1}\rangle \ge 0` and
  :math:`\langle b_{n-1}, b_n\rangle \ne -1`, :math:`\widetilde N_n = b_n \times T_n`;
* (def:discrete_frenet_eq) :math:`\Phi_{n+1} = \Phi_n L_n`,
  :math:`L_n = R_1(-\nu_{n+1}) R_3(\kappa_{n+1})`, with the signed curvature angle
  :math:`\kappa_n \in [-\pi, \pi)` and the torsion angle :math:`\nu_n \in [0, \pi)`. By
  (def:angle), :math:`\cos\kappa_n = \langle T_n, T_{n-1}\rangle`,
  :math:`\sin\kappa_n = -\langle T_{n-1}, \widetilde N_n\rangle`,
  :math:`\cos\nu_n = \langle b_n, b_{n-1}\rangle`,
  :math:`\sin\nu_n = \langle b_n, \widetilde N_{n-1}\rangle`; the sign rule for :math:`b_n` is
  exactly :math:`\sin\nu_n \ge 0`.

The angles are computed with ``atan2`` from these inner products, which needs only
:math:`\langle T_{n-1}, b_n\rangle = 0`; it does **not** need the ordinary curvature
:math:`|T_{n-1} \times T_n|` to be non-zero, so the frame and the angles pass continuously
through states where an ordinary curvature vanishes (the Frenet :math:`B_n` flips there, the
modified :math:`b_n` does not; :math:`B_n = \operatorname{sign}(\sin\kappa_n)\, b_n`).

**Hinges and curves.** For the Darboux form (eqn:Darboux_form) of hinges :math:`\beta_n`,
:math:`T_{n-1} = \beta_n \times \beta_{n-1} / |\beta_n \times \beta_{n-1}|`, so
:math:`\langle \beta_n \times \beta_{n-1}, T_{n-1}\rangle > 0`: the hinges themselves satisfy the
sign rule and :math:`\Phi_n = [T_n, \beta_n \times T_n, \beta_n]` is a modified frame
(:func:`frame_from_hinges`, the *hinge convention*). The paper's normalisation
:math:`b_0 = B_0` differs from it by the global sign
:math:`\sigma = \operatorname{sign}\sin\kappa_0 = \operatorname{sign}\det(s\beta_{N-1}, \beta_0,
\beta_1)`: the frame of the curve (:func:`frame_from_curve`) has :math:`b_n = \sigma \beta_n`
for all n, and the same orientation :math:`b_N = s\, b_0` as the hinges. Flipping the global
sign maps :math:`\kappa \to -\kappa` and keeps :math:`\nu`.

For a closed curve of length N the frame is quasi-periodic:
:math:`\Phi_{n+N} = \Phi_n D_s`, :math:`D_s = \mathrm{diag}(1, s, s)` (the rotation by
:math:`\pi` about :math:`T_n` when anti-oriented), so :math:`L_{n+N} = D_s L_n D_s`, i.e.
:math:`\nu_{n+N} = \nu_n` but :math:`\kappa_{n+N} = s\,\kappa_n` (:math:`\sin\kappa_n =
-\langle T_{n-1}, \widetilde N_n\rangle` and :math:`\widetilde N_{n+N} = s\widetilde N_n`): the
signed curvature angle is *anti*-periodic for an anti-oriented frame. Arrays of angles hold
:math:`\kappa_0..\kappa_{N-1}` and :math:`\nu_0..\nu_{N-1}`; :math:`\kappa_N = s\kappa_0`,
:math:`\nu_N = \nu_0`.

Examples
--------
>>> import numpy as np
>>> from kaleidospace.moduli import darboux_curve
>>> t = 2 * np.pi * np.arange(7) / 7
>>> b = np.stack([0.6 * np.cos(t), 0.6 * np.sin(t), np.full(7, 0.8)], axis=1)  # a helix
>>> fr = frame_from_hinges(b, "oriented")
>>> bool(np.allclose(np.cos(fr.torsion_angle), np.einsum("ij,ij->i", b, np.roll(b, 1, 0))))
True
>>> rt = frame_round_trip(b, "oriented")
>>> rt.hinge_error < 1e-12 and rt.curve_error < 1e-12
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..moduli.curve import DEGENERATE_CROSS_TOL, darboux_curve
from ..moduli.validation import (
    check_hinges,
    check_orientation,
    check_positive_int,
    orientation_sign,
)
from ..numerics.hinges import check_sign, predecessors, successors
from ..results import DETAIL, Result, Status

__all__ = [
    "Frame", "CurveReconstruction", "FrameRoundTrip", "rotation_1", "rotation_3",
    "frame_transport", "tangents", "frame_from_hinges", "frame_from_curve",
    "frame_angles", "reconstruct_curve", "frame_round_trip", "hinge_frame_sign",
    "HingeFrameKernel", "ROUND_TRIP_TOL",
]

#: a round trip of :func:`frame_round_trip` succeeds when its errors are below this
ROUND_TRIP_TOL = 1e-12


# ---------------------------------------------------------------------------- rotations
def rotation_1(theta: np.ndarray | float) -> np.ndarray:
    r""":math:`R_1(\theta)`, rotation about :math:`e_1`; vectorised, shape (..., 3, 3)."""
    th = np.asarray(theta, dtype=float)
    c, s = np.cos(th), np.sin(th)
    o, z = np.ones_like(th), np.zeros_like(th)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1),
                     np.stack([z, s, c], -1)], -2)


def rotation_3(theta: np.ndarray | float) -> np.ndarray:
    r""":math:`R_3(\theta)`, rotation about :math:`e_3`; vectorised, shape (..., 3, 3)."""
    th = np.asarray(theta, dtype=float)
    c, s = np.cos(th), np.sin(th)
    o, z = np.ones_like(th), np.zeros_like(th)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1),
                     np.stack([z, z, o], -1)], -2)


def frame_transport(kappa_next: np.ndarray | float, nu_next: np.ndarray | float) -> np.ndarray:
    r""":math:`L_n = R_1(-\nu_{n+1}) R_3(\kappa_{n+1})` (def:discrete_frenet_eq), (..., 3, 3)."""
    return rotation_1(-np.asarray(nu_next, dtype=float)) @ rotation_3(kappa_next)


# ---------------------------------------------------------------------------- the frame
@dataclass(frozen=True)
class Frame:
    r"""The modified frame :math:`\Phi_n = [T_n, \widetilde N_n, b_n]` of a closed curve.

    Attributes
    ----------
    tangent, normal, binormal : ndarray (N, 3)
        :math:`T_n`, :math:`\widetilde N_n = b_n \times T_n`, :math:`b_n` for n = 0..N-1.
    sign : int
        Orientation of b: :math:`b_N = s\, b_0` (+1 oriented, -1 anti-oriented).
    curvature_angle : ndarray (N,)
        Signed :math:`\kappa_n \in [-\pi, \pi)`, angle from :math:`T_{n-1}` to :math:`T_n`.
    torsion_angle : ndarray (N,)
        :math:`\nu_n \in [0, \pi)`, angle from :math:`b_{n-1}` to :math:`b_n`.
    segment_length : ndarray (N,)
        :math:`\varepsilon_n = |\gamma_{n+1} - \gamma_n|` (for a frame of hinges: the ``eps``
        passed in).
    method : str
        ``'hinges'`` (hinge convention) or ``'curve'`` (def:normal_binormal, paper's sign).
    degenerate : tuple of int
        Indices n where :math:`|T_{n-1} \times T_n|` was below the tolerance and the Frenet
        :math:`B_n` was taken from a neighbour (only for ``method='curve'``).
    closure_error : float
        :math:`|\gamma_N - \gamma_0|` of the curve the frame came from.
    """

    tangent: np.ndarray = field(metadata=DETAIL)
    normal: np.ndarray = field(metadata=DETAIL)
    binormal: np.ndarray = field(metadata=DETAIL)
    sign: int
    curvature_angle: np.ndarray
    torsion_angle: np.ndarray
    segment_length: np.ndarray
    method: str
    degenerate: tuple[int, ...] = field(default=())
    closure_error: float = 0.0

    derived = ("n", "orientation")

    @property
    def n(self) -> int:
        return int(self.tangent.shape[0])

    @property
    def orientation(self) -> str:
        return "oriented" if self.sign == 1 else "anti"

    @property
    def matrices(self) -> np.ndarray:
        r""":math:`\Phi_n` as (N, 3, 3) arrays with columns :math:`T_n, \widetilde N_n, b_n`."""
        return np.stack([self.tangent, self.normal, self.binormal], axis=-1)

    @property
    def hinges(self) -> np.ndarray:
        """The frame's :math:`b_n` (N, 3): hinges of a Kaleidocycle."""
        return self.binormal.copy()

    def orthonormality_error(self) -> float:
        r"""max over n of :math:`\|\Phi_n^T \Phi_n - I\|_\max` and :math:`|\det\Phi_n - 1|`."""
        phi = self.matrices
        e1 = np.abs(np.einsum("nji,njk->nik", phi, phi) - np.eye(3)).max()
        e2 = np.abs(np.linalg.det(phi) - 1.0).max()
        return float(max(e1, e2))


def _reduce_curvature(kappa: np.ndarray) -> np.ndarray:
    r"""``atan2`` values reduced in place to :math:`[-\pi, \pi)`: it returns :math:`\pi`, not
    :math:`-\pi`, for a curvature angle of :math:`\pm\pi` (def:angle)."""
    if kappa.size and not kappa[kappa.argmax()] < np.pi:  # rare: test before masking
        np.subtract(kappa, 2 * np.pi, out=kappa, where=kappa >= np.pi)
    return kappa


def frame_angles(tangent: np.ndarray, normal: np.ndarray, binormal: np.ndarray,
                 sign: int) -> tuple[np.ndarray, np.ndarray]:
    r"""Signed curvature angles :math:`\kappa_n \in [-\pi, \pi)` and torsion angles
    :math:`\nu_n \in [0, \pi)` of a modified frame (def:discrete_frenet_eq, def:angle).

    :math:`\kappa_n = \operatorname{atan2}(-\langle T_{n-1}, \widetilde N_n\rangle,
    \langle T_{n-1}, T_n\rangle)`, :math:`\nu_n = \operatorname{atan2}(\langle b_n,
    \widetilde N_{n-1}\rangle, \langle b_n, b_{n-1}\rangle)`, n = 0..N-1, with
    :math:`\Phi_{-1} = \Phi_{N-1} D_s`. Vectorised, O(N). (For the frame of hinges,
    :class:`HingeFrameKernel` computes the same :math:`\kappa` without the general frame.)
    """
    t_prev = predecessors(tangent, 1)
    n_prev = predecessors(normal, sign)
    b_prev = predecessors(binormal, sign)
    kappa = _reduce_curvature(np.arctan2(-np.einsum("ij,ij->i", t_prev, normal),
                                         np.einsum("ij,ij->i", t_prev, tangent)))
    sin_nu = np.einsum("ij,ij->i", binormal, n_prev)
    # the sign rule makes sin(nu) >= 0; only round-off can make it negative
    nu = np.arctan2(np.maximum(sin_nu, 0.0), np.einsum("ij,ij->i", binormal, b_prev))
    return kappa, nu


class HingeFrameKernel:
    r"""The hinge-convention frame (:func:`frame_from_hinges`) of N hinges in a lean form:
    :math:`T_n = b_{n+1} \times b_n / |b_{n+1} \times b_n|` (eqn:Darboux_form),
    :math:`\widetilde N_n = b_n \times T_n` and :math:`\kappa_n` (def:angle), n = 0..N-1,
    with :math:`b_N = s\, b_0` (the successor rule of :mod:`kaleidospace.numerics.hinges`) and
    :math:`T_{-1} = T_{N-1}`.

    The one implementation of these formulas for hinges: :func:`tangents`,
    :func:`frame_from_hinges` and the flows' right-hand side
    (:class:`~kaleidospace.analysis.flows.integrator.FlowField`) use it. It is built for many
    calls at one (N, s) (an ODE right-hand side): every vector is stored by components, each
    component a row of length M = N + 1 of one flat buffer allocated once, rows x, y, z, x, y.
    A shift of the components by one is then an offset of M and a shift of n by one an offset
    of 1, so each cross product, written out by components, is two products of contiguous
    slices: no ``np.cross``, ``np.roll`` or ``einsum``, and no (3, N) intermediate allocated
    per call. The three-term sums are one small matrix product each. The values
    are those of the general formulas (``np.cross``, :func:`frame_angles`) up to round-off in
    the order of the three-term sums.

    :meth:`tangents` and :meth:`frame` return **padded** (3, N + 1) arrays: row i holds
    component i, columns 0..N-1 the values for n = 0..N-1, column N is padding (finite,
    meaningless). They are views of the kernel's buffers, overwritten by the next call; one
    kernel serves one caller at a time (not thread-safe).

    Parameters
    ----------
    n : int
        Number of hinges.
    sign : {1, -1}
        Orientation :math:`s` (:math:`b_N = s\, b_0`).

    Examples
    --------
    >>> t = 2 * np.pi * np.arange(7) / 7
    >>> b = np.stack([0.6 * np.cos(t), 0.6 * np.sin(t), np.full(7, 0.8)], axis=1)
    >>> tan, nrm, kappa = HingeFrameKernel(7, 1).frame(b)
    >>> fr = frame_from_hinges(b, "oriented")
    >>> bool(np.allclose(tan[:, :7].T, fr.tangent) and np.allclose(nrm[:, :7].T, fr.normal))
    True
    >>> bool(np.allclose(kappa, fr.curvature_angle))
    True
    """

    def __init__(self, n: int, sign: int) -> None:
        self.n, self.sign = n, s = check_positive_int(n, "n"), check_sign(sign)
        m = self._m = n + 1
        # flat buffers of five rows of length M (+ one element read by the last slice):
        # b: columns b_0..b_N; t: columns T_{-1}, T_0..T_{N-1}
        b = self._b = np.zeros(5 * m + 1)
        t = self._t = np.zeros(5 * m + 1)
        self._cross = np.zeros(3 * m)
        self._normal = np.zeros(3 * m)
        self._tmp = np.zeros(3 * m)
        self._ones, self._minus_ones = np.ones(3), -np.ones(3)
        self._norms = np.zeros(m)
        grid = b[: 3 * m].reshape(3, m)
        self._b_head, self._b_wrap = grid[:, :n], grid[:, n]
        self._b_xy, self._b_xy_again = b[: 2 * m], b[3 * m: 5 * m]
        # at flat index i M + n (i = 0, 1, 2): _b_1 holds component i + 1 (mod 3) of b_n,
        # _b_2 component i + 2; _b_next1, _b_next2 the same of b_{n+1}; likewise _tan_1, _tan_2
        # of T_n and _t_prev component i of T_{n-1}
        self._b_1, self._b_2 = b[m: 4 * m], b[2 * m: 5 * m]
        self._b_next1, self._b_next2 = b[m + 1: 4 * m + 1], b[2 * m + 1: 5 * m + 1]
        t_grid = t[: 3 * m].reshape(3, m)
        self._tan_flat = t[1: 3 * m + 1]
        self._tan = self._tan_flat.reshape(3, m)
        self._t_first, self._t_last = t_grid[:, 0], t_grid[:, n]
        self._t_xy, self._t_xy_again = t[: 2 * m], t[3 * m: 5 * m]
        self._t_prev = t[: 3 * m]
        self._tan_1, self._tan_2 = t[m + 1: 4 * m + 1], t[2 * m + 1: 5 * m + 1]
        self._wrap_sign = float(s)

    def tangents(self, hinges: np.ndarray) -> np.ndarray:
        r""":math:`T_0..T_{N-1}` of (N, 3) hinges, padded (3, N + 1) (class docstring).

        Raises
        ------
        InvalidInputError
            If some :math:`b_{n+1} \times b_n` vanishes (norm below
            :data:`~kaleidospace.moduli.curve.DEGENERATE_CROSS_TOL`).
        """
        b = np.asarray(hinges, dtype=float)
        np.copyto(self._b_head, b.T)
        np.multiply(b[0], self._wrap_sign, out=self._b_wrap)  # b_N = s b_0
        np.copyto(self._b_xy_again, self._b_xy)
        cr, tmp, norms, m = self._cross, self._tmp, self._norms, self._m
        np.multiply(self._b_next1, self._b_2, out=cr)  # b_{n+1} x b_n, by components
        np.multiply(self._b_next2, self._b_1, out=tmp)
        np.subtract(cr, tmp, out=cr)
        np.multiply(cr, cr, out=tmp)
        np.sqrt(np.dot(self._ones, tmp.reshape(3, m), out=norms), out=norms)
        norms[-1] = 1.0  # the padding column: no 0 / 0
        valid = norms[: self.n]
        # argmin finds a NaN first; as in the general formula only a finite norm below the
        # bound raises, a NaN one does not
        k = int(valid.argmin())
        if not valid[k] >= DEGENERATE_CROSS_TOL and np.any(valid < DEGENERATE_CROSS_TOL):
            raise InvalidInputError(f"the tangent T_{k} is undefined: b_{k + 1} x b_{k} = 0")
        np.divide(cr.reshape(3, m), norms, out=self._tan)
        return self._tan

    def frame(self, hinges: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r"""``(T, N, kappa)``: :math:`T_n` and :math:`\widetilde N_n = b_n \times T_n`, padded
        (3, N + 1) (class docstring), and :math:`\kappa_n \in [-\pi, \pi)`, a new (N,) array,
        of (N, 3) hinges. Raises :class:`InvalidInputError` as :meth:`tangents`."""
        tan = self.tangents(hinges)
        m = self._m
        np.copyto(self._t_first, self._t_last)  # T_{-1} = T_{N-1}
        np.copyto(self._t_xy_again, self._t_xy)
        nrm, tmp = self._normal, self._tmp
        np.multiply(self._b_1, self._tan_2, out=nrm)  # b_n x T_n, by components
        np.multiply(self._b_2, self._tan_1, out=tmp)
        np.subtract(nrm, tmp, out=nrm)
        t_prev = self._t_prev
        np.multiply(t_prev, nrm, out=tmp)
        minus_sin = np.dot(self._minus_ones, tmp.reshape(3, m))[: self.n]
        np.multiply(t_prev, self._tan_flat, out=tmp)
        cos = np.dot(self._ones, tmp.reshape(3, m))[: self.n]
        kappa = np.arctan2(minus_sin, cos)
        _reduce_curvature(kappa)
        return tan, nrm.reshape(3, m), kappa


def tangents(hinges: np.ndarray, sign: int) -> np.ndarray:
    r"""Darboux tangents :math:`T_n = b_{n+1} \times b_n / |b_{n+1} \times b_n|`
    (eqn:Darboux_form), n = 0..N-1, :math:`b_N = s\, b_0` (by :class:`HingeFrameKernel`).

    Raises
    ------
    InvalidInputError
        If some :math:`b_{n+1} \times b_n` vanishes.
    """
    b = np.asarray(hinges, dtype=float)
    n = b.shape[0]
    return HingeFrameKernel(n, sign).tangents(b)[:, :n].T.copy()


def hinge_frame_sign(hinges: np.ndarray, orientation: str | int) -> int:
    r""":math:`\sigma` with :math:`b_n = \sigma\beta_n` for the paper's :math:`b_0 = B_0`:
    :math:`\operatorname{sign}\det(s\beta_{N-1}, \beta_0, \beta_1)` (= sign of
    :math:`\sin\kappa_0` in the hinge convention; +1 when it vanishes)."""
    b = np.asarray(hinges, dtype=float)
    s = orientation_sign(check_orientation(orientation))
    d = float(np.linalg.det(np.stack([s * b[-1], b[0], b[1]])))
    return -1 if d < 0 else 1


def frame_from_hinges(hinges: np.ndarray, orientation: str | int, eps: float = 1.0,
                      paper_sign: bool = False) -> Frame:
    r"""Modified frame of the Darboux curve :math:`\gamma^{b,\varepsilon}` of hinges.

    Parameters
    ----------
    hinges : array_like (N, 3)
        Unit vectors :math:`\beta_n` with :math:`\beta_{n+1} \times \beta_n \ne 0`.
    orientation : {'oriented', 'anti'}
    eps : float
        Segment length (only stored).
    paper_sign : bool
        ``False`` (default): the hinge convention :math:`b_n = \beta_n`. ``True``: the paper's
        :math:`b_0 = B_0`, i.e. :math:`b_n = \sigma\beta_n` (:func:`hinge_frame_sign`); this is
        what :func:`frame_from_curve` returns for the Darboux curve.

    Returns
    -------
    Frame
        ``method='hinges'``. Valid where an ordinary curvature vanishes.
    """
    s = orientation_sign(check_orientation(orientation))
    b = check_hinges(hinges)
    if paper_sign:
        b = hinge_frame_sign(b, s) * b
    n = b.shape[0]
    tan, nrm, _ = HingeFrameKernel(n, s).frame(b)
    t, nrm = tan[:, :n].T.copy(), nrm[:, :n].T.copy()
    kappa, nu = frame_angles(t, nrm, b, s)
    return Frame(t, nrm, b, s, kappa, nu, np.full(b.shape[0], float(eps)), "hinges")


def frame_from_curve(gamma: np.ndarray, endpoint: bool = True,
                     degenerate_tol: float = 1e-12) -> Frame:
    r"""Modified frame of a closed discrete curve by def:normal_binormal and the sign rule.

    Parameters
    ----------
    gamma : array_like
        ``endpoint=True`` (default): :math:`\gamma_0..\gamma_N`, shape (N+1, 3), as returned by
        :func:`~kaleidospace.moduli.curve.darboux_curve`; :math:`T_{N-1}` uses the given
        :math:`\gamma_N` and the curve is continued periodically (its closure error is
        reported, not enforced). ``endpoint=False``: the N vertices :math:`\gamma_0..\gamma_{N-1}`
        of a closed curve.
    degenerate_tol : float
        :math:`|T_{n-1} \times T_n|` below this counts as zero (Frenet :math:`B_n` taken from
        a neighbour, see the module docstring); the indices are reported in ``degenerate``.

    Returns
    -------
    Frame
        ``method='curve'``; ``sign`` is the detected orientation (:math:`b_N = \pm b_0`).

    Raises
    ------
    InvalidInputError
        For coincident consecutive vertices, or a straight curve (no Frenet binormal at all).
    """
    g = np.asarray(gamma, dtype=float)
    if g.ndim != 2 or g.shape[1] != 3 or g.shape[0] < 3 + (1 if endpoint else 0):
        raise InvalidInputError(f"gamma must have shape (M, 3) with enough points, got {g.shape}")
    if not np.all(np.isfinite(g)):
        raise InvalidInputError("gamma has non-finite entries")
    verts = g[:-1] if endpoint else g
    end = g[-1] if endpoint else g[0]
    steps = np.vstack([verts[1:], end[None]]) - verts
    lengths = np.linalg.norm(steps, axis=1)
    if np.any(lengths <= 0.0):
        k = int(np.argmin(lengths))
        raise InvalidInputError(f"gamma_{k} = gamma_{k + 1}: the tangent is undefined")
    t = steps / lengths[:, None]
    big_b, good = _frenet_binormals(t, degenerate_tol)
    b, s = _sign_rule(t, big_b, degenerate_tol)
    nrm = np.cross(b, t)
    kappa, nu = frame_angles(t, nrm, b, s)
    return Frame(t, nrm, b, s, kappa, nu, lengths, "curve",
                 tuple(int(k) for k in np.flatnonzero(~good)),
                 float(np.linalg.norm(end - verts[0])) if endpoint else 0.0)


def _frenet_binormals(t: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Frenet binormals B_n = T_{n-1} x T_n / |.| (def:normal_binormal), B_{n-1} where the
    cross product vanishes (below ``tol``); and the mask of the non-degenerate n."""
    cr = np.cross(predecessors(t, 1), t)  # T_{n-1} x T_n, T_{-1} = T_{N-1}
    crn = np.linalg.norm(cr, axis=1)
    good = crn > tol
    if not good.any():
        raise InvalidInputError("the curve is straight: no Frenet binormal is defined")
    big_b = np.zeros_like(cr)
    big_b[good] = cr[good] / crn[good, None]
    if not good[0]:
        big_b[0] = big_b[int(np.argmax(good))]
    for k in range(1, t.shape[0]):  # B_n = B_{n-1} where T_{n-1} x T_n = 0 (sequential)
        if not good[k]:
            big_b[k] = big_b[k - 1]
    return big_b, good


def _sign_rule(t: np.ndarray, big_b: np.ndarray, tol: float) -> tuple[np.ndarray, int]:
    """Modified binormals b_0 = B_0, b_n = +-B_n by the sign rule for n = 1..N (B_N = B_0),
    and the orientation s with b_N = s b_0."""
    n = t.shape[0]
    b_ext = np.empty((n + 1, 3))
    b_ext[0] = big_b[0]
    t_ext = np.vstack([t, t[:1]])
    big_ext = np.vstack([big_b, big_b[:1]])
    for k in range(1, n + 1):
        cand, prev = big_ext[k], b_ext[k - 1]
        test = float(np.dot(np.cross(cand, prev), t_ext[k - 1]))
        if abs(test) > tol:
            b_ext[k] = cand if test > 0 else -cand
        else:  # b_n = +-b_{n-1}: choose <b_{n-1}, b_n> = +1, never -1
            b_ext[k] = cand if np.dot(cand, prev) >= 0 else -cand
    return b_ext[:n], 1 if float(np.dot(b_ext[n], b_ext[0])) > 0 else -1


# ---------------------------------------------------------------------------- reconstruction
@dataclass
class CurveReconstruction(Result):
    r"""Curve and frames rebuilt from :math:`(\Phi_0, \kappa, \nu, \varepsilon)`.

    ``gamma`` (N+1, 3) holds :math:`\gamma_0..\gamma_N`, ``frames`` (N+1, 3, 3)
    :math:`\Phi_0..\Phi_N`, ``monodromy`` :math:`\Phi_0^T \Phi_N` (= diag(1, s, s) for a
    closed curve of orientation s), ``closure_error`` :math:`|\gamma_N - \gamma_0|`.
    """

    gamma: np.ndarray
    frames: np.ndarray = field(metadata=DETAIL)
    monodromy: np.ndarray
    closure_error: float


def reconstruct_curve(phi0: np.ndarray, kappa: np.ndarray, nu: np.ndarray,
                      eps: np.ndarray | float = 1.0, gamma0: np.ndarray | None = None,
                      sign: int = 1) -> CurveReconstruction:
    r"""Integrate (def:discrete_frenet_eq) :math:`\Phi_{n+1} = \Phi_n R_1(-\nu_{n+1})
    R_3(\kappa_{n+1})` and :math:`\gamma_{n+1} = \gamma_n + \varepsilon_n T_n`.

    Parameters
    ----------
    phi0 : (3, 3) the frame :math:`\Phi_0` (columns :math:`T_0, \widetilde N_0, b_0`).
    kappa, nu : (N,) angles :math:`\kappa_0..\kappa_{N-1}`, :math:`\nu_0..\nu_{N-1}`, read
        periodically (:math:`\kappa_N = \kappa_0`), as stored in :class:`Frame`.
    eps : segment lengths (scalar or (N,)).
    gamma0 : start point (default 0).
    """
    kappa = np.asarray(kappa, dtype=float)
    nu = np.asarray(nu, dtype=float)
    n = kappa.size
    eps_arr = np.broadcast_to(np.asarray(eps, dtype=float), (n,))
    k_next = successors(kappa, sign)  # kappa_N = s kappa_0
    lmat = frame_transport(k_next, successors(nu, 1))  # L_n uses index n+1
    frames = np.empty((n + 1, 3, 3))
    frames[0] = np.asarray(phi0, dtype=float)
    for k in range(n):
        frames[k + 1] = frames[k] @ lmat[k]
    steps = eps_arr[:, None] * frames[:-1, :, 0]
    start = np.zeros(3) if gamma0 is None else np.asarray(gamma0, dtype=float)
    gamma = start + np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
    return CurveReconstruction(gamma, frames, frames[0].T @ frames[-1],
                               float(np.linalg.norm(gamma[-1] - gamma[0])),
                               status=Status.SUCCESS,
                               method="Phi_{n+1} = Phi_n L_n (def:discrete_frenet_eq)")


@dataclass
class FrameRoundTrip(Result):
    r"""Errors of the round trips hinges -> curve -> frame -> hinges and
    frame -> (kappa, nu) -> curve (``status`` success when every error is below
    :data:`ROUND_TRIP_TOL` and the orientation agrees).

    ``sigma`` is the global sign with (frame of the curve).b = sigma * hinges;
    ``hinge_error`` = max |b_frame - sigma * hinges|; ``curve_error`` = max |reconstructed
    gamma - Darboux gamma|; ``monodromy_error`` = max |Phi_0^T Phi_N - diag(1, s, s)|;
    ``orientation_ok``: the curve's frame has the orientation of the hinges; ``angle_error``:
    max difference of (kappa, nu) between the curve frame and sigma-adjusted hinge frame.
    """

    sigma: int
    hinge_error: float
    curve_error: float
    monodromy_error: float
    angle_error: float
    orientation_ok: bool


def frame_round_trip(hinges: np.ndarray, orientation: str | int,
                     eps: float = 1.0) -> FrameRoundTrip:
    """Run both round trips on hinges (see :class:`FrameRoundTrip`)."""
    s = orientation_sign(check_orientation(orientation))
    b = check_hinges(hinges)
    gamma = darboux_curve(b, s, eps=eps)
    fr = frame_from_curve(gamma)
    sigma = hinge_frame_sign(b, s)
    hinge_error = float(np.abs(fr.binormal - sigma * b).max())
    rec = reconstruct_curve(fr.matrices[0], fr.curvature_angle, fr.torsion_angle,
                            fr.segment_length, gamma[0], fr.sign)
    curve_error = float(np.abs(rec.gamma - gamma).max())
    mono = float(np.abs(rec.monodromy - np.diag([1.0, fr.sign, fr.sign])).max())
    hf = frame_from_hinges(b, s, eps=eps, paper_sign=True)
    dk = np.angle(np.exp(1j * (hf.curvature_angle - fr.curvature_angle)))
    angle_error = float(max(np.abs(dk).max(),
                            np.abs(hf.torsion_angle - fr.torsion_angle).max()))
    worst = max(hinge_error, curve_error, mono, angle_error)
    ok = worst < ROUND_TRIP_TOL and fr.sign == s
    return FrameRoundTrip(sigma, hinge_error, curve_error, mono, angle_error, fr.sign == s,
                          status=Status.SUCCESS if ok else Status.FAILED,
                          message="" if ok else f"round-trip error {worst:.3g} (orientation "
                                                f"{'kept' if fr.sign == s else 'changed'})",
                          method="hinges -> Darboux curve -> frame_from_curve -> "
                                 "reconstruct_curve")
