"""The Python API through ``python -c``: a wrong argument is refused at the call with an
exception that names it (SceneError, TypeError or ValueError raised by bendoframe itself),
not an AttributeError deep inside, and a right one gives a physical result."""

from __future__ import annotations

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML

#: The empty file ``load-empty`` reads: an input of the case (a file the snippet made itself
#: would count as an output the command left incomplete).
EMPTY = {"e.npz": b""}

#: The snippet's frame: a refusal from bendoframe's own code (or pydantic's validation) is
#: one line and exit 2; anything else escapes as a traceback.
WRAP = """\
import sys, traceback
import bendoframe as bf
from bendoframe import Result
try:
    {stmt}
except FileNotFoundError as exc:
    print(f"FileNotFoundError: {{exc}}", file=sys.stderr)
    sys.exit(2)
except (bf.SceneError, TypeError, ValueError) as exc:
    where = traceback.extract_tb(exc.__traceback__)[-1].filename
    if "/bendoframe/" not in where and "/pydantic" not in where:
        raise
    print(f"{{type(exc).__name__}}: {{exc}}".splitlines()[0], file=sys.stderr)
    sys.exit(2)
"""

REFUSED = {
    "run-override-string": "bf.run('s.toml', 'drop.volume=0.1')",
    "run-override-list": "bf.run('s.toml', ['drop.volume=0.1'])",
    "run-override-int-key": "bf.run('s.toml', {1: 0.1})",
    "run-override-none-key": "bf.run('s.toml', {None: 0.1})",
    "run-override-bad-value": "bf.run('s.toml', {'drop.volume': 'x'})",
    "run-override-no-field": "bf.run('s.toml', {'drop.nope': 1})",
    "run-override-empty-key": "bf.run('s.toml', {'': 1})",
    "run-keyword-no-field": "bf.run('s.toml', drop__nope=1)",
    "run-scene-int": "bf.run(123)",
    "run-scene-none": "bf.run(None)",
    "run-scene-bytes": "bf.run(b's.toml')",
    "run-scene-list": "bf.run([])",
    "run-scene-missing": "bf.run('missing.toml')",
    "run-scene-bad-mapping": "bf.run({'drop': 5})",
    "run-plugins-string": "bf.run('s.toml', plugins='x')",
    "load-scene-overrides-string": "bf.load_scene('s.toml', 'drop.volume=0.1')",
    "validate-string": "bf.validate('s.toml')",
    "validate-list": "bf.validate([1])",
    "sweep-jobs-0": "bf.sweep('s.toml', {'physics.bendability': [2.0]}, jobs=0)",
    "sweep-jobs-negative": "bf.sweep('s.toml', {'physics.bendability': [2.0]}, jobs=-1)",
    "sweep-jobs-float": "bf.sweep('s.toml', {'physics.bendability': [2.0]}, jobs=1.5)",
    "sweep-jobs-string": "bf.sweep('s.toml', {'physics.bendability': [2.0]}, jobs='2')",
    "sweep-axes-empty": "bf.sweep('s.toml', {})",
    "sweep-axes-no-field": "bf.sweep('s.toml', {'nope': [1]})",
    "sweep-axes-scalar": "bf.sweep('s.toml', {'physics.bendability': 2.0})",
    "sweep-axes-list": "bf.sweep('s.toml', [('physics.bendability', [2.0])])",
    "sweep-combine-bogus": "bf.sweep('s.toml', {'physics.bendability': [2.0]}, combine='bogus')",
    "sweep-t-x-out-of-range": "bf.sweep('s.toml', {'physics.bendability': [2.0]}, t_X=[2])",
    "sweep-t-x-scalar": "bf.sweep('s.toml', {'physics.bendability': [2.0]}, t_X=0.7)",
    "plot-snapshots-0": "Result.load('r.npz').plot('p.png', snapshots=0)",
    "plot-snapshots-negative": "Result.load('r.npz').plot('p.png', snapshots=-1)",
    "plot-snapshots-float": "Result.load('r.npz').plot('p.png', snapshots=1.5)",
    "plot-walls-bogus": "Result.load('r.npz').plot('p.png', walls='bogus')",
    "plot-path-suffix": "Result.load('r.npz').plot('p.txt')",
    "load-missing": "Result.load('missing.npz')",
    "load-scene-file": "Result.load('s.toml')",
    "load-empty": "Result.load('e.npz')",
    "t-x-out-of-range": "Result.load('r.npz').t_X(2)",
    "t-x-string": "Result.load('r.npz').t_X('a')",
    "wall-negative-time": "Result.load('r.npz').wall(-1.0)",
    "wall-nan": "Result.load('r.npz').wall(float('nan'))",
    "save-to-scene": "Result.load('r.npz').save('s.toml')",
    "save-to-directory": "Result.load('r.npz').save('.')",
}
OK = {
    "run-keyword": "bf.run('s.toml', drop__volume=0.2).save('out.npz')",
    "run-mapping": "bf.run('s.toml', {'drop.volume': 0.2}).save('out.npz')",
    "run-dict-scene": "bf.run(bf.load_scene('s.toml')).save('out.npz')",
    "run-example": "bf.run('example:reference', run__t_end=0.05).save('out.npz')",
    "run-path": "import pathlib; bf.run(pathlib.Path('s.toml')).save('out.npz')",
}


def _case(name: str, stmt: str, expect: tuple[str, ...], fx: Fixtures) -> Case:
    return Case(f"api/{name}", "api", "api", ["-c", WRAP.format(stmt=stmt)], expect, python=True, shown=f"python -c {stmt!r}  # import bendoframe as bf",
                files={"s.toml": CHEAP_TOML, "r.npz": fx.result, **EMPTY},
                result="out.npz" if expect == ("ok",) else None,
                outputs=["out.npz"] if expect == ("ok",) else [])


def cases(fx: Fixtures) -> list[Case]:
    out = [_case(name, stmt, ("refused",), fx) for name, stmt in REFUSED.items()]
    out += [_case(name, stmt, ("ok",), fx) for name, stmt in OK.items()]
    return out
