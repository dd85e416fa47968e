"""Bracket the bendability at which the reference drop takes t_0.7 = 1, three sweeps on one pool
of workers (docs/sweeps.md): ``python docs/examples/kept_workers.py`` prints (4.90625, 5.0)."""

from bendoframe.studies import sweep
from bendoframe.studies.sweep.kept_workers import workers_kept


def t07(nus: list[float], name: str) -> list[float]:
    """t_0.7 of the reference drop at each nu: one sweep on two workers."""
    spec = sweep.SweepSpec(base={"drop": {"volume": 0.3, "x_plus": 0.7}}, axes={"physics.bendability": nus},
                           output=name)
    sweep.run_sweep(spec, jobs=2, progress=False)
    return list(sweep.load_results(name).sort_values("nu")["t_0.7"])


def bracket(lo: float, hi: float, levels: int) -> tuple[float, float]:
    """The nu at which t_0.7 = 1 (it falls as nu grows), a quarter of the bracket a level."""
    with workers_kept():  # the levels' sweeps on one pool; the block's end stops its workers
        for level in range(levels):
            nus = [lo + (hi - lo) * f for f in (0.25, 0.5, 0.75)]
            slow = [nu for nu, t in zip(nus, t07(nus, f"level-{level}")) if t > 1.0]
            lo, hi = max(slow, default=lo), min((nu for nu in nus if nu not in slow), default=hi)
    return lo, hi


if __name__ == "__main__":  # the workers import this script again
    print(bracket(2.0, 8.0, 3))
