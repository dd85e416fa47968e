"""The ``bendoframe`` command line: :func:`main`, and one module per subcommand with ``register(subparsers)``."""

import os
import sys

#: The BLAS libraries' thread settings (OpenBLAS, OpenMP, MKL, Accelerate).
BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS")


def blas_environment() -> None:
    """One BLAS thread for every process the command starts, unless the environment says
    otherwise (bendoframe.solver.blas_threads says why). It must run before numpy loads."""
    for name in BLAS_THREAD_VARIABLES:
        os.environ.setdefault(name, "1")


blas_environment()

try:
    from bendoframe.cli.main import main  # after the BLAS environment is set
except KeyboardInterrupt:  # Ctrl-C while the command's modules load: nothing has run yet
    from bendoframe.cli.interrupts import exit_status

    print("bendoframe: interrupted while starting; nothing was run", file=sys.stderr)
    raise SystemExit(exit_status()) from None

__all__ = ["blas_environment", "main"]
