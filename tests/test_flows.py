"""The semi-discrete mKdV / sine-Gordon flows (def:deformation_curve, prop1, prop2,
sec:motion_kaleidocycle) and the paper's conjecture items 2-3 for small N."""

from __future__ import annotations

import json

import numpy as np
import pytest

from kaleidospace.analysis.flows import (
    FlowField,
    SingularDeformationError,
    compare_flows,
    deformation_w,
    distance_to_orbit,
    fibre_tangent_comparison,
    flow_orbit,
    flow_velocity,
    integrate_flow,
    is_singular,
    kappa_rate,
    orbit_period,
    orbit_vs_trace,
    w_system_matrix,
)
from kaleidospace.analysis.frames import tangents
from kaleidospace.errors import InvalidInputError
from kaleidospace.homotopy.extreme import extreme_value
from kaleidospace.homotopy.newton import newton
from kaleidospace.moduli import Configuration, KaleidocycleEquations
from kaleidospace.numerics.alignment import distance_mod_o3

#: bound on the drift of every invariant over the spans below at rtol 1e-11, atol 1e-12
DRIFT_TOL = 1e-9
#: bound on |d kappa/dt (finite differences) - ODE| (4th-order stencil, h = 1e-3)
KAPPA_ODE_TOL = 1e-7


@pytest.fixture(scope="module")
def extreme7() -> dict[str, Configuration]:
    return {o: extreme_value(7, o, starts=2).configuration for o in ("anti", "oriented")}


def _fibre_point(n: int, orientation: str, c: float, seed: int) -> Configuration:
    eq = KaleidocycleEquations(n, orientation, c=c)
    rng = np.random.default_rng(seed)
    b = rng.normal(size=(n, 3))
    b /= np.linalg.norm(b, axis=1)[:, None]
    r = newton(eq.residual, eq.jacobian, eq.join(b), row_sites=eq.row_sites,
               col_sites=eq.column_sites)
    assert r.success
    hb = eq.split(r.x)[0]
    return Configuration(hb / np.linalg.norm(hb, axis=1)[:, None], orientation)


# ------------------------------------------------------------------ the w system
@pytest.mark.parametrize("n", [6, 7, 8, 9])
@pytest.mark.parametrize("orientation", ["oriented", "anti"])
@pytest.mark.parametrize("equation", ["mkdv", "sine-gordon"])
def test_singularity_matches_the_determinant(n: int, orientation: str, equation: str) -> None:
    det = np.linalg.det(w_system_matrix(n, orientation, equation))
    assert is_singular(n, orientation, equation) == (abs(det) < 1e-12)
    kappa = np.random.default_rng(n).uniform(-1, 1, n)
    s = 1 if orientation == "oriented" else -1
    if abs(det) > 1e-12:
        sol = deformation_w(kappa, orientation, equation)
        rhs = -np.concatenate([kappa[1:], [s * kappa[0]]])  # kappa_N = s kappa_0
        assert np.abs(w_system_matrix(n, orientation, equation) @ sol.w - rhs).max() < 1e-13
        assert not sol.singular and sol.residual < 1e-13
    else:
        with pytest.raises(SingularDeformationError):
            deformation_w(kappa, orientation, equation, singular="raise")
        flagged = deformation_w(kappa, orientation, equation, singular="flag")
        assert flagged.singular and np.all(np.isnan(flagged.w))


def test_mkdv_even_n_is_singular_and_detected() -> None:
    cfg = _fibre_point(8, "oriented", 0.3, 0)
    with pytest.raises(SingularDeformationError, match="singular"):
        integrate_flow(cfg, "mkdv", t_final=0.1)


# ------------------------------------------------------------------ the frame ODE
@pytest.mark.parametrize("orientation,equation", [("oriented", "mkdv"),
                                                  ("anti", "sine-gordon"),
                                                  ("oriented", "sine-gordon")])
def test_frame_ode_matches_the_curve_deformation(extreme7, orientation, equation) -> None:
    # prop1 / prop2: the hinge velocity moves the Darboux tangents exactly as
    # def:deformation_curve moves the vertices: dT_n/dt = (dgamma_{n+1} - dgamma_n) / eps
    cfg = extreme7[orientation]
    fv = flow_velocity(cfg, equation)
    h = 1e-6
    t_plus = tangents(cfg.hinges + h * fv.hinges, cfg.sign)
    t_minus = tangents(cfg.hinges - h * fv.hinges, cfg.sign)
    t_dot = (t_plus - t_minus) / (2 * h)
    assert np.abs(t_dot - (np.roll(fv.curve, -1, axis=0) - fv.curve)).max() < 1e-8


# ------------------------------------------------------------------ generic Kaleidocycles
@pytest.mark.parametrize("orientation,equation,c", [("oriented", "mkdv", 0.5),
                                                    ("anti", "sine-gordon", 0.0)])
