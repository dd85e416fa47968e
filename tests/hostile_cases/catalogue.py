"""Every case of the harness, gathered from the modules of each class."""

from __future__ import annotations

from hostile_cases import (
    api,
    commands,
    faults,
    loaders,
    lost_work,
    nonsense,
    plugin_modules,
    random_results,
    random_scenes,
    wrong_answers,
)
from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures

MODULES = (wrong_answers, lost_work, loaders, nonsense, api, faults, plugin_modules, commands,
           random_scenes, random_results)


def all_cases(fx: Fixtures) -> list[Case]:
    """Every case, in a fixed order; names are unique."""
    cases = [case for module in MODULES for case in module.cases(fx)]
    names = [case.name for case in cases]
    dupes = {name for name in names if names.count(name) > 1}
    if dupes:
        raise ValueError(f"case names used twice: {sorted(dupes)}")
    return cases
