"""Energy functionals of the Kinematic energy section."""

from __future__ import annotations

import numpy as np
import pytest

from kaleidospace.analysis.circle import trace_extreme_fibre
from kaleidospace.analysis.energies import (
    average_hinge_magnitude,
    coulomb_energy,
    dipole_energy,
    elastic_energy,
    energies,
    energy_variation,
    twisting_energy,
)
from kaleidospace.errors import InvalidInputError
from kaleidospace.homotopy.newton import newton
from kaleidospace.moduli.configuration import Configuration
from kaleidospace.moduli.equations import KaleidocycleEquations


def kaleidocycle(n: int, orientation: str, seed: int) -> Configuration:
    eq = KaleidocycleEquations(n, orientation)
    rng = np.random.default_rng(seed)
    while True:
        r = newton(eq.residual, eq.jacobian_dense,
                   eq.join(rng.normal(size=(n, 3)), rng.uniform(-0.8, 0.8)))
        if r.success:
            b, _ = eq.split(r.x)
            return Configuration(b / np.linalg.norm(b, axis=1)[:, None], orientation)


def helix(n: int, a: float = 0.9) -> Configuration:
    """Hinges on a cone (a helix; not closed, so only used for closed-form values)."""
    t = 2 * np.pi * np.arange(n) / n
    b = np.stack([np.sin(a) * np.cos(t), np.sin(a) * np.sin(t), np.full(n, np.cos(a))], axis=1)
    return Configuration(b, "oriented")


def reference_energies(cfg: Configuration, alpha: float, eps: float) -> tuple[float, ...]:
    """Plain loops over ordered pairs i != j (= 2 sum_{i<j}) and unsigned curvature angles."""
    g = cfg.curve(eps)[:-1]
    b = cfg.hinges
    n = cfg.n
    t = np.diff(cfg.curve(eps), axis=0) / eps
    ee = sum(np.arccos(np.clip(t[k] @ t[k - 1], -1, 1)) ** 2 for k in range(n))
    nxt = np.vstack([b[1:], cfg.sign * b[:1]])
    et = sum(np.arccos(np.clip(b[k] @ nxt[k], -1, 1)) ** 2 for k in range(n))
    ed = ec = 0.0
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            d = g[i] - g[j]
            r = np.linalg.norm(d)
            ed += b[i] @ b[j] / r ** 3 - 3 * (b[i] @ d) * (b[j] @ d) / r ** 5
            ec += r ** (-alpha)
    ea = np.linalg.norm(b.sum(axis=0)) / n
    return ee, et, ed, ec, ea


@pytest.mark.parametrize("n,orientation,seed", [(7, "anti", 0), (9, "oriented", 1),
                                                (12, "anti", 2)])
def test_energies_match_the_paper_formulas(n, orientation, seed):
    cfg = kaleidocycle(n, orientation, seed)
    e = energies(cfg, alpha=1.5, eps=0.7)
    ref = reference_energies(cfg, 1.5, 0.7)
    got = (e.elastic, e.twisting, e.dipole, e.coulomb, e.average_hinge)
    np.testing.assert_allclose(got, ref, rtol=1e-11, atol=1e-11)
    assert abs(e.elastic_plus_twisting - e.elastic - e.twisting) < 1e-12
    assert e.residual < 1e-12


def test_helix_energies_in_closed_form():
    n, a = 9, 0.9
    cfg = helix(n, a)
    nu = np.arccos(np.cos(a) ** 2 + np.sin(a) ** 2 * np.cos(2 * np.pi / n))
    assert abs(twisting_energy(cfg) - n * nu ** 2) < 1e-12
    assert abs(average_hinge_magnitude(cfg) - np.cos(a)) < 1e-12
    # by symmetry every curvature angle is the same
    e = elastic_energy(cfg)
    t = np.diff(cfg.curve(), axis=0)
    assert abs(e - n * np.arccos(t[1] @ t[0]) ** 2) < 1e-12


def test_energies_are_o3_invariant_and_scale_with_eps():
    cfg = kaleidocycle(8, "anti", 3)
    q, _ = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))
    e0, e1 = energies(cfg), energies(cfg.transformed(q))
    for name in ("elastic", "twisting", "dipole", "coulomb", "average_hinge"):
        assert abs(getattr(e0, name) - getattr(e1, name)) < 1e-10 * (1 + abs(getattr(e0, name)))
    assert abs(coulomb_energy(cfg, 2.0, eps=0.5) - 4.0 * coulomb_energy(cfg, 2.0)) < 1e-10
    assert abs(dipole_energy(cfg, eps=0.5) - 8.0 * dipole_energy(cfg)) < 1e-10


def test_extreme_orbit_energy_variation():
    loop = trace_extreme_fibre(7, "anti")
    v = energy_variation(loop.configurations, source="extreme fibre N=7 anti")
    assert v.points == loop.points and v.max_residual < 1e-12
    # E_t is constant on a fibre (c fixed) ...
    assert v.relative_variation("twisting") < 1e-12
    # ... and E_e, E_e + E_t, E_c are almost constant on the extreme fibre (paper)
    assert v.relative_variation("elastic") < 1e-6
    assert v.relative_variation("elastic_plus_twisting") < 1e-6
    assert v.relative_variation("coulomb") < 1e-6
    s = v.stats["elastic"]
    assert s["min"] <= s["mean"] <= s["max"]


def test_oriented_extreme_orbit_dipole_and_hinge_magnitude_are_almost_constant():
    loop = trace_extreme_fibre(11, "oriented")
    v = energy_variation(loop.configurations)
    for name in ("elastic", "dipole", "coulomb", "average_hinge"):
        assert v.relative_variation(name) < 1e-8, name


def test_bad_input_is_rejected():
    cfg = helix(8)
    with pytest.raises(InvalidInputError):
        coulomb_energy(cfg, alpha=-1.0)
    with pytest.raises(InvalidInputError):
        dipole_energy(cfg, eps=0.0)
    with pytest.raises(InvalidInputError):
        energy_variation([])
    with pytest.raises(InvalidInputError):
        energies(np.zeros((8, 3)))


def test_trace_and_flow_orbits_give_the_same_energy_range():
    from kaleidospace.analysis.energies import extreme_orbit_energies

    trace = extreme_orbit_energies(7, "anti", method="trace")
    flow = extreme_orbit_energies(7, "anti", method="flow", samples=120)
    for name in ("elastic", "coulomb"):
        a, b = trace.stats[name], flow.stats[name]
        # the flow orbit and the traced extreme fibre are the same circle (conjecture 1.2)
        assert abs(a["mean"] - b["mean"]) < 1e-7 * abs(a["mean"])
        assert abs(a["max"] - b["max"]) < 1e-7 * abs(a["mean"])