def test_generic_kaleidocycle_moves_and_keeps_invariants(orientation, equation, c) -> None:
    cfg = _fibre_point(7, orientation, c, 1)
    res = integrate_flow(cfg, equation, t_final=3.0, n_samples=31)
    assert res.success
    for name in res.invariants:
        bound = KAPPA_ODE_TOL if name == "kappa_ode" else DRIFT_TOL
        assert res.drift[name] < bound, (name, res.drift[name])
    # it really moves (modulo O(3)), i.e. the flow is not a rigid motion
    assert max(distance_mod_o3(b, res.hinges[0]) for b in res.hinges) > 0.1
    assert res.to_dict()["equation"] == equation


def test_projection_keeps_the_torsion_at_round_off() -> None:
    cfg = _fibre_point(7, "anti", 0.0, 2)
    res = integrate_flow(cfg, "sine-gordon", t_final=1.0, n_samples=11, project=True)
    assert res.projected and res.drift["torsion"] < 1e-13


# ------------------------------------------------------------------ extreme Kaleidocycles
def test_extreme_anti_orbit_is_periodic(extreme7) -> None:
    """Conjecture item 2 (N = 7): the sine-Gordon orbit of the extreme Moebius Kaleidocycle
    closes up modulo O(3), and every period/N it returns modulo a cyclic relabelling."""
    res = flow_orbit(extreme7["anti"], "sine-gordon", periods=1.0, samples_per_period=70)
    assert res.period is not None
    assert res.return_distance < 1e-8
    for name in res.invariants:
        bound = KAPPA_ODE_TOL if name == "kappa_ode" else DRIFT_TOL
        assert res.drift[name] < bound, (name, res.drift[name])
    assert res.period_shift is not None
    assert abs(res.shift_time * 7 - res.period) < 1e-8
    assert res.return_det == -1.0  # the return at the period is a reflection


def test_involution_maps_the_orbits(extreme7) -> None:
    """For odd N, b_n -> (-1)^n b_n maps the oriented extreme to the anti one, and the mKdV
    period of the first equals the sine-Gordon period of the second."""
    anti, ori = extreme7["anti"], extreme7["oriented"]
    mirrored = ori.involution()
    assert mirrored.orientation == "anti" and abs(mirrored.c - anti.c) < 1e-12
    pa = orbit_period(anti, "sine-gordon", shifts=False, reversals=False)
    po = orbit_period(ori, "mkdv", shifts=False, reversals=False)
    assert pa.returns and po.returns
    assert abs(pa.period - po.period) < 1e-8
    # the two extreme points found independently lie on one sine-Gordon orbit (conjecture 2)
    od = distance_to_orbit(anti, mirrored, "sine-gordon", t_max=pa.period)
    assert od.distance < 1e-8


def test_mkdv_and_sine_gordon_coincide_on_the_oriented_extreme(extreme7) -> None:
    """Conjecture item 3 (N = 7): sum kappa = 0 on the oriented extreme, and the two motions
    agree up to rigid motion and a (here constant) time rescaling."""
    cmp = compare_flows(extreme7["oriented"], samples=10)
    assert abs(cmp.total_curvature) < 1e-10
    assert max(cmp.velocity_angles) < 1e-7
    assert np.ptp(cmp.speed_ratios) < 1e-7
    assert cmp.hausdorff is not None and cmp.hausdorff < 1e-6
    assert abs(cmp.periods[0] / cmp.periods[1] - cmp.speed_ratios[0]) < 1e-7


@pytest.mark.parametrize("n,orientation", [(6, "anti"), (7, "anti"), (8, "anti"),
                                           (7, "oriented")])
def test_flow_is_the_fibre_tangent(n: int, orientation: str) -> None:
    """Orbit = fibre to second order: at the extreme the Zariski tangent mod O(3) has
    dimension N-5, the second-order form on it is semidefinite with a one-dimensional kernel,
    and the flow velocity spans that kernel."""
    cfg = extreme_value(n, orientation, starts=2).configuration
    cmp = fibre_tangent_comparison(cfg)
    assert cmp.kernel_dimension == n - 5
    assert cmp.jacobian_residual < 1e-12
    assert cmp.angle_to_kernel < 1e-10
    assert cmp.angle < 1e-7
    if n > 6:
        ev = np.array(cmp.q_eigenvalues)
        assert abs(ev[0]) < 1e-8
        assert np.all(np.abs(ev[1:]) > 1e-2) and (np.all(ev[1:] > 0) or np.all(ev[1:] < 0))


def test_gauged_singular_mkdv_on_the_anti_extreme(extreme7) -> None:
    """mKdV on anti-oriented odd N is singular; it is solvable on the extreme and, gauged by
    sum (-1)^n sin w_n = 0, it also moves along the fibre and keeps the invariants."""
    cfg = extreme7["anti"]
    with pytest.raises(SingularDeformationError):
        flow_velocity(cfg, "mkdv")
    cmp = fibre_tangent_comparison(cfg, "mkdv", singular="gauge")
    assert cmp.angle < 1e-7
    res = integrate_flow(cfg, "mkdv", t_final=1.0, n_samples=11, singular="gauge")
    assert "total_curvature" not in res.invariants and "solvability" in res.invariants
    assert max(res.drift[k] for k in res.invariants if k != "kappa_ode") < DRIFT_TOL


