"""The ``bendoframe`` command line: :func:`main`, and one module per subcommand with ``register(subparsers)``."""

from bendoframe.cli.main import main

__all__ = ["main"]
