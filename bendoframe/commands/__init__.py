"""The ``bendoframe`` subcommands, one module each with ``register(subparsers)``."""

from . import convergence, figure, fit, new_plugin, plugins, run, sweep

#: Each module adds its parser with ``register(subparsers)``; its handler is ``set_defaults(func=...)``.
MODULES = [run, plugins, sweep, figure, convergence, fit, new_plugin]
