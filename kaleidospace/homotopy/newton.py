"""Newton / Gauss-Newton correctors with minimum-norm steps.

The solution sets met here are manifolds (O(3) orbits times fibres), so the Jacobian is
rectangular or rank deficient; the step is the minimum-norm (pseudo-inverse) Newton step,
which converges quadratically to *a* nearby point of a smooth solution manifold
(Ben-Israel 1966; Allgower & Georg, *Introduction to Numerical Continuation Methods*, 2003,
section 3.3). Model: HomotopyContinuation.jl's ``newton`` with a result object and return code.

Examples
--------
>>> import numpy as np
>>> f = lambda x: np.array([x[0] ** 2 + x[1] ** 2 - 1.0])    # the unit circle
>>> j = lambda x: np.array([[2 * x[0], 2 * x[1]]])
>>> r = newton(f, j, np.array([2.0, 0.5]))
>>> r.success, r.residual < 1e-14
(True, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidInputError
from ..results import Result, StatusCode
from .linalg import min_norm_step, min_norm_steps

__all__ = ["NewtonCode", "NewtonOptions", "NewtonResult", "newton", "newton_many"]


class NewtonCode(StatusCode):
    """Return codes of :func:`newton`."""

    SUCCESS = "success"
    MAX_ITERS = "max_iters"
    DIVERGED = "diverged"
    NOT_FINITE = "not_finite"
    STAGNATED = "stagnated"
    SINGULAR = "singular"


@dataclass(frozen=True)
class NewtonOptions:
    """Tuning of :func:`newton`.

    atol : stop when max |F(x)| <= atol.
    step_tol : stop when |dx| <= step_tol * (1 + |x|) and max |F| <= sqrt(atol)
        (reached the attainable accuracy).
    max_iters : iteration limit.
    max_growth : declare divergence when max |F| exceeds ``max_growth`` times its start value.
    stagnation_window : if > 0, stop with ``stagnated`` when max |F| has not halved over this
        many iterations (a least-squares point with F != 0, e.g. an empty fibre); 0 = off.
    """

    atol: float = 1e-13
    step_tol: float = 1e-15
    max_iters: int = 30
    max_growth: float = 1e6
    stagnation_window: int = 0

    @classmethod
    def preset(cls, name: str) -> NewtonOptions:
        """'default', 'fast' (1e-10, 15 iterations) or 'conservative' (1e-14, 60)."""
        presets = {"default": cls(), "fast": cls(atol=1e-10, max_iters=15),
                   "conservative": cls(atol=1e-14, max_iters=60)}
        if name not in presets:
            raise InvalidInputError(f"preset must be one of {sorted(presets)}, got {name!r}")
        return presets[name]


@dataclass
class NewtonResult(Result):
    """Result of :func:`newton`: ``x``, ``residual`` (max |F(x)|), ``iterations``,
    ``accuracy`` (norm of the last step, an estimate of the distance to the solution set),
    the residual ``history``; ``status`` (also ``code``) a :class:`NewtonCode`."""

    x: np.ndarray
    residual: float
    iterations: int
    accuracy: float
    history: list[float] = field(default_factory=list)
    method: str = field(default="minimum-norm Newton / Gauss-Newton", kw_only=True)

    @property
    def code(self) -> NewtonCode:
        """The return code (``status``)."""
        return self.status


def newton(residual: Callable[[np.ndarray], np.ndarray], jacobian: Callable | None,
           x0: np.ndarray, options: NewtonOptions | None = None, *,
           step: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
           f0: np.ndarray | None = None, **step_kwargs) -> NewtonResult:
    """Minimum-norm Newton / Gauss-Newton from ``x0``.

    Parameters
    ----------
    residual, jacobian : callables
        F(x) (m,) and J(x) (m, k), dense array or scipy sparse (then the O(nnz) augmented
        solve of :func:`~kaleidospace.homotopy.linalg.min_norm_step` is used). Real or complex.
    x0 : ndarray (k,)
    options : NewtonOptions
    step : callable, optional
        ``step(x, rhs)`` -> the minimum-norm dx with J(x) dx = rhs, replacing
        ``min_norm_step(jacobian(x), rhs)`` (e.g. a structured solver that factors J(x) in
        its own workspaces, :class:`~kaleidospace.homotopy.linalg.AugmentedSolver`);
        ``jacobian`` is then not called.
    f0 : ndarray (m,), optional
        F(x0) when the caller has it already (it is then not evaluated again).

    Returns
    -------
    NewtonResult
    """
    opt = options or NewtonOptions()
    x = np.array(x0, dtype=np.result_type(np.asarray(x0).dtype, float), copy=True)
    f = np.asarray(residual(x) if f0 is None else f0)
    res = float(np.max(np.abs(f))) if f.size else 0.0
    history = [res]
    start = max(res, 1e-300)
    last_step = float("inf")
    near = math.sqrt(opt.atol)
    for it in range(opt.max_iters + 1):
        if not math.isfinite(res) or not np.all(np.isfinite(x)):
            return NewtonResult(x, res, it, last_step, history, status=NewtonCode.NOT_FINITE)
        if res <= opt.atol:
            return NewtonResult(x, res, it, last_step, history, status=NewtonCode.SUCCESS)
        if res > opt.max_growth * max(start, 1.0):
            return NewtonResult(x, res, it, last_step, history, status=NewtonCode.DIVERGED)
        if it == opt.max_iters:
            break
        try:
            dx = step(x, -f) if step is not None else min_norm_step(jacobian(x), -f,
                                                                    **step_kwargs)
        except np.linalg.LinAlgError:
            return NewtonResult(x, res, it, last_step, history, status=NewtonCode.SINGULAR)
        x = x + dx
        last_step = math.sqrt(float(np.vdot(dx, dx).real))
        f = np.asarray(residual(x))
        new_res = float(np.max(np.abs(f)))
        history.append(new_res)
        if new_res <= near and last_step <= opt.step_tol * (1.0 + np.linalg.norm(x)):
            code = NewtonCode.SUCCESS if new_res <= 10 * opt.atol else NewtonCode.STAGNATED
            return NewtonResult(x, new_res, it + 1, last_step, history, status=code)
        res = new_res
        w = opt.stagnation_window
        if w and len(history) > w and res > 0.5 * history[-1 - w] and res > opt.atol:
            return NewtonResult(x, res, it + 1, last_step, history, status=NewtonCode.STAGNATED)
    return NewtonResult(x, res, opt.max_iters, last_step, history, status=NewtonCode.MAX_ITERS)


def newton_many(evaluate: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
                x0: np.ndarray, options: NewtonOptions | None = None, *,
                step: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None
                ) -> list[NewtonResult]:
    """:func:`newton` from every row of ``x0`` (K, k) at once: the same iteration, stopping
    rules and return codes per row, with the residuals, Jacobians and steps of the rows still
    running computed together (one vectorised evaluation and one batched solve per iteration
    instead of K Python-level Newton runs).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(X, idx)`` -> (F (K', m), J (K', m, k)) at the rows X (K', k) of the
        running starts ``idx`` (K',) (indices into ``x0``, e.g. to look up a per-start
        parameter). Real or complex.
    x0 : ndarray (K, k)
    options : NewtonOptions
    step : callable, optional
        ``step(J, rhs)`` -> the minimum-norm steps of a stack (default
        :func:`~kaleidospace.homotopy.linalg.min_norm_steps`); a row with a non-finite step
        ends ``singular`` (where :func:`newton` would meet a LinAlgError).

    Returns
    -------
    list of NewtonResult, one per row, in order
    """
    opt = options or NewtonOptions()
    step = step or min_norm_steps
    x = np.array(x0, dtype=np.result_type(np.asarray(x0).dtype, float), copy=True)
    if x.ndim != 2:
        raise InvalidInputError(f"starts must have shape (K, k), got {x.shape}")
    kk = x.shape[0]
    out: list[NewtonResult | None] = [None] * kk
    if kk == 0:
        return []
    act = np.arange(kk)
    f, jac = evaluate(x, act)
    f, jac = np.asarray(f), np.asarray(jac)
    res = np.max(np.abs(f), axis=1, initial=0.0)
    history = [[float(r)] for r in res]
    start = np.maximum(res, 1e-300)
    last = np.full(kk, np.inf)
    near = math.sqrt(opt.atol)

    def finish(rows: np.ndarray, code: NewtonCode, iterations: int, resid: np.ndarray) -> None:
        for i, r in zip(rows.tolist(), resid.tolist(), strict=True):
            out[i] = NewtonResult(x[i].copy(), float(r), iterations, float(last[i]),
                                  history[i], status=code)

    for it in range(opt.max_iters + 1):
        r = res[act]
        bad = ~np.isfinite(r) | ~np.all(np.isfinite(x[act]), axis=1)
        done = bad | (r <= opt.atol) | (r > opt.max_growth * np.maximum(start[act], 1.0))
        if done.any():
            finish(act[bad], NewtonCode.NOT_FINITE, it, r[bad])
            ok = ~bad & (r <= opt.atol)
            finish(act[ok], NewtonCode.SUCCESS, it, r[ok])
            div = done & ~bad & ~ok
            finish(act[div], NewtonCode.DIVERGED, it, r[div])
            keep = ~done
            act, f, jac = act[keep], f[keep], jac[keep]
        if act.size == 0 or it == opt.max_iters:
            break
        dx = step(jac, -f)
        sing = ~np.all(np.isfinite(dx), axis=1)
        if sing.any():
            finish(act[sing], NewtonCode.SINGULAR, it, res[act[sing]])
            act, dx = act[~sing], dx[~sing]
            if act.size == 0:
                break
        x[act] = x[act] + dx
        last[act] = np.sqrt(np.einsum("ij,ij->i", dx.conj(), dx).real)
        f, jac = evaluate(x[act], act)
        f, jac = np.asarray(f), np.asarray(jac)
        new = np.max(np.abs(f), axis=1, initial=0.0)
        for i, v in zip(act.tolist(), new.tolist(), strict=True):
            history[i].append(v)
        conv = (new <= near) & (last[act] <= opt.step_tol
                                * (1.0 + np.linalg.norm(x[act], axis=1)))
        res[act] = new
        w = opt.stagnation_window
        stag = np.zeros(act.size, dtype=bool)
        if w and it + 1 >= w:
            before = np.array([history[i][-1 - w] for i in act.tolist()])
            stag = ~conv & (new > 0.5 * before) & (new > opt.atol)
        if conv.any() or stag.any():
            good = conv & (new <= 10 * opt.atol)
            finish(act[good], NewtonCode.SUCCESS, it + 1, new[good])
            finish(act[conv & ~good], NewtonCode.STAGNATED, it + 1, new[conv & ~good])
            finish(act[stag], NewtonCode.STAGNATED, it + 1, new[stag])
            keep = ~(conv | stag)
            act, f, jac = act[keep], f[keep], jac[keep]
    finish(act, NewtonCode.MAX_ITERS, opt.max_iters, res[act])
    return out
