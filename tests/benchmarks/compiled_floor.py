"""The compiled floor of the default run's step arithmetic, for one case, against Python's.

    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/compiled_floor.py --out tests/benchmarks/results/compiled_floor.txt

For the reference scene (nu = 5, V_hat = 0.3, x_+(0) = 0.7, default numerics) at each degree
the default run takes steps at (and at ``--degrees``): the state at t = 0.5 of the run at that
degree, its three stages at t + c_i h (h the run's step there), the matrices M = dPhi/dy + G
and J = dF/dy there, and the degree's constants are written to a text file;
``compiled_floor_step.c`` (compiled with ``cc -O2 -march=native -fcx-limited-range`` when a compiler is found, and
against LAPACK when one links) evaluates the stages' balances, the two LU factorisations, the
back-substitutions, one Newton iteration's algebra and the Jacobian, checks them against
Python's, and times them. The same parts are timed in Python as ``BalanceRadau`` calls them. Printed: the
parts per call, both ways, and the default run's cost built from its counts

    run = iterations (B3 + A) + (evaluations - 3 iterations) B3 / 3 + LU / 2 (LU_r + LU_c)
          + steps S_r + Jacobians Jac,

(B3: three stages' balances; A: one iteration's algebra with its two solves; S_r: the error
estimate's real solve; Jac: M and J; each degree weighted by the run's share of steps at it)
against the measured median CPU time of the run: what the run spends outside these parts
is the integrator's bookkeeping, the volume's restoring, events, record and the change of
degree.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import timeit
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from bendoframe_plugins.spectral_pressure.strip import CUBIC_ENDS
from scipy.linalg import lapack

import bendoframe as bf
from bendoframe.scenes.runner import build_model, build_system
from bendoframe.solver.radau_iia import A_INV, FROM_EIGEN, GAMMA, LAMBDA, TO_EIGEN, C

SOURCE = Path(__file__).with_name("compiled_floor_step.c")
REFERENCE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}, "run": {"profiles": 0}}
T_CASE = 0.5  # mid-run: the reference drop reaches x_+ = 1 at t = 0.97
#: The C balances must agree with Python's to this, relative to each array's largest entry:
#: the same sums in another order (BLAS against plain loops), a few hundred terms each.
BALANCE_TOL = 1e-12


@dataclass
class Case:
    """One real state of the reference scene at a degree, its stages and Newton matrices."""

    degree: int
    system: object
    t: float
    h: float
    y: np.ndarray
    stages: np.ndarray  # (3, n): y(t + c_i h) of the same run
    mass: np.ndarray
    force_y: np.ndarray
    differential: np.ndarray  # 1 on the differential rows, 0 on the algebraic ones


def scene(degree: int | None = None, t_end: float | None = None):
    """The reference scene, at a fixed ``degree`` (else the run chooses) and ``t_end``."""
    data = {key: dict(value) for key, value in REFERENCE.items()}
    if degree is not None:
        data["numerics"] = {"discretiser": {"name": "spectral-pressure", "degree": degree}}
    if t_end is not None:
        data["run"]["t_end"] = t_end
    return bf.validate(data)


def default_run(runs: int) -> tuple[dict, dict[int, int], float]:
    """The default run's counts, its steps at each degree and its median CPU time (s)."""
    bf.run_scene(scene())  # imports and caches warm
    cpus = []
    for _ in range(runs):
        s = scene()
        start = time.process_time()
        result = bf.run_scene(s)
        cpus.append(time.process_time() - start)
    degrees, counts = np.unique(np.asarray(result.resolution)[1:], return_counts=True)
    return result.stats, {int(d): int(k) for d, k in zip(degrees, counts)}, statistics.median(cpus)


