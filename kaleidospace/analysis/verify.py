r"""Conjecture verification: every numerical claim of the paper's section sec:final, item by item.

:func:`verify` checks, for each N of a range, the claims listed in :data:`CLAIMS` (the statements
of sec:final, its Conjecture items 1-5, the DOF count after eq:DH with the N = 6 remark, and
the "almost constant" energies of the Kinematic energy subsection) and returns a
:class:`VerificationReport`: one :class:`Verdict` per claim and N (or per claim, for claims
about the whole sequence), with

* ``verdict``: ``"holds"``, ``"fails"``, ``"holds with qualification"`` (the numbers support
  the claim only in a weaker form, stated in ``qualification``) or ``"not computed"`` (a module
  is unavailable or its computation failed; the reason is stated -- nothing is filled in);
* ``numbers``: the values behind the verdict; ``method``; ``tolerance``; ``seed``.

All computations run as one sweep (:mod:`kaleidospace.analysis.sweep`), locally or on a Dask
cluster, resumable with a results store. Two phases: first the extreme values
(:func:`kaleidospace.homotopy.extreme.extreme_value`), then everything that needs c*_N.
The verdicts are decided in the calling process from the stored numbers, with the tolerances
of :data:`TOLERANCES`.

Examples
--------
>>> CLAIMS["small_n"][0], TOLERANCES["on_loop"]
('No Kaleidocycles for N <= 5', 1e-06)
>>> rep = verify([7], workers=1, progress=False)               # doctest: +SKIP
>>> rep.verdict("conj1_circle", 7).verdict                      # doctest: +SKIP
'holds'
"""

from __future__ import annotations

import importlib
import json
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..errors import InvalidInputError
from ..moduli.configuration import Configuration
from ..moduli.validation import check_n
from .store import ResultStore
from .sweep import SweepItem, run_sweep
from .tables import extreme_item, module_available

__all__ = ["CLAIMS", "TOLERANCES", "Verdict", "VerificationReport", "verify", "verify_task",
           "HOLDS", "FAILS", "QUALIFIED", "NOT_COMPUTED"]

HOLDS, FAILS, QUALIFIED, NOT_COMPUTED = ("holds", "fails", "holds with qualification",
                                         "not computed")

#: claim id -> (short title, the paper's statement)
CLAIMS: dict[str, tuple[str, str]] = {
    "images": ("Images of pi_c",
               "odd N: pi_c(M+) = [-c*, 1], pi_c(M-) = [-1, c*]; even N: pi_c(M+) = [-1, 1], "
               "pi_c(M-) = [-c*, c*] (sec:final, items 1-2)"),
    "n_arccos": ("N arccos(c*_N) monotone and convergent",
                 "N arccos(c*_N) converges monotonously to a constant (sec:final; Conjecture "
                 "item 5, first sentence)"),
    "fibre_1d": ("Fibre one-dimensional at +-c*_N",
                 "at c = +-c*_N the fibre of pi_c seems to be exactly one-dimensional (sec:final)"),
    "conj1_circle": ("Conjecture 1: extreme fibre is a circle",
                     "pi_c^{-1}(c*_N) on M_N^- is a circle (Conjecture item 1)"),
    "conj1_involution": ("Conjecture 1: involution isomorphisms",
                         "b_n -> (-1)^n b_n induces pi^{-1}(-c*) on M+ ~ pi^{-1}(c*) on M- (odd "
                         "N), pi^{-1}(-c*) on M- ~ pi^{-1}(c*) on M- (even N) (Conjecture item 1)"),
    "conj2_sine_gordon": ("Conjecture 2: sine-Gordon orbit = extreme fibre",
                          "the orbit of the semi-discrete sine-Gordon flow through any point of "
                          "pi^{-1}(c*) on M- is that fibre (Conjecture item 2)"),
    "conj3_mkdv": ("Conjecture 3: mKdV orbit = fibre; mKdV and sine-Gordon coincide (odd N)",
                   "odd N: the mKdV orbit through pi^{-1}(-c*) on M+ is that fibre, sum kappa = 0,"
                   " and the sine-Gordon motion (sum sin w = 0) coincides with it up to rigid "
                   "motions (Conjecture item 3)"),
    "conj4_three_half_twists": ("Conjecture 4: extreme strips are 3-half-twisted",
                                "every strip of pi^{-1}(c*) on M- is a 3-half-twisted Moebius "
                                "strip (Conjecture item 4)"),
    "conj4_no_one_or_two": ("Conjecture 4: no Kaleidocycle with 1 or 2 half twists",
                            "there are no Kaleidocycles with one or two half twists "
                            "(Conjecture item 4)"),
    "conj5_limit_curve": ("Conjecture 5: unique limit curve",
                          "the extreme curves gamma_N have a unique limit curve up to "
                          "congruence, of constant torsion up to sign (Conjecture item 5)"),
    "small_n": ("No Kaleidocycles for N <= 5",
                "there are no Kaleidocycles with nu in (0, pi) for N <= 5 (sec:final)"),
    "generic_dof": ("Generic DOF N-6",
                    "for generic c, dim pi_c^{-1}(c) = N-6 (after eq:DH)"),
    "n6_remark": ("N = 6 remark (Bricard)",
                  "the N = 6 Kaleidocycle has c = 0, is not generic and has 1 DOF (remark "
                  "after eq:DH)"),
    "energies": ("Energies almost constant on the extreme fibres",
                 "E_e and E_e + E_t almost constant on the extreme fibres; dipole, Coulomb and "
                 "averaged hinge magnitude almost constant on pi^{-1}(-c*) on M+ (Kinematic "
                 "energy)"),
}

#: tolerances of the verdicts (all stated in the report)
TOLERANCES: dict[str, float] = {
    "residual": 1e-10,         # max |F| of a point counted as a solution
    "same_value": 1e-9,        # two computed values of c agree
    "on_loop": 1e-6,           # distance mod O(3) of a point to a traced loop / an orbit
    "sum_kappa": 1e-8,         # |sum kappa| counted as zero
    "velocity_angle": 1e-6,    # angle between the two flows' velocities mod the orbit
    "twist_integer": 1e-6,     # |Tt - round(Tt)|
    "energy_almost_constant": 5e-2,   # relative variation (max - min)/|mean| called "almost"
    "constant": 1e-9,          # relative variation called "constant"
    "monotone": 1e-10,         # a difference below -this counts as a decrease
}

