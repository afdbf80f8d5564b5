"""Frames, curvature and torsion angles (def:normal_binormal, def:discrete_frenet_eq, def:angle)."""

from __future__ import annotations

import numpy as np
import pytest

from kaleidospace.analysis.frames import (
    frame_from_curve,
    frame_from_hinges,
    frame_round_trip,
    frame_transport,
    hinge_frame_sign,
    reconstruct_curve,
)
from kaleidospace.errors import InvalidInputError
from kaleidospace.homotopy.newton import newton
from kaleidospace.moduli import KaleidocycleEquations, darboux_curve

ROUND_TRIP_TOL = 1e-12


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _kaleidocycle(n: int, orientation: str, seed: int) -> np.ndarray:
    eq = KaleidocycleEquations(n, orientation)
    b = _unit(np.random.default_rng(seed).normal(size=(n, 3)))
    r = newton(eq.residual, eq.jacobian, eq.join(b), row_sites=eq.row_sites,
               col_sites=eq.column_sites)
    assert r.success
    return _unit(eq.split(r.x)[0])


@pytest.mark.parametrize("orientation", ["oriented", "anti"])
@pytest.mark.parametrize("n,seed", [(7, 0), (9, 1), (11, 2)])
def test_round_trips_on_kaleidocycles(n: int, orientation: str, seed: int) -> None:
    b = _kaleidocycle(n, orientation, seed)
    rt = frame_round_trip(b, orientation)
    # frame of the Darboux curve: b_n = sigma * hinges, sigma = sign det(s b_{N-1}, b_0, b_1)
    assert rt.sigma == hinge_frame_sign(b, orientation)
    assert rt.hinge_error < ROUND_TRIP_TOL
    assert rt.curve_error < ROUND_TRIP_TOL
    assert rt.monodromy_error < ROUND_TRIP_TOL  # Phi_N = Phi_0 diag(1, s, s)
    assert rt.angle_error < ROUND_TRIP_TOL
    assert rt.orientation_ok


@pytest.mark.parametrize("orientation", ["oriented", "anti"])
def test_angles_of_a_kaleidocycle(orientation: str) -> None:
    b = _kaleidocycle(9, orientation, 3)
    fr = frame_from_hinges(b, orientation)
    s = 1 if orientation == "oriented" else -1
    c = np.einsum("ij,ij->i", b, np.vstack([b[1:], s * b[:1]]))
    # constant torsion: cos(nu_n) = c for every n, nu in [0, pi)
    assert np.abs(np.cos(fr.torsion_angle) - c.mean()).max() < 1e-12
    assert np.all((fr.torsion_angle >= 0) & (fr.torsion_angle < np.pi))
    assert np.all((fr.curvature_angle >= -np.pi) & (fr.curvature_angle < np.pi))
    assert fr.orthonormality_error() < 1e-13
    # def:angle: <T_n, T_{n-1}> = cos kappa_n, <b_n, N_{n-1}> = sin nu_n, <b_n, T_n> = 0
    t_prev = np.roll(fr.tangent, 1, axis=0)
    n_prev = np.roll(fr.normal, 1, axis=0)
    n_prev[0] *= s
    assert np.abs(np.einsum("ij,ij->i", fr.tangent, t_prev)
                  - np.cos(fr.curvature_angle)).max() < 1e-13
    assert np.abs(np.einsum("ij,ij->i", fr.binormal, n_prev)
                  - np.sin(fr.torsion_angle)).max() < 1e-13
    assert np.abs(np.einsum("ij,ij->i", fr.binormal, fr.tangent)).max() < 1e-13
    # def:discrete_frenet_eq: Phi_{n+1} = Phi_n L_n for n < N-1
    phi = fr.matrices
    lmat = frame_transport(fr.curvature_angle[1:], fr.torsion_angle[1:])
    assert np.abs(phi[:-1] @ lmat - phi[1:]).max() < 1e-13


def test_global_sign_flips_kappa_only() -> None:
    b = _kaleidocycle(8, "anti", 4)
    f1, f2 = frame_from_hinges(b, "anti"), frame_from_hinges(-b, "anti")
    assert np.abs(f1.curvature_angle + f2.curvature_angle).max() < 1e-13
    assert np.abs(f1.torsion_angle - f2.torsion_angle).max() < 1e-13
    # the paper's convention b_0 = B_0 means sin(kappa_0) > 0
    fp = frame_from_hinges(b, "anti", paper_sign=True)
    assert np.sin(fp.curvature_angle[0]) > 0


def _coplanar_triple(delta: float) -> np.ndarray:
    """Hinges with b_1, b_2, b_3 coplanar up to delta: T_1 and T_2 (nearly) parallel."""
    rng = np.random.default_rng(5)
    b = _unit(rng.normal(size=(7, 3)))
    b[2] = _unit(b[1] + b[3] + delta * np.cross(b[1], b[3]))
    return b


def test_frame_through_vanishing_ordinary_curvature() -> None:
    b0 = _coplanar_triple(0.0)
    fr0 = frame_from_hinges(b0, "anti")
    assert abs(fr0.curvature_angle[2]) < 1e-12  # the ordinary curvature vanishes at n = 2
    assert fr0.orthonormality_error() < 1e-13
    kap = []
    for delta in (-1e-4, 1e-4):
        b = _coplanar_triple(delta)
        fr = frame_from_curve(darboux_curve(b, -1))
        sigma = hinge_frame_sign(b, "anti")
        # the modified frame does not flip: b_n = sigma * hinges on both sides
        assert np.abs(fr.binormal - sigma * b).max() < 1e-10
        kap.append(sigma * fr.curvature_angle[2])
    # the signed curvature angle changes sign continuously (the Frenet B_2 flips instead)
    assert kap[0] * kap[1] < 0 and max(abs(k) for k in kap) < 1e-3


def test_degenerate_curve_point_is_reported() -> None:
    b = _coplanar_triple(0.0)
    fr = frame_from_curve(darboux_curve(b, -1), degenerate_tol=1e-9)
    assert 2 in fr.degenerate


def test_fold_back_is_degenerate_for_the_curve_frame_only() -> None:
    # Newton projection onto M_8^+ from this seed lands on a configuration with kappa = +-pi
    # (T_n = -T_{n-1}): the curve alone has no Frenet binormal there, the hinges still do
    b = _kaleidocycle(8, "oriented", 1)
    fh = frame_from_hinges(b, "oriented")
    assert np.abs(np.abs(fh.curvature_angle).max() - np.pi) < 1e-9
    assert fh.orthonormality_error() < 1e-13
    fc = frame_from_curve(darboux_curve(b, 1), degenerate_tol=1e-9)
    assert len(fc.degenerate) > 0


def test_generic_closed_polygon() -> None:
    rng = np.random.default_rng(6)
    pts = rng.normal(size=(9, 3))
    fr = frame_from_curve(pts, endpoint=False)
    assert fr.orthonormality_error() < 1e-13
    assert np.all(fr.torsion_angle >= 0)
    rec = reconstruct_curve(fr.matrices[0], fr.curvature_angle, fr.torsion_angle,
                            fr.segment_length, pts[0], sign=fr.sign)
    assert np.abs(rec.gamma[:-1] - pts).max() < 1e-12
    assert rec.closure_error < 1e-12
    assert np.abs(rec.monodromy - np.diag([1.0, fr.sign, fr.sign])).max() < 1e-12


def test_bad_input() -> None:
    with pytest.raises(InvalidInputError):
        frame_from_curve(np.zeros((5, 3)))
    with pytest.raises(InvalidInputError):
        frame_from_hinges(np.ones((5, 3)), "anti")