def case_at(degree: int) -> Case:
    """The state at T_CASE of the reference run at ``degree``, and its stages one step on."""
    run = bf.run_scene(scene(degree, T_CASE))
    times = np.asarray(run.t)
    h = float(times[-1] - times[-2])  # the step the run took to reach T_CASE
    stages = np.array([bf.run_scene(scene(degree, T_CASE + ci * h)).y_final for ci in C])
    s = scene(degree)
    system = build_system(s, build_model(s))
    if not system.parallel or system.effects is not None or system.model.wetting.name != "equal-angles":
        raise SystemExit("compiled_floor: the kernel carries parallel walls, no effects, the equal-angles law")
    y = np.array(run.y_final)
    phi_y, force_y = system.balance_jacobian(T_CASE, y)
    mass = phi_y + system.balance(T_CASE, y)[1]
    mass[system.algebraic] = 0.0
    return Case(degree, system, T_CASE, h, y, stages, mass, force_y, (~system.algebraic).astype(float))


def newton_algebra(case: Case, phi_n: np.ndarray, balances, lus) -> np.ndarray:
    """dZ of one Newton iteration from the stage balances, as ``BalanceRadau._newton``."""
    (lu_r, piv_r), (lu_c, piv_c) = lus
    phis, frames, forces = balances
    Z = case.stages - case.y
    change = A_INV @ (phis - phi_n) + np.matmul(frames, (A_INV @ Z)[:, :, None])[:, :, 0]
    transformed = TO_EIGEN @ (change * case.differential - case.h * forces)
    w = np.empty((3, case.y.size))
    w[0] = lapack.dgetrs(lu_r, piv_r, -transformed[0])[0]
    w_cplx = lapack.zgetrs(lu_c, piv_c, -(transformed[1] + 1j * transformed[2]))[0]
    w[1], w[2] = w_cplx.real, w_cplx.imag
    return FROM_EIGEN @ w


def matrices(case: Case) -> tuple[np.ndarray, np.ndarray]:
    stiff = case.h * case.force_y
    return GAMMA * case.mass - stiff, LAMBDA * case.mass - stiff


def factorised(case: Case):
    real, cplx = matrices(case)
    lu_r, piv_r, _ = lapack.dgetrf(real)
    lu_c, piv_c, _ = lapack.zgetrf(cplx)
    return (lu_r, piv_r), (lu_c, piv_c)


def exported(case: Case) -> dict[str, np.ndarray]:
    """The degree's constants, the case and Python's results, in the order the C reads them."""
    s, N = case.system, case.degree
    times = case.t + case.h * C
    phis, frames, forces = s.balances(times, case.stages)
    phi_n = s.balance(case.t, case.y)[0]
    phi_y, force_y = s.balance_jacobian(case.t, case.y)
    dz = newton_algebra(case, phi_n, (phis, frames, forces), factorised(case))
    arrays = {
        "p_maps": s.p_maps, "powers": s.powers, "h_tests": s.h_tests, "test_z": s.test_z,
        "cubic_ends": CUBIC_ENDS, "table": s.support._table, "support_rhs": s.support.rhs,
        "h0_ends": s._h0_ends,
        "scalars": [s.mobility, s.model.bendability, case.h, GAMMA, LAMBDA.real, LAMBDA.imag],
        "a_inv": A_INV, "to_eigen": TO_EIGEN, "from_eigen": FROM_EIGEN,
        "differential": case.differential, "y_n": case.y, "Y": case.stages, "phi_n": phi_n,
        "mass": case.mass, "force_y": case.force_y, "py_phi": phis, "py_frame": frames[:, : N + 1, N + 1 :],
        "py_force": forces, "py_dz": dz, "test": s.test, "Dq": s.Dq, "I4q": s.I4q, "int4_end": s.cheb.int4_end,
        "c_maps": s.c_maps, "py_phi_y": phi_y, "py_force_y": force_y,
    }
    return {name: np.array(value, dtype=float) for name, value in arrays.items()}


def write(arrays: dict[str, np.ndarray], degree: int, path: Path) -> None:
    """``N .. Q ..``, then one line per array: its name, its size and its values (row-major)."""
    lines = [f"N {degree} Q {arrays['powers'].shape[0]}"]
    for name, value in arrays.items():
        lines.append(f"{name} {value.size} " + " ".join(f"{v:.17g}" for v in value.ravel()))
    path.write_text("\n".join(lines) + "\n")