_VERDICTS = (HOLDS, FAILS, QUALIFIED, NOT_COMPUTED)


@dataclass
class Verdict:
    """One claim for one N (``n`` None: a claim about the whole range) and its evidence."""

    claim: str
    n: int | None
    verdict: str
    numbers: dict
    method: str
    tolerance: dict
    seed: int
    orientation: str | None = None
    qualification: str = ""
    notes: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.verdict not in _VERDICTS:
            raise InvalidInputError(f"unknown verdict {self.verdict!r}")

    def to_dict(self) -> dict:
        d = asdict(self)
        d["title"] = CLAIMS[self.claim][0]
        return d


def _not_computed(claim: str, n: int | None, reason: str, seed: int,
                  orientation: str | None = None) -> Verdict:
    reason = reason if reason.startswith("not computed") else f"not computed: {reason}"
    return Verdict(claim, n, NOT_COMPUTED, {}, "", {}, seed, orientation, notes=[reason])


# ---------------------------------------------------------------------------- sweep task
def _try(fn, *args, **kwargs) -> dict:
    """Run ``fn``; an ImportError / failure becomes {"status": "not computed: ..."}."""
    try:
        out = fn(*args, **kwargs)
    except ImportError as exc:
        return {"status": f"not computed: {exc.name or exc} unavailable"}
    except Exception as exc:  # noqa: BLE001 -- reported in the verdict
        return {"status": f"not computed: {type(exc).__name__}: {exc}"}
    out.setdefault("status", "computed")
    return out


def _twists(cfgs: Iterable[Configuration]) -> dict:
    from .topology import twisting_number

    values, errs = [], []
    for cfg in cfgs:
        t = twisting_number(cfg)
        values.append(int(t.twisting_number))
        errs.append(float(abs(t.twisting_number_linking - t.twisting_number)))
    return {"values": values, "max_integer_error": max(errs) if errs else None}


def _dims(cfg: Configuration, seed: int) -> dict:
    from ..homotopy.dimension import local_dimensions

    d = local_dimensions(cfg, seed=seed)
    return {"zariski": d.zariski_dim, "complex": d.complex_dim, "real": d.real_dim,
            "real_case": d.real.case, "real_empirical": d.real_dim_empirical,
            "clear_gap": d.clear_gap, "critical": d.critical, "expected_generic": cfg.n - 6,
            "residual": d.residual, "notes": list(d.notes)}


