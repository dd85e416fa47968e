"""What the train tests share: models of drop trains, runs of them, and the K-drop asymptote
integrated on its own (docs/trains-model.md).

The asymptote is the small-drop law for K drops on a parallel channel,

    dx_i/dt = (|nu| / 3) sum_j V_j G_x(x_i; x_j),

with G(x; s) the strip's deflection under a unit load at s. It is integrated here by scipy's
``solve_ivp`` with G from :func:`bendoframe.testing.point_load_deflection` (its own 8 x 8
solve of the point-load problem, one load at a time, superposed here) and G_x by central
differences: nothing of the point-force plugin, whose beam carries every load through one
4 x 4 system and whose run uses the project's own integrator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from bendoframe_plugins.equal_angles import EqualAngles
from bendoframe_plugins.parallel import Parallel
from scipy.integrate import solve_ivp

from bendoframe.interfaces.model import DropAt, Model
from bendoframe.solver.integrate import integrate
from bendoframe.solver.resolution_control import ResolutionControl, gap_accuracy
from bendoframe.solver.settings import RunSettings
from bendoframe.testing import point_load_deflection

#: The central difference's step for G_x: its truncation error, (DX^2 / 6) G_xxx ~ 2e-11, and
#: its round-off, eps G / DX ~ 1e-12, are far below the tolerances the times are compared at.
DX = 1e-5


def train_model(support, drops, nu: float, geometry=None, wetting=None) -> Model:
    """The paper's model of a train: ``drops`` as (volume, x_+(0)) pairs, rear first."""
    return Model(bendability=nu, train=tuple(DropAt(v, x) for v, x in drops), support=support,
                 geometry=geometry or Parallel(), wetting=wetting or EqualAngles())


def run_train(system, t_end: float = 1e5, rtol: float = 1e-8, accuracy: float | None = None, **settings):
    """``system`` integrated with Radau (the error control adapting the resolution to
    ``accuracy``, and the tolerances following the gap, if one is given: a scene's run)."""
    control = None if accuracy is None else ResolutionControl(accuracy, gap_accuracy(accuracy))
    return integrate(system, RunSettings(t_end=t_end, method="Radau", rtol=rtol, atol=rtol * 1e-3,
                                         follow_gap=accuracy is not None, **settings), resolution=control)


def events(traj) -> list[tuple[str, tuple[int, ...], float]]:
    """A run's merges and departures: (kind, drops, t), in time order."""
    return [(d["kind"], tuple(d["drops"]), d["t"]) for d in traj.transitions if d["kind"] in ("merged", "left")]


def green_slope(conditions, x: float, s: float) -> float:
    """G_x(x; s): the slope at x of the strip under a unit load at s (central differences)."""
    w = point_load_deflection(conditions, s, np.array([x - DX, x + DX]))
    return float(w[1] - w[0]) / (2.0 * DX)


@dataclass
class Asymptote:
    """The K-drop asymptote's events (kind, drops, t) and each drop's front as a function of t."""

    events: list[tuple[str, tuple[int, ...], float]]
    pieces: list[tuple[float, float, tuple[int, ...], object]]

    def front(self, label: int, t: float) -> float:
        """x_+ of drop ``label`` at ``t`` (NaN once it has merged into another or left)."""
        for t0, t1, labels, dense in self.pieces:
            if t0 <= t <= t1:
                return float(dense(t)[labels.index(label)]) if label in labels else np.nan
        return np.nan


def _meeting(k: int, V: np.ndarray):
    """The dry gap between drops k and k + 1 of fronts ``f`` and lengths ``V``."""
    return lambda _, f: f[k + 1] - V[k + 1] - f[k]


def asymptote(conditions, drops, nu: float, t_end: float, rtol: float = 1e-12) -> Asymptote:
    """The K-drop asymptote from the fronts of ``drops`` ((V_j, x_j) pairs, rear first), to
    ``t_end`` or until no drop is left moving: merges where two drops' intervals
    (x_j - V_j, x_j) meet (the merged drop at the front's place, the volumes summed) and
    departures where a front reaches x = 1 or a rear x = 0, as the train's transitions."""
    labels, volumes = list(range(len(drops))), [float(v) for v, _ in drops]
    x, t = np.array([float(x) for _, x in drops]), 0.0
    found, pieces = [], []
    while labels and t < t_end:
        V = np.array(volumes)

        def speeds(_, fronts, V=V):
            return np.array([abs(nu) / 3.0 * sum(V[j] * green_slope(conditions, xi, xj) for j, xj in enumerate(fronts))
                             for xi in fronts])

        crossings = [_meeting(k, V) for k in range(len(labels) - 1)]
        crossings += [lambda _, f: 1.0 - f[-1], lambda _, f, V=V: f[0] - V[0]]
        for g in crossings:
            g.terminal, g.direction = True, -1
        sol = solve_ivp(speeds, (t, t_end), x, method="DOP853", rtol=rtol, atol=rtol * 1e-3, events=crossings,
                        dense_output=True)
        pieces.append((t, sol.t[-1], tuple(labels), sol.sol))
        t, x = float(sol.t[-1]), sol.y[:, -1]
        hit = [i for i, te in enumerate(sol.t_events) if te.size]
        if not hit or sol.status != 1:
            break
        i = min(hit, key=lambda i: sol.t_events[i][0])
        if i < len(labels) - 1:  # drops i and i + 1 meet: the merged drop keeps the lower label
            found.append(("merged", (labels[i], labels[i + 1]), t))
            volumes[i : i + 2] = [volumes[i] + volumes[i + 1]]
            x = np.delete(x, i)
            del labels[i + 1]
        else:
            gone = len(labels) - 1 if i == len(labels) - 1 else 0
            found.append(("left", (labels[gone],), t))
            x, _ = np.delete(x, gone), volumes.pop(gone)
            del labels[gone]
    return Asymptote(found, pieces)
