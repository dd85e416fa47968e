"""Preloaded once by the local pool's fork server, so every worker forked from it starts
with bendoframe imported and the plugin registries built (building them scans the
installed distributions, which takes seconds; a worker would otherwise repeat it)."""

from bendoframe.host.manager import default_plugins

default_plugins()
