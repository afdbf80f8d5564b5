"""The lean right-hand side of the flows (FlowField.__call__, frames.HingeFrameKernel,
flows.wsystem.WSystem) against the reference path (FlowField.velocity -> FlowVelocity, through
tangents / frame_angles / deformation_w): the same velocities to round-off, the same errors,
the same orbits."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from kaleidospace.analysis.flows import (
    FlowField,
    SingularDeformationError,
    WSystem,
    deformation_w,
    flow_configuration,
    integrate_flow,
    is_singular,
    orbit_period,
)
from kaleidospace.analysis.frames import HingeFrameKernel, frame_angles
from kaleidospace.errors import InvalidInputError
from kaleidospace.homotopy.extreme import default_sense, extreme_value
from kaleidospace.homotopy.sampling import sample_fibre
from kaleidospace.moduli import Configuration

#: agreement of the lean and the reference right-hand side, relative to max |velocity|
RHS_TOL = 1e-14
#: agreement of an orbit's period computed with the lean and with the reference right side
PERIOD_TOL = 1e-10
EQUATIONS = ("mkdv", "sine-gordon")
SINGULAR = SingularDeformationError.__name__
CASES = [(n, o) for n in range(6, 13) for o in ("anti", "oriented")
         if o == "anti" or n % 2 == 1]  # oriented extremes exist for odd N only


@pytest.fixture(scope="module")
def extremes() -> dict[tuple[int, str], Configuration]:
    return {(n, o): extreme_value(n, o, starts=2).configuration for n, o in CASES}


_QUANTITY = re.compile(r"(?<=quantity )(?:is )?([-+0-9.e]+)")


def _reference(field: FlowField, y: np.ndarray) -> np.ndarray:
    """The right-hand side before the lean path: FlowField.velocity, concatenated."""
    v = field.velocity(field.hinges(y))
    return np.concatenate([v.hinges.ravel(), v.curve.ravel()])


def _state(b: np.ndarray, cfg: Configuration) -> np.ndarray:
    """A state y = (b, gamma); gamma does not enter the velocities."""
    return np.concatenate([b.ravel(), cfg.curve(1.0)[:-1].ravel()])


def _points(cfg: Configuration, seed: int) -> list[np.ndarray]:
    """The extreme itself, two points within 1e-6 of it and one within 1e-2 (off M_N)."""
    rng = np.random.default_rng(seed)
    out = [cfg.hinges]
    for scale in (1e-6, 1e-6, 1e-2):
        b = cfg.hinges + scale * rng.normal(size=cfg.hinges.shape)
        out.append(b / np.linalg.norm(b, axis=1)[:, None])
    return out


def _compare(field: FlowField, y: np.ndarray) -> str:
    """'equal' (relative difference <= RHS_TOL), or the exception both paths raise."""
    try:
        ref = _reference(field, y)
    except InvalidInputError as err:  # SingularDeformationError included
        with pytest.raises(InvalidInputError) as lean_err:
            field(0.0, y)
        assert type(lean_err.value) is type(err)
        # the same message; a solvability quantity in it agrees to round-off
        lean_msg, ref_msg = (_QUANTITY.sub("quantity #", str(e)) for e in (lean_err.value, err))
        assert lean_msg == ref_msg
        for a, b in zip(_QUANTITY.findall(str(lean_err.value)), _QUANTITY.findall(str(err)),
                        strict=True):
            assert abs(float(a) - float(b)) < 1e-12
        return type(err).__name__
    lean = field(0.0, y)
    assert lean.shape == ref.shape == (6 * field.n,)
    assert np.abs(lean - ref).max() <= RHS_TOL * np.abs(ref).max()
    return "equal"


@pytest.mark.parametrize("n,orientation", CASES)
@pytest.mark.parametrize("equation", EQUATIONS)
def test_lean_rhs_equals_the_reference_near_extremes(extremes, n: int, orientation: str,
                                                     equation: str) -> None:
    cfg = extremes[(n, orientation)]
    _, c = flow_configuration(cfg)
    field = FlowField(cfg, c, equation, 1.0, 1.0, "auto")
    outcomes = [_compare(field, _state(b, cfg)) for b in _points(cfg, n)]
    singular = is_singular(n, orientation, equation)
    if not singular:
        assert outcomes == ["equal"] * 4
    elif equation == "sine-gordon":  # oriented: the gauge; sum kappa = 0 at the extreme
        # within 1e-6 the solvability quantity stays below RHS_SOLVABILITY_TOL = 1e-4; at 1e-2
        # off M_N it does not, and both paths raise
        assert outcomes == ["equal"] * 3 + [SINGULAR]
    else:  # mKdV singular ('auto' = 'raise'): anti-oriented odd N
        assert outcomes == [SINGULAR] * 4
    assert field.nfev == 4  # every lean evaluation counted, also those that raise


@pytest.mark.parametrize("n,orientation", [(10, "anti"), (8, "anti"), (7, "oriented"),
                                           (9, "oriented"), (11, "anti")])
@pytest.mark.parametrize("equation", EQUATIONS)
def test_lean_rhs_equals_the_reference_on_a_fibre(extremes, n: int, orientation: str,
                                                  equation: str) -> None:
    c_star = extremes[(n, orientation)].torsion_cosine(1e-6)
    c = c_star - 0.1 * default_sense(n, orientation)  # inside the image of c
    sample = sample_fibre(n, orientation, c, 3, seed=n)
    assert sample.successes >= 1
    for cfg in sample.configurations:
        field = FlowField(cfg, c, equation, 1.3, 0.7, "auto")  # rho, eps other than 1
        outcome = _compare(field, FlowField.initial_state(cfg, 0.7))
        if not is_singular(n, orientation, equation):
            assert outcome == "equal"
        else:  # the gauge: solvable iff sum kappa = 0 (mod 2 pi) to RHS_SOLVABILITY_TOL
            w = deformation_w(field.kappa(cfg.hinges), orientation, equation, "flag")
            assert outcome == ("equal" if w.solvability <= 1e-4 else SINGULAR)


@pytest.mark.parametrize("singular", ["gauge", "flag", "raise"])
def test_singular_modes_as_the_reference(extremes, singular: str) -> None:
    cfg = extremes[(9, "oriented")]  # oriented sine-Gordon: singular
    _, c = flow_configuration(cfg)
    field = FlowField(cfg, c, "sine-gordon", 1.0, 1.0, singular)
    y = FlowField.initial_state(cfg, 1.0)
    if singular == "flag":
        assert np.all(np.isnan(field(0.0, y))) and np.all(np.isnan(_reference(field, y)))
    else:
        assert _compare(field, y) == ("equal" if singular == "gauge" else SINGULAR)
    with pytest.raises(InvalidInputError, match="singular must be"):
        FlowField(cfg, c, "sine-gordon", 1.0, 1.0, "sometimes")


def test_degenerate_tangent_raises_as_the_reference(extremes) -> None:
    cfg = extremes[(8, "anti")]
    _, c = flow_configuration(cfg)
    field = FlowField(cfg, c, "sine-gordon", 1.0, 1.0, "auto")
    for k, flip in ((3, 1.0), (7, -1.0)):  # b_{k+1} = +-b_k; k = 7: b_8 = -b_0 wraps
        b = cfg.hinges.copy()
        if k + 1 < cfg.n:
            b[k + 1] = flip * b[k]
        else:
            b[k] = -flip * b[0]  # b_N = s b_0 = -b_0, so b_N x b_{N-1} = 0
        y = _state(b, cfg)
        assert _compare(field, y) == "InvalidInputError"
        with pytest.raises(InvalidInputError, match=f"the tangent T_{k} is undefined"):
            field(0.0, y)


@pytest.mark.parametrize("n,sign", [(6, -1), (7, 1), (12, -1)])
def test_kernel_is_the_frame_of_the_hinges(n: int, sign: int) -> None:
    # independent formulas: np.cross / np.roll / frame_angles on the general frame
    b = np.random.default_rng(n).normal(size=(n, 3))
    b /= np.linalg.norm(b, axis=1)[:, None]
    b_next = np.roll(b, -1, axis=0)
    b_next[-1] = sign * b[0]
    cr = np.cross(b_next, b)
    t = cr / np.linalg.norm(cr, axis=1)[:, None]
    nrm = np.cross(b, t)
    kappa = frame_angles(t, nrm, b, sign)[0]
    kernel = HingeFrameKernel(n, sign)
    for _ in range(2):  # the buffers are reused: a second call gives the same values
        tan_k, nrm_k, kappa_k = kernel.frame(b)
        assert tan_k.shape == nrm_k.shape == (3, n + 1)
        assert np.abs(tan_k[:, :n].T - t).max() < 1e-15
        assert np.abs(nrm_k[:, :n].T - nrm).max() < 1e-15
        assert np.abs(kappa_k - kappa).max() < 1e-14
        assert np.all((kappa_k >= -np.pi) & (kappa_k < np.pi))


@pytest.mark.parametrize("n,orientation,equation", [(8, "anti", "mkdv"), (7, "anti",
                         "sine-gordon"), (7, "oriented", "mkdv"), (9, "oriented", "sine-gordon")])
def test_w_system_solve_is_deformation_w(n: int, orientation: str, equation: str) -> None:
    kappa = np.random.default_rng(n).uniform(-1, 1, n)
    if is_singular(n, orientation, equation):
        kappa -= kappa.sum() / n  # sum kappa = 0: the sine-Gordon gauge is solvable
    ws = WSystem(n, orientation, equation)
    assert np.array_equal(ws.solve(kappa), deformation_w(kappa, orientation, equation).w)


def test_nfev_counts_the_evaluations(extremes) -> None:
    cfg = extremes[(7, "anti")]
    _, c = flow_configuration(cfg)
    field = FlowField(cfg, c, "sine-gordon", 1.0, 1.0, "auto")
    sol = solve_ivp(field, (0.0, 0.5), FlowField.initial_state(cfg, 1.0), method="DOP853",
                    rtol=1e-11, atol=1e-12)
    assert sol.success and field.nfev == sol.nfev > 0


def _slow_call(self: FlowField, t: float, y: np.ndarray) -> np.ndarray:
    self.nfev += 1
    return _reference(self, y)


def test_orbit_period_reproduced_with_the_reference_rhs(extremes, monkeypatch) -> None:
    cfg = extremes[(7, "anti")]
    lean = orbit_period(cfg, "sine-gordon", shifts=False, reversals=False)
    flow = integrate_flow(cfg, "sine-gordon", t_final=1.0, n_samples=5)
    monkeypatch.setattr(FlowField, "__call__", _slow_call)
    ref = orbit_period(cfg, "sine-gordon", shifts=False, reversals=False)
    ref_flow = integrate_flow(cfg, "sine-gordon", t_final=1.0, n_samples=5)
    assert lean.returns and ref.returns
    assert abs(lean.period - ref.period) <= PERIOD_TOL
    assert lean.return_distance < 1e-8 and ref.return_distance < 1e-8
    # the same trajectory: same evaluations, same states to round-off
    assert flow.nfev == ref_flow.nfev
    assert np.abs(flow.hinges - ref_flow.hinges).max() < 1e-12