def exported_balances(arrays: dict[str, np.ndarray], N: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The stages' (Phi, G's columns x_-, x_+, F) from the exported arrays alone, as the C
    computes them: the export holds everything the balances use (eqs. S13, S16, S17, S26)."""
    Y, Q = arrays["Y"], arrays["powers"].shape[0]
    mobility, nu = arrays["scalars"][:2]
    xm, xp = Y[:, N + 1], Y[:, N + 2]
    length, powers = xp - xm, np.arange(4)
    dry = np.stack([-xm, 1.0 - xp], axis=1)[:, :, None] ** powers  # d^j at each end
    monomials = dry[:, :, :, None] * ((1.0 / length)[:, None] ** powers)[:, None, None, :]
    out = monomials.reshape(-1, 32) @ arrays["table"]
    system, drop = out[:, :16].reshape(-1, 4, 4), out[:, 16:].reshape(-1, 4, 4)
    l4 = length**4
    mapped = Y[:, : N + 1] @ arrays["p_maps"].T
    rhs = arrays["support_rhs"] - l4[:, None] * np.einsum("kij,kj->ki", drop, mapped[:, 2 * Q + 2 :])
    cubic = np.linalg.solve(system, rhs[:, :, None])[:, :, 0]
    h = l4[:, None] * mapped[:, :Q] + cubic @ arrays["powers"].T + arrays["h0_ends"][0]
    ends = cubic @ arrays["cubic_ends"].T
    ends[:, 2:] += l4[:, None] * mapped[:, 2 * Q + 2 : 2 * Q + 4]
    ends[:, 1::2] /= length[:, None]
    ends += arrays["h0_ends"]
    tested = h @ arrays["h_tests"]
    phi, force = np.zeros_like(Y), np.zeros_like(Y)
    phi[:, : N + 1] = length[:, None] * tested[:, : N + 1]
    force[:, : N + 1] = -((mobility / length)[:, None] * h**3 * mapped[:, Q : 2 * Q]) @ arrays["test_z"]
    force[:, N + 1], force[:, N + 2] = Y[:, 0] + nu / ends[:, 0], Y[:, N] + nu / ends[:, 2]
    return phi, tested[:, N + 1 :].reshape(-1, 2, N + 1).transpose(0, 2, 1), force


def python_parts(case: Case, rounds: int, calls: int) -> dict[str, float]:
    """Each part as ``BalanceRadau`` calls it, median CPU microseconds per call."""
    s = case.system
    times = case.t + case.h * C
    real, cplx = matrices(case)
    lus = factorised(case)
    (lu_r, piv_r), (lu_c, piv_c) = lus
    phi_n = s.balance(case.t, case.y)[0]
    balances = s.balances(times, case.stages)
    b = phi_n.copy()

    def jacobian():
        s._last_gaps = None  # a Jacobian's state is new to the strip's cache in a run
        s.balance_jacobian(case.t, case.y)

    parts = {
        "balances": lambda: s.balances(times, case.stages),
        "lu_real": lambda: lapack.dgetrf(real),
        "lu_complex": lambda: lapack.zgetrf(cplx),
        "solve_real": lambda: lapack.dgetrs(lu_r, piv_r, b),
        "solve_complex": lambda: lapack.zgetrs(lu_c, piv_c, b),
        "algebra": lambda: newton_algebra(case, phi_n, balances, lus),
        "iteration": lambda: newton_algebra(case, phi_n, s.balances(times, case.stages), lus),
        "jacobian": jacobian,
    }
    out = {}
    for name, part in parts.items():
        timer = timeit.Timer(part, timer=time.process_time)
        out[name] = statistics.median(timer.repeat(rounds, calls)) / calls * 1e6
    return out


def compile_kernel(build: Path) -> tuple[Path, str] | None:
    """The C kernel, against LAPACK if it links, else with its own LU alone; ``None`` without a compiler."""
    found = [shutil.which(name) for name in ([os.environ["CC"]] if "CC" in os.environ else ["cc", "gcc"])]
    cc = next((path for path in found if path), None)
    if cc is None:
        return None
    exe = build / "step"
    # -fcx-limited-range: complex products without C99's infinity checks (a library call per
    # product), as Fortran's LAPACK computes them; the complex step's values are finite
    base = [cc, "-O2", "-march=native", "-fcx-limited-range", "-o", str(exe), str(SOURCE)]
    with_lapack = subprocess.run([*base, "-DHAVE_LAPACK", "-l:liblapack.so.3", "-lm"], capture_output=True,
                                 text=True, check=False)  # without LAPACK: the plain LU alone
    if with_lapack.returncode == 0:
        return exe, f"{' '.join(base[:4])} -DHAVE_LAPACK -l:liblapack.so.3"
    subprocess.run([*base, "-lm"], check=True)
    return exe, f"{' '.join(base[:4])} (no LAPACK linked: plain LU only)"


def compiled_parts(exe: Path, data: Path, rounds: int, calls: int) -> tuple[dict[str, float], dict[str, float]]:
    out = subprocess.run([str(exe), str(data), str(rounds), str(calls)], capture_output=True, text=True, check=True)
    checks, timings = {}, {}
    for line in out.stdout.splitlines():
        kind, *rest = line.split()
        if kind == "check":
            checks[rest[0]] = float(rest[1])
        elif kind == "time":
            timings[rest[0]] = float(rest[1])
    return checks, timings


def run_cost(parts: dict[str, float], stats: dict, share: float) -> float:
    """``share`` of the run's counted work (microseconds) at these parts' costs, by the formula
    of the module docstring."""
    iterations, evaluations = stats["newton_iterations"], stats["rhs_evaluations"]
    cost = (iterations * (parts["balances"] + parts["algebra"])
            + (evaluations - 3 * iterations) * parts["balances"] / 3
            + stats["lu_decompositions"] / 2 * (parts["lu_real"] + parts["lu_complex"])
            + stats["steps"] * parts["solve_real"] + stats["jacobian_evaluations"] * parts["jacobian"])
    return share * cost


@dataclass
class Measured:
    """One degree's parts, compiled and in Python, and the C's checks against Python."""

    degree: int
    compiled: dict[str, float]
    python: dict[str, float]
    checks: dict[str, float]


ROWS = (("balances", "three stages' balances (Phi, G, F)"), ("lu_real", "LU, real n x n (C: plain partial pivoting)"),
        ("lu_complex", "LU, complex n x n"), ("solve_real", "back-substitution, real"),
        ("solve_complex", "back-substitution, complex"),
        ("algebra", "Newton algebra (eigen-transform, 2 solves, back)"),
        ("iteration", "Newton iteration (balances + algebra)"), ("jacobian", "Jacobian (M, J)"),
        ("lapack_lu_real", "LU, real: LAPACK dgetrf (C: -llapack)"),
        ("lapack_lu_complex", "LU, complex: LAPACK zgetrf"), ("lapack_solve_real", "back-substitution, real: dgetrs"),
        ("lapack_solve_complex", "back-substitution, complex: zgetrs"))
#: The Python parts the LAPACK rows compare with (scipy's LAPACK calls are those parts).
SAME_PART = {"lapack_lu_real": "lu_real", "lapack_lu_complex": "lu_complex", "lapack_solve_real": "solve_real",
             "lapack_solve_complex": "solve_complex"}


def table(measured: list[Measured], stats: dict, steps_at: dict[int, int], python_run: float) -> list[str]:
    """The parts per call, and the run built from its counts, compiled against Python."""
    head = f"{'microseconds per call':50s}" + "".join(f" | N = {m.degree:2d} (n = {m.degree + 3}): C  Python  ratio"
                                                      for m in measured)
    lines = [head, "-" * len(head)]
    for key, label in ROWS:
        if any(key not in m.compiled for m in measured):
            continue  # LAPACK's rows without a LAPACK linked
        cells = []
        for m in measured:
            c, p = m.compiled[key], m.python[SAME_PART.get(key, key)]
            cells.append(f" | {c:17.2f} {p:7.1f} {p / c:6.0f}")
        lines.append(f"{label:50s}" + "".join(cells))
    total = sum(steps_at.values())
    floor = python = 0.0
    for m in measured:
        share = steps_at.get(m.degree, 0) / total
        floor += run_cost(m.compiled, stats, share)
        python += run_cost(m.python, stats, share)
    steps = stats["steps"]
    lines += [
        "",
        f"default run: {steps} steps ({', '.join(f'{k} at N = {d}' for d, k in sorted(steps_at.items()))}); "
        + ", ".join(f"{k} {stats[k]} ({stats[k] / steps:.2f}/step)" for k in
                    ("rhs_evaluations", "jacobian_evaluations", "lu_decompositions", "newton_iterations")),
        ("run = iterations (B3 + A) + (evaluations - 3 iterations) B3 / 3 + LU / 2 (LU_r + LU_c) + steps S_r"
         " + Jacobians Jac, B3 the three stages' balances, A the Newton algebra, S_r the real solve; each"
         " degree's parts weighted by its share of the steps"),
        f"counted arithmetic, compiled:                 {floor / steps:8.1f} us/step {floor / 1e3:7.3f} ms/run",
        f"counted arithmetic, Python (same counts):     {python / steps:8.1f} us/step {python / 1e3:7.3f} ms/run",
        (f"measured Python run (median CPU of run_scene): {python_run * 1e6 / steps:7.1f} us/step "
         f"{python_run * 1e3:7.3f} ms/run"),
        (f"  outside the counted parts (integrator bookkeeping, volume, events, record, "
         f"change of degree): {(python_run * 1e6 - python) / 1e3:.3f} ms/run"),
    ]
    return lines


def measure_degree(degree: int, exe: Path, build: Path, args) -> Measured:
    """The case at ``degree``, its parts timed compiled and in Python; the C's balances and
    Jacobian must agree with Python's."""
    case = case_at(degree)
    data = build / f"case_{degree}.txt"
    write(exported(case), degree, data)
    checks, compiled = compiled_parts(exe, data, args.rounds, args.calls)
    for name in ("phi", "force", "frame", "phi_y", "force_y"):
        if not checks[name] <= BALANCE_TOL:
            raise SystemExit(f"compiled_floor: the C balances differ from Python's at N = {degree}: "
                             f"{name} {checks[name]:.3e} > {BALANCE_TOL:g}")
    # dZ goes through the two solves: its difference is bounded by their condition times eps
    checks.update(zip(("cond_real", "cond_complex"), (np.linalg.cond(m) for m in matrices(case))))
    return Measured(degree, compiled, python_parts(case, args.rounds, args.python_calls), checks)


