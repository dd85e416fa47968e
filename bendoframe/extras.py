"""The optional extras, and the one error a missing optional package raises.

The core needs numpy, scipy, pluggy, pydantic and PyYAML; every other package belongs to
an extra of ``pyproject.toml`` (``pip install 'bendoframe[plots]'``). Each import of an
optional package is made inside :func:`needs` (tests/house/test_extras.py checks every
one), and a long task checks what it will need with :func:`require` before it starts, so a
missing package reads the same from the command line and from Python: one line naming the
feature, the package and the extra,

    bendoframe plot needs matplotlib: pip install 'bendoframe[plots]'

raised as :class:`OptionalDependencyError`, an ``ImportError`` without the bare
``ModuleNotFoundError`` chained to it. The feature is the one the user asked for: a
``needs`` around a call (``Result.plot``, ``bendoframe figure``) renames the error of a
``needs`` inside it (the module that imports matplotlib) when its own extra installs the
package. The command line prints the line and exits with status 2: the environment lacks
something, as with bad input; it is not a bug.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Iterator
from contextlib import contextmanager

_THREADS = {"threadpoolctl": "threadpoolctl"}
_SWEEP = {**_THREADS, "pyarrow": "pyarrow", "pandas": "pandas", "tqdm": "tqdm",
          "dask": "dask[distributed]", "distributed": "dask[distributed]"}
_PLOTS = {"matplotlib": "matplotlib", "PIL": "pillow", "tqdm": "tqdm"}
_FEATURES = {
    "sweep": _SWEEP,
    "figures": {**_SWEEP, "matplotlib": "matplotlib"},
    "fit": {**_THREADS, "emcee": "emcee"},
    "plots": _PLOTS,
    "video": {**_PLOTS, "imageio_ffmpeg": "imageio-ffmpeg"},
    "units": {"pint": "pint"},
    "convergence": {**_THREADS, "tqdm": "tqdm", "matplotlib": "matplotlib"},
    "threads": _THREADS,
}
#: extra -> {top-level import name: the requirement that installs it}: what each extra of
#: pyproject.toml brings (tests/house/test_extras.py holds the two equal). ``all`` is every
#: feature; the tools of the test suite and the docs are not features.
EXTRAS: dict[str, dict[str, str]] = {
    **_FEATURES, "all": {name: req for extra in _FEATURES.values() for name, req in extra.items()},
}


class OptionalDependencyError(ImportError):
    """A feature's optional package is not installed; the message is the one line to show.

    Attributes ``feature``, ``modules`` (the import names missing), ``packages`` (the
    requirements that install them) and ``extra`` say the same for a program.
    """

    def __init__(self, feature: str, modules: list[str], extra: str, instead: str = "") -> None:
        self.feature, self.modules, self.extra, self.instead = feature, list(modules), extra, instead
        self.packages = list(dict.fromkeys(EXTRAS[extra][m] for m in modules))
        names = ", ".join(self.packages[:-1]) + " and " * (len(self.packages) > 1) + self.packages[-1]
        alternative = f" ({instead})" if instead else ""
        super().__init__(f"{feature} needs {names}: pip install 'bendoframe[{extra}]'{alternative}",
                         name=modules[0])

    def __reduce__(self):  # pickled as its arguments (a worker's error reaches its parent)
        return type(self), (self.feature, self.modules, self.extra, self.instead)


@contextmanager
def needs(feature: str, extra: str, instead: str = "") -> Iterator[None]:
    """Turn the failed import of a package of ``extra`` inside the block into
    :class:`OptionalDependencyError` naming ``feature`` (and such an error from a ``needs``
    inside, for a package of ``extra``, into one naming ``feature``); other import errors
    pass through.

    Parameters
    ----------
    feature
        What needs the package, as the user asked for it (``"bendoframe plot"``,
        ``"Result.plot"``).
    extra
        The extra of :data:`EXTRAS` that installs it.
    instead
        What works without it, if anything (``"or write a .gif"``).
    """
    try:
        yield
    except OptionalDependencyError as exc:
        if not set(exc.modules) <= set(EXTRAS[extra]):
            raise  # another extra's package (an MP4's ffmpeg inside "bendoframe animate")
        raise OptionalDependencyError(feature, exc.modules, extra, instead) from None
    except ModuleNotFoundError as exc:
        module = (exc.name or "").partition(".")[0]
        if module not in EXTRAS[extra]:
            raise  # not a package this extra installs: a bug, or another layer's to report
        raise OptionalDependencyError(feature, [module], extra, instead) from None


def require(feature: str, *modules: str, extra: str, instead: str = "") -> None:
    """Raise :class:`OptionalDependencyError` naming every one of ``modules`` (top-level
    import names of ``extra``'s packages) that is not installed, without importing any."""
    unknown = [m for m in modules if m not in EXTRAS[extra]]
    if unknown:
        raise ValueError(f"the {extra} extra does not install {unknown}")
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        raise OptionalDependencyError(feature, missing, extra, instead)
