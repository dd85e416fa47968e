"""The ``bendoframe`` subcommands, one module each with ``register(subparsers)``."""

from . import animate, convergence, figure, new_plugin, plot, plugins, run, sweep

#: Each module adds its parser with ``register(subparsers)``; its handler is ``set_defaults(func=...)``.
MODULES = [run, plot, animate, plugins, sweep, figure, convergence, new_plugin]