def _anti_fibre(n: int, seed: int) -> dict:
    """Circle test + involution, dimensions at +-c*, sine-Gordon orbit vs the loop,
    twisting numbers and energies along the loop (anti-oriented extreme fibre)."""
    from ..homotopy.extreme import extreme_configuration
    from .circle import circle_test, distance_to_loop

    out: dict[str, Any] = {}
    ct = circle_test(n, "anti", starts=2, seed=seed)
    loop = ct.loop
    cfgs = loop.configurations
    d = ct.to_dict()
    d.pop("loop", None)
    d["loop"] = loop.to_dict()
    out["circle"] = d
    ext = extreme_configuration(n, "anti", seed=seed)
    out["c_star"] = float(ext.c_star)
    out["dims_plus"] = _try(_dims, ext.configuration, seed)
    out["dims_minus"] = _try(_dims, ext.configuration.involution(), seed)
    out["dims_minus"]["orientation"] = ext.configuration.involution().orientation

    def sine_gordon() -> dict:
        from .flows import distance_to_orbit, flow_orbit

        orbit = flow_orbit(ext.configuration, "sine-gordon", samples_per_period=48)
        ocfgs = orbit.configurations()
        o_to_loop = max(distance_to_loop(loop, c) for c in ocfgs[::3])
        picks = cfgs[:: max(1, len(cfgs) // 8)]
        loop_to_o = max(distance_to_orbit(ext.configuration, c, "sine-gordon", samples=200
                                          ).distance for c in picks)
        return {"period": orbit.period, "return_distance": orbit.return_distance,
                "drift": orbit.max_drift, "orbit_to_loop": float(o_to_loop),
                "loop_to_orbit": float(loop_to_o), "orbit_samples": len(ocfgs[::3]),
                "loop_samples": len(picks), "method": orbit.method}

    out["sine_gordon"] = _try(sine_gordon)
    out["twists"] = _try(_twists, cfgs[:: max(1, len(cfgs) // 12)])

    def energy() -> dict:
        from .energies import energy_variation

        v = energy_variation(cfgs, source="traced extreme fibre (circle.trace_extreme_fibre)")
        return {"stats": v.stats, "points": v.points, "source": v.source,
                "max_residual": v.max_residual}

    out["energies"] = _try(energy)
    return out


def _oriented_fibre(n: int, seed: int) -> dict:
    """Odd N: the minimum -c* on M+: dimensions, mKdV orbit vs the traced fibre, sum kappa,
    mKdV versus sine-Gordon, energies along the mKdV orbit, twisting numbers."""
    from ..homotopy.extreme import extreme_configuration
    from .circle import distance_to_loop, trace_extreme_fibre

    out: dict[str, Any] = {}
    ext = extreme_configuration(n, "oriented", seed=seed)
    cfg = ext.configuration
    out["c_star"] = float(ext.c_star)
    out["dims"] = _try(_dims, cfg, seed)

    def mkdv() -> dict:
        from .flows import flow_orbit

        loop = trace_extreme_fibre(n, "oriented", seed=seed)
        orbit = flow_orbit(cfg, "mkdv", samples_per_period=48)
        ocfgs = orbit.configurations()
        o_to_loop = max(distance_to_loop(loop, c) for c in ocfgs[::3])
        from .frames import frame_from_hinges

        kappa_sums = [float(np.sum(frame_from_hinges(c.hinges, c.orientation).curvature_angle))
                      for c in ocfgs[::6]]
        return {"period": orbit.period, "return_distance": orbit.return_distance,
                "drift": orbit.max_drift, "orbit_to_loop": float(o_to_loop),
                "loop_closed": bool(loop.closed), "loop_real_dimension": loop.real_dimension,
                "sum_kappa_max": float(max(abs(s) for s in kappa_sums)),
                "sum_kappa_max_mod_2pi": float(max(abs((s + np.pi) % (2 * np.pi) - np.pi)
                                                   for s in kappa_sums)),
                "orbit": ocfgs}

    m = _try(mkdv)
    ocfgs = m.pop("orbit", None)
    out["mkdv"] = m

    def both() -> dict:
        from .flows import compare_flows

        r = compare_flows(cfg, samples=8)
        d = r.to_dict()
        return {"velocity_angle_max": float(np.nanmax(d["velocity_angles"])),
                "hausdorff": d["hausdorff"], "periods": list(d["periods"]),
                "total_curvature": d["total_curvature"], "method": d["method"]}

    out["compare"] = _try(both)
    if ocfgs:
        def energy() -> dict:
            from .energies import energy_variation

            v = energy_variation(ocfgs, source="mKdV orbit (flows.flow_orbit)")
            return {"stats": v.stats, "points": v.points, "source": v.source,
                    "max_residual": v.max_residual}

        out["energies"] = _try(energy)
        out["twists"] = _try(_twists, ocfgs[::8])
    else:
        out["energies"] = {"status": m.get("status", "not computed: no mKdV orbit")}
        out["twists"] = {"status": m.get("status", "not computed: no mKdV orbit")}
    return out


def _image(n: int, orientation: str, seed: int) -> dict:
    from ..homotopy.images import image_interval

    return image_interval(n, orientation, starts=2, seed=seed, probes=3).to_dict()


def _small_n(n: int, orientation: str, seed: int, starts: int) -> dict:
    from ..homotopy.images import small_n_check

    return small_n_check(n, orientation, starts=starts, seed=seed)


def verify_task(item: SweepItem, seed: int) -> dict:
    """Sweep kind ``verify.item``: one check (``params['check']``) for one N (and orientation)."""
    check = item.params.get("check")
    n = int(item.n)
    if check == "anti_fibre":
        return _try(_anti_fibre, n, seed)
    if check == "oriented_fibre":
        return _try(_oriented_fibre, n, seed)
    if check == "image":
        return _try(_image, n, str(item.orientation), seed)
    if check == "small_n":
        return _try(_small_n, n, str(item.orientation), seed, int(item.params.get("starts", 40)))
    raise InvalidInputError(f"unknown verification check {check!r}")


# ---------------------------------------------------------------------------- the report
@dataclass
class VerificationReport:
    """All verdicts of :func:`verify` with the run's parameters."""

    ns: list[int]
    verdicts: list[Verdict]
    seed: int
    params: dict
    backend: str
    elapsed: float
    version: str = __version__
    raw: dict = field(default_factory=dict, repr=False)

    def verdict(self, claim: str, n: int | None = None,
                orientation: str | None = None) -> Verdict:
        for v in self.verdicts:
            if v.claim == claim and v.n == n and (orientation is None
                                                  or v.orientation == orientation):
                return v
        raise KeyError((claim, n, orientation))

    def summary(self) -> dict[str, dict[str, int]]:
        out: dict[str, dict[str, int]] = {}
        for v in self.verdicts:
            out.setdefault(v.claim, {k: 0 for k in _VERDICTS})[v.verdict] += 1
        return out

    def to_dict(self) -> dict:
        return {"ns": self.ns, "seed": self.seed, "params": self.params,
                "backend": self.backend, "elapsed": self.elapsed, "version": self.version,
                "tolerances": dict(TOLERANCES), "claims": {k: {"title": t, "statement": s}
                                                           for k, (t, s) in CLAIMS.items()},
                "summary": self.summary(), "verdicts": [v.to_dict() for v in self.verdicts]}

    def markdown(self) -> str:
        lines = ["# Verification of the numerical claims of sec:final", "",
                 f"kaleidospace {self.version}; N = {_ns_text(self.ns)}; master seed "
                 f"{self.seed}; backend {self.backend}; {self.elapsed:.1f} s "
                 f"({self.params.get('items_computed', '?')} items computed, "
                 f"{self.params.get('items_from_store', '?')} read from the store).", "",
                 "Verdicts: *holds*, *fails*, *holds with qualification* (stated), *not "
                 "computed* (reason stated). Every number is in report.json.", "",
                 "## Tolerances", ""]
        lines += [f"- `{k}`: {v:g}" for k, v in TOLERANCES.items()]
        lines += ["", "## Summary", "", "| claim | holds | qualified | fails | not computed |",
                  "|---|---|---|---|---|"]
        for claim, cnt in self.summary().items():
            lines.append(f"| {CLAIMS[claim][0]} | {cnt[HOLDS]} | {cnt[QUALIFIED]} | "
                         f"{cnt[FAILS]} | {cnt[NOT_COMPUTED]} |")
        for claim, (title, statement) in CLAIMS.items():
            vs = [v for v in self.verdicts if v.claim == claim]
            if not vs:
                continue
            lines += ["", f"## {title}", "", f"Claim: {statement}.", "",
                      f"Method: {vs[0].method or '-'}", "",
                      "| N | orient. | verdict | key numbers | qualification / notes |",
                      "|---|---|---|---|---|"]
            for v in vs:
                notes = "; ".join([v.qualification] * bool(v.qualification) + v.notes)
                lines.append(f"| {'all' if v.n is None else v.n} | {v.orientation or '-'} | "
                             f"**{v.verdict}** | {_key_numbers(v.numbers)} | "
                             f"{notes.replace('|', '/')} |")
        return "\n".join(lines) + "\n"

    def write(self, out_dir: str | Path) -> dict[str, str]:
        """report.md, report.json and the figures into ``out_dir``; returns the paths."""
        from ..cli.common import to_jsonable

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = {"md": out / "report.md", "json": out / "report.json"}
        paths["json"].write_text(json.dumps(to_jsonable(self.to_dict()), indent=1))
        paths.update(self._figures(out))
        paths["md"].write_text(self.markdown() + "\n## Figures\n\n" + "\n".join(
            f"![{k}]({Path(p).name})" for k, p in paths.items() if k.startswith("fig")) + "\n")
        return {k: str(v) for k, v in paths.items()}

    def _figures(self, out: Path) -> dict[str, Path]:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        figs: dict[str, Path] = {}
        try:
            v = self.verdict("n_arccos")
        except KeyError:
            v = None
        if v is not None and v.numbers.get("ns"):
            fig, ax = plt.subplots(figsize=(5, 3.4))
            ax.plot(v.numbers["ns"], v.numbers["values"], "o-", ms=3)
            if v.numbers.get("limit") is not None:
                ax.axhline(v.numbers["limit"], color="0.5", ls="--", lw=0.8,
                           label=f"extrapolated {v.numbers['limit']:.6f}")
                ax.legend(fontsize=7)
            ax.set_xlabel("N")
            ax.set_ylabel("N arccos(c*_N)")
            ax.set_title("anti-oriented extreme value", fontsize=9)
            fig.tight_layout()
            figs["fig_n_arccos"] = out / "n_arccos.png"
            fig.savefig(figs["fig_n_arccos"], dpi=110)
            plt.close(fig)
        ev = [v for v in self.verdicts if v.claim == "energies" and v.numbers.get("variation")]
        if ev:
            fig, ax = plt.subplots(figsize=(5.5, 3.4))
            names = sorted({k for v in ev for k in v.numbers["variation"]})
            for name in names:
                pts = [(v.n, v.numbers["variation"][name]) for v in ev
                       if name in v.numbers["variation"]]
                ax.semilogy([p[0] for p in pts], [max(p[1], 1e-17) for p in pts], "o-", ms=3,
                            label=name)
            ax.axhline(TOLERANCES["energy_almost_constant"], color="0.5", ls="--", lw=0.8)
            ax.set_xlabel("N")
            ax.set_ylabel("(max - min) / |mean|")
            ax.set_title("energy variation along the extreme fibres", fontsize=9)
            ax.legend(fontsize=6)
            fig.tight_layout()
            figs["fig_energies"] = out / "energies.png"
            fig.savefig(figs["fig_energies"], dpi=110)
            plt.close(fig)
        return figs


def _ns_text(ns: Sequence[int]) -> str:
    return f"{min(ns)}..{max(ns)}" if ns else "-"


def _key_numbers(numbers: dict, limit: int = 6) -> str:
    parts = []
    for k, v in numbers.items():
        if isinstance(v, float):
            parts.append(f"{k}={v:.3g}")
        elif isinstance(v, (int, str, bool)) and len(str(v)) < 40:
            parts.append(f"{k}={v}")
        if len(parts) >= limit:
            break
    return ", ".join(parts)


# ---------------------------------------------------------------------------- verdicts
def _status_ok(d: dict | None) -> tuple[bool, str]:
    if d is None:
        return False, "not computed: the sweep item failed"
    st = d.get("status", "computed")
    return st == "computed", st


def _images_verdicts(n: int, o: str, img: dict | None, seed: int) -> Verdict:
    ok, st = _status_ok(img)
    if not ok:
        return _not_computed("images", n, st, seed, o)
    probes = img.get("interior_probes", [])
    gaps = [c for c, feasible in probes if not feasible]
    numbers = {"low": img["low"]["value"], "high": img["high"]["value"],
               "paper_low": img["paper"][0], "paper_high": img["paper"][1],
               "low_kind": img["low"]["kind"], "high_kind": img["high"]["kind"],
               "probes_feasible": f"{len(probes) - len(gaps)}/{len(probes)}"}
    method = ("homotopy.images.image_interval: both ends by ascent/descent of c from seeded "
              "starts (KKT-verified critical points, or the exact degenerate ends c = +-1); "
              "interior probes by fixed-c Gauss-Newton")
    tol = {"end_agreement": img.get("tolerance", 1e-9)}
    if img["matches_paper"] and not gaps:
        return Verdict("images", n, HOLDS, numbers, method, tol, seed, o)
    if img["matches_paper"]:
        return Verdict("images", n, QUALIFIED, numbers, method, tol, seed, o,
                       qualification=f"ends agree, but probes at c = {gaps} found no point")
    return Verdict("images", n, FAILS, numbers, method, tol, seed, o)


def _n_arccos_verdict(ext: dict[int, dict], seed: int) -> Verdict:
    ns = sorted(n for n, e in ext.items() if e and e.get("status") == "computed")
    method = ("extreme.extreme_value (anti, maximum of c on M_N^-, KKT Newton), N arccos(c*_N); "
              "limit by homotopy.images.extrapolate_limit (least squares in even powers 1/N^k)")
    if len(ns) < 2:
        return _not_computed("n_arccos", None, "fewer than 2 values of c*_N available", seed)
    vals = [float(ns_ * math.acos(min(1.0, ext[ns_]["c_star_n"]))) for ns_ in ns]
    diffs = np.diff(vals)
    mono = bool(np.all(diffs < -TOLERANCES["monotone"]))
    numbers: dict[str, Any] = {"ns": ns, "values": vals, "differences": diffs.tolist(),
                               "monotone_decreasing": mono,
                               "differences_shrinking": bool(np.all(np.abs(diffs[1:])
                                                                    < np.abs(diffs[:-1])))}
    for parity in (0, 1):
        sub = [v for n, v in zip(ns, vals, strict=True) if n % 2 == parity]
        numbers[f"monotone_{'even' if parity == 0 else 'odd'}"] = bool(
            len(sub) < 2 or np.all(np.diff(sub) < -TOLERANCES["monotone"]))
    try:
        from ..homotopy.images import extrapolate_limit
        fit_ns = [n for n in ns if n >= 8]
        if len(fit_ns) >= 5:
            lim = extrapolate_limit(fit_ns, [vals[ns.index(n)] for n in fit_ns], terms=3)
            numbers.update(limit=lim.limit, limit_error=lim.error_estimate)
    except ImportError:
        numbers["limit"] = None
    tol = {"monotone": TOLERANCES["monotone"]}
    if not mono:
        return Verdict("n_arccos", None, FAILS, numbers, method, tol, seed,
                       notes=["N arccos(c*_N) is not monotone decreasing over the range"])
    qual = (f"monotone decreasing for N = {ns[0]}..{ns[-1]}; convergence is inferred from "
            "shrinking differences" + (f" and the extrapolated limit {numbers['limit']:.8g} "
                                       f"(+- {numbers['limit_error']:.1g})"
                                       if numbers.get("limit") is not None else "")
            + ", not proven by finitely many N"
            + (f" (only {len(ns)} values: convergence not assessed)" if len(ns) < 4 else ""))
    return Verdict("n_arccos", None, QUALIFIED if numbers["differences_shrinking"] else FAILS,
                   numbers, method, tol, seed, qualification=qual)


def _claim_dims(claim: str, n: int, dims: list[tuple[str, dict]], seed: int) -> Verdict:
    method = ("homotopy.dimension.local_dimensions at the extreme configuration(s): real "
              "dimension by second-order (Hessian of the Lagrangian, Morse-Bott) analysis and "
              "neighbourhood sampling; Zariski and complex local dimension reported alongside")
    numbers: dict[str, Any] = {}
    quals = []
    for label, d in dims:
        ok, st = _status_ok(d)
        if not ok:
            return _not_computed(claim, n, st, seed)
        numbers.update({f"{label}_real": d["real"], f"{label}_zariski": d["zariski"],
                        f"{label}_complex": d["complex"], f"{label}_case": d["real_case"]})
        if d["complex"] != 1:
            quals.append(f"{label}: complex local dimension {d['complex']} (real 1)")
        if d["zariski"] != 1 and n > 6:
            quals.append(f"{label}: Zariski tangent dimension {d['zariski']} (= N-5 expected "
                         "at a critical point)")
    reals = [d["real"] for _, d in dims]
    if any(r is None for r in reals):
        return Verdict(claim, n, NOT_COMPUTED, numbers, method, {}, seed,
                       notes=["real dimension undetermined"])
    if all(r == 1 for r in reals):
        verdict = QUALIFIED if any("complex" in q for q in quals) else HOLDS
        return Verdict(claim, n, verdict, numbers, method, {"rank_rtol": 1e-8}, seed,
                       qualification="; ".join(q for q in quals if "complex" in q),
                       notes=[q for q in quals if "complex" not in q])
    return Verdict(claim, n, FAILS, numbers, method, {"rank_rtol": 1e-8}, seed, notes=quals)


def _energy_verdict(n: int, anti: dict | None, oriented: dict | None, seed: int) -> Verdict:
    tol = {"almost_constant": TOLERANCES["energy_almost_constant"],
           "constant": TOLERANCES["constant"]}
    variation: dict[str, float] = {}
    spread: dict[str, float] = {}
    sources: list[str] = []
    skipped: list[str] = []
    for label, block, names in (("anti", anti, ("elastic", "elastic_plus_twisting",
                                                "twisting")),
                                ("oriented", oriented, ("elastic", "elastic_plus_twisting",
                                                        "dipole", "coulomb",
                                                        "average_hinge"))):
        if block is None:
            continue
        e = block.get("energies")
        ok, st = _status_ok(e)
        if not ok:
            skipped.append(f"{label} fibre: {st}")
            continue
        sources.append(e["source"])
        for name in names:
            if name in e["stats"]:
                st_ = e["stats"][name]
                variation[f"{label}:{name}"] = float(st_["relative_variation"])
                spread[f"{label}:{name}"] = float(st_["max"] - st_["min"])
    if not variation:
        return _not_computed("energies", n, "; ".join(skipped) or "no extreme fibre energies",
                             seed)
    method = "analysis.energies.energy_variation along " + " and ".join(sources)
    worst = max(v for k, v in variation.items() if not k.endswith("twisting"))
    numbers = {"variation": variation, "absolute_spread": spread,
               "worst_relative_variation": worst}
    if worst <= TOLERANCES["constant"]:
        return Verdict("energies", n, HOLDS, numbers, method, tol, seed,
                       notes=["constant to round-off"] + skipped)
    if worst <= TOLERANCES["energy_almost_constant"]:
        return Verdict("energies", n, QUALIFIED, numbers, method, tol, seed, notes=skipped,
                       qualification=f"'almost constant' read as relative variation <= "
                                     f"{TOLERANCES['energy_almost_constant']:g}; worst "
                                     f"{worst:.3g} (not constant)")
    bad = sorted(k for k, v in variation.items() if v > TOLERANCES["energy_almost_constant"])
    return Verdict("energies", n, FAILS, numbers, method, tol, seed,
                   notes=[f"relative variation above the tolerance for {', '.join(bad)}"]
                   + skipped)


def _row_dims(res: dict | None) -> tuple[list[dict], str]:
    if res is None:
        return [], "the sweep item failed"
    generic = [s for s in res["samples"] if s["degenerate"] is None and "dimensions" in s]
    return generic, ""


def verify(ns: Iterable[int], *, seed: int = 0, workers: int | None = None,
           scheduler: Any = None, store: ResultStore | str | None = None,
           progress: bool = True, small_n: Sequence[int] = (3, 4, 5), small_n_starts: int = 40,
           quick: bool = False) -> VerificationReport:
    """Check every claim of :data:`CLAIMS` for the N in ``ns`` (see the module docstring).

    Parameters
    ----------
    ns : iterable of int
        N >= 6 (the range of the paper is 6..50).
    seed : int
        Master seed (item seeds derived per item).
    workers, scheduler, store, progress
        As in :func:`kaleidospace.analysis.sweep.run_sweep`.
    small_n : sequence of int
        The N <= 5 checked for "no Kaleidocycles for N <= 5" (always run).
    small_n_starts : int
        Random starts per (N, orientation) there.
    quick : bool
        Skip the flows and the circle tracing (only extremes, images, dimensions, DOF, small N)
        -- those verdicts read "not computed: skipped (quick)".

    Returns
    -------
    VerificationReport
    """
    t0 = time.perf_counter()
    ns = sorted({check_n(n, 6) for n in ns})
    if not ns:
        raise InvalidInputError("verify needs at least one N >= 6")
    common = {"seed": seed, "workers": workers, "scheduler": scheduler, "store": store,
              "progress": progress}
    verdicts: list[Verdict] = []
    raw: dict[str, Any] = {}
    ok_ext, msg_ext = module_available("kaleidospace.homotopy.extreme")
    # ---------------- phase 1: extreme values
    ext_items = [extreme_item(n, "anti") for n in ns] + [extreme_item(n, "oriented")
                                                          for n in ns if n % 2 == 1]
    sw1 = run_sweep(ext_items, desc="verify: extremes", **common)
    ext = {(it.n, it.orientation): r for it, r in sw1.pairs()}
    raw["extremes"] = {f"{k[0]}:{k[1]}": v for k, v in ext.items()}
    # ---------------- phase 2: everything else
    items: list[SweepItem] = []
    for n in ns:
        items += [SweepItem("verify.item", n, o, None, {"check": "image"})
                  for o in ("anti", "oriented")]
        if not quick:
            items.append(SweepItem("verify.item", n, "anti", None, {"check": "anti_fibre"}))
            if n % 2 == 1:
                items.append(SweepItem("verify.item", n, "oriented", None,
                                       {"check": "oriented_fibre"}))
    for n in small_n:
        items += [SweepItem("verify.item", int(n), o, None,
                            {"check": "small_n", "starts": int(small_n_starts)})
                  for o in ("anti", "oriented")]
    generic_c: dict[tuple[int, str], float] = {}
    for n in ns:
        e = ext.get((n, "anti"))
        if e and e.get("status") == "computed" and e["c_star_n"] > 1e-6:
            generic_c[(n, "anti")] = round(0.5 * e["c_star_n"], 12)
        generic_c[(n, "oriented")] = 0.5
        if n == 6:
            generic_c[(6, "anti0")] = 0.0
    fibre_items = {key: SweepItem("table.fibre", key[0], key[1].replace("0", ""), c,
                                  {"starts": 6, "samples": 2, "keep_points": True})
                   for key, c in generic_c.items()}
    items += list(fibre_items.values())
    sw2 = run_sweep(items, desc="verify: claims", **common)
    res = {}
    for it, r in sw2.pairs():
        res[(it.kind, it.params.get("check"), it.n, it.orientation, it.c)] = r
    raw["items"] = [{**it.to_dict(), "result": r} for it, r in sw2.pairs()
                    if it.kind == "verify.item"]

    def get(check: str, n: int, o: str) -> dict | None:
        return res.get(("verify.item", check, n, o, None))

    # ---------------- verdicts
    for n in ns:
        for o in ("anti", "oriented"):
            if not ok_ext:
                verdicts.append(_not_computed("images", n, msg_ext, seed, o))
            else:
                verdicts.append(_images_verdicts(n, o, get("image", n, o), seed))
    if not ok_ext:
        verdicts.append(_not_computed("n_arccos", None, msg_ext, seed))
    else:
        verdicts.append(_n_arccos_verdict({n: ext.get((n, "anti")) for n in ns}, seed))
    for n in ns:
        anti = get("anti_fibre", n, "anti")
        ori = get("oriented_fibre", n, "oriented") if n % 2 == 1 else None
        if quick:
            for claim in ("fibre_1d", "conj1_circle", "conj1_involution", "conj2_sine_gordon",
                          "conj4_three_half_twists", "energies") + (("conj3_mkdv",)
                                                                    if n % 2 else ()):
                verdicts.append(_not_computed(claim, n, "skipped (quick)", seed))
            continue
        verdicts.extend(_fibre_verdicts(n, anti, ori, seed))
    verdicts.append(_twist_none_verdict(ns, res, fibre_items, seed, quick))
    verdicts.append(_not_computed(
        "conj5_limit_curve", None, "no limit-curve method in kaleidospace (the first sentence "
        "of item 5 is the n_arccos claim)", seed))
    verdicts.extend(_small_n_verdicts(small_n, get, seed))
    for n in ns:
        for o in ("anti", "oriented"):
            it = fibre_items.get((n, o))
            verdicts.append(_generic_verdict(n, o, it, res, ext, seed))
    if 6 in ns:
        verdicts.append(_n6_verdict(ext.get((6, "anti")),
                                    res.get(_key_of(fibre_items.get((6, "anti0")))), seed))
    order = list(CLAIMS)
    verdicts.sort(key=lambda v: (order.index(v.claim), -1 if v.n is None else v.n,
                                 v.orientation or ""))
    params = {"ns": ns, "small_n": list(small_n), "small_n_starts": small_n_starts,
              "quick": quick, "generic_c": {f"{k[0]}:{k[1]}": v for k, v in generic_c.items()},
              "items_computed": sw1.computed + sw2.computed,
              "items_from_store": sw1.from_store + sw2.from_store,
              "item_errors": {str(k): v for k, v in {**sw1.errors, **sw2.errors}.items()}}
    return VerificationReport(ns, verdicts, int(seed), params, sw2.backend,
                              time.perf_counter() - t0, raw=raw)


def _key_of(it: SweepItem | None) -> tuple | None:
    return None if it is None else (it.kind, None, it.n, it.orientation, it.c)


def _fibre_verdicts(n: int, anti: dict | None, ori: dict | None, seed: int) -> list[Verdict]:
    out: list[Verdict] = []
    ok, st = _status_ok(anti)
    odd = n % 2 == 1
    if not ok:
        claims = ["fibre_1d", "conj1_circle", "conj1_involution", "conj2_sine_gordon",
                  "conj4_three_half_twists", "energies"] + (["conj3_mkdv"] if odd else [])
        return [_not_computed(c, n, st, seed) for c in claims]
    # fibre one-dimensional at +-c*
    dims = [("+c*", anti["dims_plus"])]
    dims.append(("-c*" + (" (M+)" if odd else " (M-)"),
                 ori["dims"] if odd and ori and ori.get("status") == "computed"
                 else anti["dims_minus"]))
    out.append(_claim_dims("fibre_1d", n, dims, seed))
    # conjecture 1
    ct = anti["circle"]
    loop = ct["loop"]
    numbers = {"closed": loop["closed"], "closure_error": loop["closure_error"],
               "points_on_loop": f"{ct['points_on_loop']}/{ct['points_found']}",
               "loop_length": loop["loop_length"], "real_dimension": loop["real_dimension"],
               "kkt_gap_min": loop["kkt_gap_min"], "hessian_kernel": loop["hessian_kernel"],
               "c_star": ct["c_star"]}
    method_c = ("analysis.circle.circle_test: pseudo-arclength tracing of the critical set "
                "(bordered KKT system) until it closes mod O(3); independent extreme points "
                "(other seeds) must lie on the loop")
    tol = {"on_loop": ct["tol"], "closure": ct["tol"]}
    if loop["closed"] and ct["points_found"] and ct["points_on_loop"] == ct["points_found"] \
            and loop["real_dimension"] == 1:
        out.append(Verdict("conj1_circle", n, HOLDS, numbers, method_c, tol, seed, "anti",
                           notes=list(ct.get("notes", []))))
    elif ct["points_found"] == 0:
        out.append(Verdict("conj1_circle", n, NOT_COMPUTED, numbers, method_c, tol, seed,
                           "anti", notes=["no independent extreme point found"]))
    else:
        out.append(Verdict("conj1_circle", n, FAILS, numbers, method_c, tol, seed, "anti",
                           notes=list(ct.get("notes", []))))
    inv = ct.get("involution")
    if inv is None:
        out.append(_not_computed("conj1_involution", n, "involution test not run", seed))
    else:
        numbers = {k: inv[k] for k in ("target_orientation", "c_star", "target_c_star",
                                       "image_c_error", "image_residual", "found_distance")}
        v = HOLDS if inv["passed"] else FAILS
        out.append(Verdict("conj1_involution", n, v, numbers,
                           "analysis.circle.involution_test: images of the loop points are "
                           "critical points of -c in the target space (KKT residual), and an "
                           "independently computed minimum lies on the image loop",
                           {"tol": inv["tol"]}, seed, "anti"))
    # conjecture 2
    sg = anti["sine_gordon"]
    ok, st = _status_ok(sg)
    if not ok:
        out.append(_not_computed("conj2_sine_gordon", n, st, seed, "anti"))
    else:
        numbers = {"orbit_to_loop": sg["orbit_to_loop"], "loop_to_orbit": sg["loop_to_orbit"],
                   "period": sg["period"], "return_distance": sg["return_distance"]}
        good = (sg["period"] is not None and sg["orbit_to_loop"] < TOLERANCES["on_loop"]
                and sg["loop_to_orbit"] < TOLERANCES["on_loop"])
        out.append(Verdict("conj2_sine_gordon", n, HOLDS if good else FAILS, numbers,
                           "analysis.flows.flow_orbit (DOP853, one period) from the extreme "
                           "configuration; orbit samples -> traced loop (circle.distance_to_loop)"
                           " and loop samples -> orbit (flows.distance_to_orbit), mod O(3)",
                           {"on_loop": TOLERANCES["on_loop"]}, seed, "anti",
                           notes=[f"drift {sg['drift']}"]))
    # conjecture 3
    if odd:
        out.append(_conj3_verdict(n, ori, seed))
    # conjecture 4 (3 half twists)
    tw = anti["twists"]
    ok, st = _status_ok(tw)
    if not ok:
        out.append(_not_computed("conj4_three_half_twists", n, st, seed, "anti"))
    else:
        vals = sorted(set(tw["values"]))
        numbers = {"twisting_numbers": str(vals), "points": len(tw["values"]),
                   "max_integer_error": tw["max_integer_error"]}
        v = HOLDS if vals and all(abs(t) == 3 for t in vals) else FAILS
        out.append(Verdict("conj4_three_half_twists", n, v, numbers,
                           "analysis.topology.twisting_number (linking number of the doubled "
                           "centre curve and its push-off; Calugareanu-White cross-check) at "
                           "points along the traced extreme loop",
                           {"twist_integer": TOLERANCES["twist_integer"]}, seed, "anti"))
    out.append(_energy_verdict(n, anti, ori if odd and ori and ori.get("status") == "computed"
                               else None, seed))
    return out


def _conj3_verdict(n: int, ori: dict | None, seed: int) -> Verdict:
    ok, st = _status_ok(ori)
    if not ok:
        return _not_computed("conj3_mkdv", n, st, seed, "oriented")
    m, cmp_ = ori["mkdv"], ori["compare"]
    ok1, st1 = _status_ok(m)
    ok2, st2 = _status_ok(cmp_)
    if not ok1:
        return _not_computed("conj3_mkdv", n, st1, seed, "oriented")
    numbers = {"orbit_to_loop": m["orbit_to_loop"], "sum_kappa_max": m["sum_kappa_max"],
               "period": m["period"], "loop_closed": m["loop_closed"]}
    notes = []
    if ok2:
        numbers.update(velocity_angle_max=cmp_["velocity_angle_max"],
                       hausdorff=cmp_["hausdorff"])
    else:
        notes.append(f"mKdV vs sine-Gordon {st2}")
    method = ("mKdV orbit (flows.flow_orbit) vs the traced fibre (circle.trace_extreme_fibre, "
              "oriented, minimum of c); sum kappa along the orbit (frames.frame_from_hinges); "
              "flows.compare_flows: angle between the mKdV and sine-Gordon (sum sin w = 0) "
              "velocities mod the orbit, Hausdorff distance of the orbits")
    tol = {k: TOLERANCES[k] for k in ("on_loop", "sum_kappa", "velocity_angle")}
    good = (m["period"] is not None and m["orbit_to_loop"] < TOLERANCES["on_loop"]
            and m["sum_kappa_max"] < TOLERANCES["sum_kappa"])
    if ok2:
        good = good and cmp_["velocity_angle_max"] < TOLERANCES["velocity_angle"]
    if good and ok2:
        return Verdict("conj3_mkdv", n, HOLDS, numbers, method, tol, seed, "oriented")
    if good:
        return Verdict("conj3_mkdv", n, QUALIFIED, numbers, method, tol, seed, "oriented",
                       qualification="orbit = fibre and sum kappa = 0 hold; the comparison "
                                     "with sine-Gordon was not computed", notes=notes)
    return Verdict("conj3_mkdv", n, FAILS, numbers, method, tol, seed, "oriented", notes=notes)


def _twist_none_verdict(ns, res, fibre_items, seed, quick) -> Verdict:
    try:
        from .topology import twisting_number
    except ImportError as exc:
        return _not_computed("conj4_no_one_or_two", None, f"{exc.name} unavailable", seed)
    seen: dict[int, int] = {}
    bad = []
    points = 0
    for it in fibre_items.values():
        r = res.get(_key_of(it))
        if not r:
            continue
        for s in r["samples"]:
            if s.get("hinges") is None or s["degenerate"] is not None:
                continue
            t = twisting_number(Configuration(np.asarray(s["hinges"]), it.orientation,
                                              unit_tol=1e-6)).twisting_number
            points += 1
            seen[int(t)] = seen.get(int(t), 0) + 1
            if abs(int(t)) in (1, 2):
                bad.append((it.n, it.orientation, it.c, int(t)))
    for n in ns:
        for check, o in (("anti_fibre", "anti"), ("oriented_fibre", "oriented")):
            r = res.get(("verify.item", check, n, o, None))
            tw = (r or {}).get("twists", {})
            if tw.get("status") == "computed":
                for t in tw["values"]:
                    points += 1
                    seen[int(t)] = seen.get(int(t), 0) + 1
                    if abs(int(t)) in (1, 2):
                        bad.append((n, o, "extreme", int(t)))
    numbers = {"points": points, "twisting_numbers_seen": json.dumps(seen, sort_keys=True),
               "with_one_or_two": len(bad)}
    method = ("twisting numbers (analysis.topology.twisting_number) of every non-degenerate "
              "sampled point: generic fibres of both orientations (table.fibre samples) and "
              "the extreme loops / orbits")
    if points == 0:
        return _not_computed("conj4_no_one_or_two", None, "no sampled configurations", seed)
    if bad:
        return Verdict("conj4_no_one_or_two", None, FAILS, numbers, method, {}, seed,
                       notes=[f"found (N, orientation, c, Tt) = {bad[:5]}: non-degenerate "
                              "points of (eq:DH) (residual <= 1e-11) whose twisting number is "
                              "1 or 2; whether their strips self-intersect (physical "
                              "realisability) is not checked"])
    return Verdict("conj4_no_one_or_two", None, QUALIFIED, numbers, method, {}, seed,
                   qualification=f"none among {points} sampled configurations (N = "
                                 f"{_ns_text(ns)}); a sample, not a proof of absence")


def _small_n_verdicts(small_n, get, seed) -> list[Verdict]:
    out = []
    for n in small_n:
        numbers: dict[str, Any] = {}
        status = []
        holds = True
        for o in ("anti", "oriented"):
            r = get("small_n", int(n), o)
            ok, st = _status_ok(r)
            if not ok:
                status.append(f"{o}: {st}")
                continue
            numbers[f"{o}_nondegenerate"] = r["converged_nondegenerate"]
            numbers[f"{o}_degenerate"] = r["converged_degenerate"]
            numbers[f"{o}_failed"] = r["failed"]
            numbers[f"{o}_starts"] = r["starts"]
            holds = holds and bool(r["holds"])
        method = ("homotopy.images.small_n_check: Newton onto M_N (c free) from random hinges; "
                  "every converged point must be degenerate (|c| = 1 or folded)")
        if status:
            out.append(_not_computed("small_n", int(n), "; ".join(status), seed))
        else:
            out.append(Verdict("small_n", int(n), HOLDS if holds else FAILS, numbers, method,
                               {"degenerate": 1e-6}, seed,
                               notes=["evidence from seeded starts, not a proof"]))
    return out


def _generic_verdict(n, o, it, res, ext, seed) -> Verdict:
    method = ("table.fibre at a generic c inside the image (anti: c*_N/2; oriented: 0.5): "
              "points from seeded starts, homotopy.dimension.local_dimensions at the "
              "non-degenerate ones (all three kinds)")
    if it is None:
        if n == 6 and o == "anti":
            return Verdict("generic_dof", n, QUALIFIED, {"c_star": (ext.get((6, "anti")) or {})
                                                         .get("c_star_value")}, method, {},
                           seed, o, qualification="the image of pi_c on M_6^- is the single "
                                                  "value c = 0 (no generic c): see n6_remark")
        return _not_computed("generic_dof", n, "no c*_N, no generic c chosen", seed, o)
    r = res.get(_key_of(it))
    generic, why = _row_dims(r)
    if r is None:
        return _not_computed("generic_dof", n, why, seed, o)
    ev = r["evidence"]
    numbers: dict[str, Any] = {"c": it.c, "points": ev["reached"],
                               "best_residual": ev["best_residual"],
                               "generic_points": len(generic), "expected": n - 6}
    if not ev["nonempty"]:
        return Verdict("generic_dof", n, FAILS, numbers, method, {}, seed, o,
                       notes=["no real point found at a c the paper puts inside the image"])
    if not generic:
        strata = sorted({s["degenerate"] for s in r["samples"]})
        return Verdict("generic_dof", n, NOT_COMPUTED, numbers, method, {}, seed, o,
                       notes=[f"only degenerate points found: {strata}"])
    stat = [s["dimensions"] for s in generic]
    if any(d["zariski"]["status"] != "computed" for d in stat):
        return _not_computed("generic_dof", n, stat[0]["zariski"]["status"], seed, o)
    for kind in ("zariski", "complex", "real"):
        numbers[kind] = sorted({d[kind]["value"] for d in stat}, key=str)
    ok = all(numbers[k] == [n - 6] for k in ("zariski", "complex", "real"))
    for kind in ("zariski", "complex", "real"):
        numbers[kind] = str(numbers[kind])
    return Verdict("generic_dof", n, HOLDS if ok else FAILS, numbers, method,
                   {"rank_rtol": 1e-8}, seed, o)


def _n6_verdict(e: dict | None, r: dict | None, seed: int) -> Verdict:
    method = ("c*_6 from extreme.extreme_value; the fibre at c = 0 sampled (table.fibre) and "
              "its three local dimensions (homotopy.dimension)")
    if not e or e.get("status") != "computed":
        return _not_computed("n6_remark", 6, (e or {}).get("status", "no extreme"), seed)
    numbers: dict[str, Any] = {"c_star_6": e["c_star_value"]}
    generic, _ = _row_dims(r)
    if not generic:
        return Verdict("n6_remark", 6, NOT_COMPUTED, numbers, method, {}, seed, "anti",
                       notes=["no non-degenerate point at c = 0"])
    d = generic[0]["dimensions"]
    numbers.update({k: d[k]["value"] for k in ("zariski", "complex", "real")})
    ok = abs(e["c_star_value"]) < TOLERANCES["same_value"] and all(
        d[k]["value"] == 1 for k in ("zariski", "complex", "real"))
    return Verdict("n6_remark", 6, HOLDS if ok else FAILS, numbers, method,
                   {"c_zero": TOLERANCES["same_value"]}, seed, "anti",
                   notes=["N-6 = 0 would be the generic count; the real M_6^- sits at c = 0 "
                          "with one DOF"])


def _module(name: str) -> Any | None:  # pragma: no cover - small helper for callers
    try:
        return importlib.import_module(name)
    except ImportError:
        return None
