"""The ``bendoframe`` subcommands, one module each with ``register(subparsers)``."""

from . import plugins, run

#: Each module adds its parser with ``register(subparsers)``; its handler is ``set_defaults(func=...)``.
MODULES = [run, plugins]