def test_generic_velocity_is_tangent_but_fibre_is_bigger() -> None:
    cfg = _fibre_point(8, "anti", 0.2, 3)
    cmp = fibre_tangent_comparison(cfg)
    assert cmp.kernel_dimension == 8 - 6
    assert cmp.jacobian_residual < 1e-12 and cmp.angle_to_kernel < 1e-10


def test_orbit_equals_traced_fibre_n6() -> None:
    """N = 6 extreme (the Bricard linkage at c = 0): the orbit and the fibre traced by
    pseudo-arclength continuation are the same loop: every traced point lies on the orbit, the
    orbit is covered by the trace, and the arc lengths agree."""
    cfg = extreme_value(6, "anti", starts=2).configuration
    cmp = orbit_vs_trace(cfg, samples=600)
    assert cmp.trace_closed
    assert cmp.trace_to_orbit < 1e-8
    assert cmp.orbit_to_trace < 0.05  # half a trace step
    assert abs(cmp.orbit_arc_length - cmp.trace_arc_length) < 1e-5 * cmp.trace_arc_length


# ------------------------------------------------------------------ input and CLI
def test_bad_equation() -> None:
    cfg = _fibre_point(7, "anti", 0.0, 4)
    with pytest.raises(InvalidInputError):
        integrate_flow(cfg, "kdv")
    with pytest.raises(InvalidInputError):
        integrate_flow(cfg, "sine-gordon", t_final=-1.0)


@pytest.mark.parametrize("rho", [0, 0.0, -1.0, float("nan"), float("inf"), "1", True])
def test_rho_must_be_a_positive_number(rho) -> None:
    # the flows divide by rho and the paper takes rho > 0: every entry point refuses the rest
    # (rho = 0 raised ZeroDivisionError from flow_velocity before)
    cfg = _fibre_point(7, "anti", 0.0, 4)
    calls = [lambda: flow_velocity(cfg, rho=rho), lambda: integrate_flow(cfg, rho=rho),
             lambda: orbit_period(cfg, rho=rho),
             lambda: kappa_rate(np.zeros(7), "anti", "mkdv", 1.0, rho=rho),
             lambda: FlowField(cfg, 0.0, "mkdv", rho, 1.0, "auto")]
    for call in calls:
        with pytest.raises(InvalidInputError, match="rho"):
            call()


def test_cli_flow_json(capsys) -> None:
    from kaleidospace.cli import main
    main(["flow", "7", "--orientation", "anti", "--periods", "1", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert out["equation"] == "sine-gordon"
    assert out["period"] > 0 and out["return_distance"] < 1e-8
    assert max(out["max_drift"].values()) < KAPPA_ODE_TOL
    with pytest.raises(SystemExit) as exc:
        main(["flow", "8", "--orientation", "oriented", "--json"])
    assert exc.value.code == 2


def test_distance_to_orbit_refines_at_the_ends_of_the_grid():
    """A point of the orbit just before the end of the period (nearest grid point: the last one)
    is at distance ~0 from the orbit; the grid refinement must not stop at the grid's end
    (before: the distance of b(t_max) = b(0) to the target, ~1e-2; verify's conjecture-2 check
    at N = 12 failed with 4.2e-3 for that reason)."""
    from kaleidospace.analysis.flows import dense_trajectory, distances_to_orbit, orbit_period

    cfg = extreme_value(7, "anti").configuration
    period = orbit_period(cfg, "sine-gordon", shifts=False, reversals=False).period
    rhs, sol = dense_trajectory(cfg, "sine-gordon", period)
    samples = 40
    step = period / (samples - 1)
    near_end = Configuration(rhs.hinges(sol(period - 0.2 * step)), "anti", unit_tol=1e-8)
    near_start = Configuration(rhs.hinges(sol(0.2 * step)), "anti", unit_tol=1e-8)
    far = distance_mod_o3(near_end.hinges, cfg.hinges)
    assert far > 1e-3                                  # the last grid point is not the answer
    d_end, d_start = distances_to_orbit(cfg, [near_end, near_start], "sine-gordon",
                                        t_max=period, samples=samples)
    assert d_end.distance <= 1e-9 and abs(d_end.time - (period - 0.2 * step)) <= 1e-6
    assert d_start.distance <= 1e-9 and abs(d_start.time - 0.2 * step) <= 1e-6
    # a target just before the period's end whose grid minimum ties at t = 0 (b(t_max) = b(0)):
    # the grid point 0 comes first in argmin, the minimum is in the last interval
    just_before = Configuration(rhs.hinges(sol(period - 0.02 * step)), "anti", unit_tol=1e-8)
    d = distances_to_orbit(cfg, [just_before], "sine-gordon", t_max=period, samples=samples)[0]
    assert d.distance <= 1e-9 and abs(d.time - (period - 0.02 * step)) <= 1e-6
