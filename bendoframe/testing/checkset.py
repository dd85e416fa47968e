"""The named checks of a plugin: one callable per check, as scikit-learn's estimator checks.

:func:`checks` lists every check of a kind for one plugin class, the static ones and those that
run the model, each as ``(name, callable)``; a callable raises :class:`AssertionError` naming
the plugin, the check, what was expected and what happened. :func:`parametrize_with_checks`
turns them into one pytest id each (``free-clamped-leaves_by_a_free_end``), and
:func:`check_plugin` runs them all. Listing the checks runs nothing: the runs are made when a
check first needs them, and shared by the checks of the same plugin.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Any

from bendoframe.host.manager import KINDS, Plugins
from bendoframe.interfaces import Plugin
from bendoframe.interfaces.params import PluginConfigError
from bendoframe.testing.discretisers import discretiser_checks
from bendoframe.testing.effects import effect_checks
from bendoframe.testing.geometries import geometry_checks
from bendoframe.testing.observers import observer_checks
from bendoframe.testing.params import shared_checks
from bendoframe.testing.runs import Runs
from bendoframe.testing.supports import support_checks
from bendoframe.testing.wetting import wetting_checks

if TYPE_CHECKING:
    import pytest

#: A check: its name and the callable that runs it.
NamedCheck = tuple[str, Callable[[], None]]

#: Each kind's own checks, after those every plugin shares (:func:`shared_checks`).
CHECKS: dict[str, Callable[..., list[NamedCheck]]] = {
    "support": support_checks,
    "wetting": wetting_checks,
    "geometry": geometry_checks,
    "discretiser": discretiser_checks,
    "effect": effect_checks,
    "observer": observer_checks,
}


def kind_of(cls: type[Plugin]) -> str:
    """The kind whose base class ``cls`` subclasses."""
    for kind, (_, base) in KINDS.items():
        if isinstance(cls, type) and issubclass(cls, base):
            return kind
    raise TypeError(f"{cls!r} subclasses none of the plugin base classes "
                    f"({', '.join(base.__name__ for _, base in KINDS.values())})")


def _named(kind: str, cls: type[Plugin], name: str, check: Callable[[], None]) -> Callable[[], None]:
    """``check`` with its failures saying which plugin and which check: an AssertionError, or a
    :class:`PluginConfigError` (the plugin refusing the reference case), becomes an
    AssertionError that names both. Anything else (a stub's NotImplementedError, a bug)
    propagates as it is."""
    who = f"{kind} {getattr(cls, 'name', cls.__name__)!r}"

    def run() -> None:
        try:
            check()
        except AssertionError as exc:
            raise AssertionError(f"{who} fails {name}: {exc}") from None
        except PluginConfigError as exc:
            raise AssertionError(f"{who} fails {name}: it refused the reference case: {exc}") from None

    run.__name__ = run.__qualname__ = name
    run.__doc__ = check.__doc__
    return run


def checks(kind: str, cls: type[Plugin], params: dict[str, Any] | None = None, *,
           installed: Plugins | None = None, **options: Any) -> Iterator[NamedCheck]:
    """Every check of ``kind`` for ``cls``, as ``(name, callable)``, static ones first.

    Parameters
    ----------
    kind
        ``support``, ``wetting``, ``geometry``, ``discretiser``, ``effect`` or ``observer``.
    params
        The plugin's parameters (default: each required field's first ``examples`` entry).
    installed
        The plugin set whose discretisers run the model (default: the installed plugins).
    options
        The kind's own options: a discretiser's ``expected_order`` (default 2; ignored for a
        geometric ladder) and ``volume_rtol`` (default 1e-10).
    """
    if kind not in CHECKS:
        raise ValueError(f"unknown kind {kind!r}; one of {', '.join(CHECKS)}")
    named = shared_checks(kind, cls, params)
    if isinstance(cls, type) and issubclass(cls, KINDS[kind][1]):  # else the first check says so
        named += CHECKS[kind](cls, params, Runs(installed), **options)
    for name, check in named:
        yield name, _named(kind, cls, name, check)


def check_plugin(kind: str, cls: type[Plugin], params: dict[str, Any] | None = None,
                 **options: Any) -> None:
    """Run every check of ``kind`` on ``cls`` (options as :func:`checks`); the first failure raises."""
    for _, check in checks(kind, cls, params, **options):
        check()


def check_params(kind: str, cls: type[Plugin], params: dict[str, Any] | None = None) -> None:
    """The checks every plugin shares: base class, name, help text, strict parameters."""
    for name, check in shared_checks(kind, cls, params):
        _named(kind, cls, name, check)()


def _entry(entry: Any) -> tuple[type[Plugin], dict[str, Any] | None, dict[str, Any]]:
    """A plugin class, ``(class, params)`` or ``(class, params, options)``."""
    if isinstance(entry, tuple):
        cls, params, *rest = entry
        return cls, params, (rest[0] if rest else {})
    return entry, None, {}


def parametrize_with_checks(plugins: Iterable[Any], *, installed: Plugins | None = None
                            ) -> pytest.MarkDecorator:
    """A ``pytest.mark.parametrize`` over ``(plugin, check)``: one test id per check.

    ``plugins`` holds plugin classes, or ``(class, params)`` / ``(class, params, options)``
    tuples; the kind of each is that of its base class. The test receives the class and a
    callable that runs the check::

        @parametrize_with_checks([FreeClamped, PinnedPinned, MaxDeflection])
        def test_conforms(plugin, check):
            check()

    The ids are ``<plugin name>-<check name>``. Needs pytest (the rest of the kit does not).
    """
    import pytest

    values, ids = [], []
    for entry in plugins:
        cls, params, options = _entry(entry)
        for name, check in checks(kind_of(cls), cls, params, installed=installed, **options):
            values.append((cls, check))
            ids.append(f"{cls.name}-{name}")
    return pytest.mark.parametrize(("plugin", "check"), values, ids=ids)