def header(args, how: str, load_before: float, measured: list[Measured]) -> list[str]:
    """The command, the date, the machine's load, the compiler and the checks."""
    lines = [
        f"# {' '.join(['python', *sys.argv])}",
        (f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} cores, load average "
         f"{load_before:.2f} before, {os.getloadavg()[0]:.2f} after (the machine is shared: medians)"),
        (f"# {how}; CPU time per call: C median of {args.rounds} rounds of {args.calls} calls, Python of "
         f"{args.rounds} rounds of {args.python_calls}; OPENBLAS_NUM_THREADS="
         f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"),
        f"# the case: the reference scene's state at t = {T_CASE} and its stages at t + c_i h, h the run's step there",
        ("# checks, C against Python, max |difference| / max |Python| (dZ/Z: over max |Z|; dZ: the algebra "
         "alone, from Python's balances; cond: 2-norm condition of gamma M - h J, lambda M - h J)"),
    ]
    for m in measured:
        lines.append(f"# N = {m.degree}: " + ", ".join(f"{k} {v:.1e}" for k, v in m.checks.items()))
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--degrees", type=int, nargs="*", default=[16], help="degrees beyond the default run's")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--calls", type=int, default=10_000, help="C calls per round")
    p.add_argument("--python-calls", type=int, default=1_000, help="Python calls per round")
    p.add_argument("--runs", type=int, default=9, help="timed runs of the default scene")
    p.add_argument("--out", type=Path, help="also write the output here")
    args = p.parse_args(argv)
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        build = Path(tmp)
        compiled = compile_kernel(build)
        if compiled is None:
            print("compiled_floor: no C compiler (cc, gcc or $CC) found: no compiled floor to measure")
            return 0
        exe, how = compiled
        stats, steps_at, python_run = default_run(args.runs)
        measured = [measure_degree(d, exe, build, args) for d in sorted(set(steps_at) | set(args.degrees))]
    lines = [*header(args, how, load_before, measured), "", *table(measured, stats, steps_at, python_run)]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
