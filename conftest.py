"""Test configuration: one BLAS thread per process.

The machines have two cores and pytest-xdist runs two workers; numpy's BLAS threads would
oversubscribe them and slow the small dense linear algebra of the tests several-fold.
This must run before numpy is imported, hence a root conftest.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("MPLBACKEND", "Agg")
