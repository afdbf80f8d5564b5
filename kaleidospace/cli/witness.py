"""``kaleidospace witness``: witness set (dimension, degree, trace test) of a fibre pi_c^{-1}(c)."""

from __future__ import annotations

import time

import click
import numpy as np

from ..errors import InvalidInputError
from ..moduli.validation import check_c, check_n
from .common import JSON, ORIENTATION, SEED, emit


def _local_dimension(system, rng: np.random.Generator, attempts: int = 20) -> int | None:
    """Corank of the Jacobian at a regular-looking point reached by Newton from random complex
    starts (the complex local dimension there), or None."""
    from ..homotopy.newton import NewtonOptions, newton

    for _ in range(attempts):
        x0 = rng.normal(size=system.n_unknowns) + 1j * rng.normal(size=system.n_unknowns)
        r = newton(system, system.jacobian, x0, NewtonOptions(atol=1e-12, max_iters=60))
        if r.success:
            sv = np.linalg.svd(system.jacobian(r.x), compute_uv=False)
            return int(system.n_unknowns - np.sum(sv > 1e-8 * sv[0]))
    return None


@click.command("witness")
@click.argument("n", type=int)
@ORIENTATION
@click.option("--c", "c_value", type=str, required=True, help="The fibre value c = cos(nu).")
@SEED
@click.option("--dim", "dim", type=int, default=None,
              help="Dimension of the component (default: corank of the Jacobian at a Newton "
                   "point).")
@click.option("--pin-b1/--no-pin-b1", default=True, show_default=True,
              help="Pin b_1 = (sqrt(1-c^2), 0, c) besides b_0 = e_3 (one copy of the quotient).")
@click.option("--method", type=click.Choice(["monodromy", "total_degree"]), default="monodromy",
              show_default=True)
@JSON
def witness_command(n: int, orientation: str, c_value: str, seed: int, dim: int | None,
                    pin_b1: bool, method: str, as_json: bool) -> None:
    """Witness set of the fibre pi_c^{-1}(c) of (eq:DH) modulo O(3): dimension, degree and
    the linear trace test."""
    from ..homotopy.witness import kaleidocycle_fibre_system, witness_set

    n = check_n(n)
    c = check_c(c_value)
    if abs(c) == 1.0:
        raise InvalidInputError("c = +-1: the gauge b_0 = e_3 with b_1 != +-b_0 is undefined")
    tic = time.perf_counter()
    system = kaleidocycle_fibre_system(n, orientation, c, pin_b1=pin_b1)
    if dim is None:
        dim = _local_dimension(system, np.random.default_rng(seed))
        if dim is None:
            raise InvalidInputError("no point of the fibre found by Newton; pass --dim")
    if dim < 0:
        raise InvalidInputError(f"--dim must be >= 0, got {dim}")
    if dim == 0 and method == "monodromy":
        raise InvalidInputError("dimension 0: use --method total_degree (monodromy here moves "
                                "the slices of a positive-dimensional set)")
    w = witness_set(system, dim, seed=seed, method=method)
    out = {"n": n, "orientation": orientation, "c": c, "pin_b1": pin_b1,
           "dimension": w.dimension, "degree": w.degree,
           "trace_test": {"residual": w.trace_test_residual, "passed": w.trace_test_passed,
                          "verdict": "complete" if w.trace_test_passed else "not certified",
                          "tol": w.trace_tol},
           "max_residual": w.max_residual, "method": w.method, "seed": seed,
           "seconds": time.perf_counter() - tic}
    emit(out, as_json)


COMMANDS = (witness_command,)
