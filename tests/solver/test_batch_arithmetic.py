"""The batched step's dense arithmetic on the array API standard: on ``array_api_strict``,
which implements the standard and refuses everything else, each function gives numpy's
numbers (it wraps numpy, so to round-off: 1e-13 relative leaves a margin of ~100 ulps for
products of 15 x 15 matrices)."""

from __future__ import annotations

import numpy as np
import pytest

from bendoframe.solver import batch_arithmetic as arithmetic

xp = pytest.importorskip("array_api_strict")

B, N = 4, 9


def _inputs() -> dict[str, np.ndarray]:
    """The same random inputs at every call."""
    rng = np.random.default_rng(7)
    g = rng.standard_normal
    mass, force_y = g((B, N, N)) + 4.0 * np.eye(N), g((B, N, N))
    h = rng.random(B)
    real, cplx = arithmetic.newton_matrices(h, mass, force_y)
    algebraic = np.zeros(N, bool)
    algebraic[[3, N - 1]] = True
    return {"mass": mass, "force_y": force_y, "h": h, "real": real, "inv_real": np.linalg.inv(real), "inv_cplx": np.linalg.inv(cplx),
            "dphi": g((B, 3, N)), "Z": g((B, 3, N)), "forces": g((B, 3, N)), "frames": g((B, 3, N, N)),
            "differential": (~algebraic).astype(float), "algebraic": algebraic, "force": g((B, N)),
            "frame": g((B, N, N)), "y": g((B, N)), "y_new": g((B, N)), "atol": rng.random(B), "rtol": rng.random(B),
            "scale_m": rng.random(B) + 0.5, "scale_y": rng.random((B, 3)) + 0.5,
            "measured": np.array([0, 2, 5]), "rows": np.flatnonzero(~algebraic)}


def _both(fn, names: list[str], **fixed):
    """``fn`` on numpy arrays and on the same arrays in array_api_strict, as numpy arrays."""
    values = _inputs()
    here = fn(*(values[n] for n in names), **fixed)
    strict = fn(*(xp.asarray(values[n]) for n in names), **fixed)
    as_numpy = (lambda a: np.asarray(a)) if not isinstance(here, tuple) else (lambda t: tuple(map(np.asarray, t)))
    return here, as_numpy(strict)


def _close(a, b) -> None:
    np.testing.assert_allclose(b, a, rtol=1e-13, atol=1e-13 * float(np.max(np.abs(a))))


def test_the_namespace_of_numpy_arrays_is_numpy() -> None:
    assert arithmetic.namespace(np.zeros(2)) is np
    assert arithmetic.namespace(xp.zeros(2)) is xp


def test_the_newton_matrices() -> None:
    here, strict = _both(arithmetic.newton_matrices, ["h", "mass", "force_y"])
    for a, b in zip(here, strict):
        _close(a, b)
    assert np.iscomplexobj(here[1]) and not np.iscomplexobj(here[0])


def test_the_stage_correction() -> None:
    names = ["dphi", "frames", "Z", "differential", "h", "forces", "inv_real", "inv_cplx"]
    _close(*_both(arithmetic.stage_correction, names))


def test_the_norm_of_a_correction() -> None:
    values = _inputs()
    mass_rows = values["mass"][:, values["rows"], :]
    here = arithmetic.newton_norm(mass_rows, values["Z"], values["measured"], values["scale_m"], values["scale_y"], N)
    strict = arithmetic.newton_norm(*(xp.asarray(a) for a in (mass_rows, values["Z"], values["measured"],
                                                              values["scale_m"], values["scale_y"])), N)
    _close(here, np.asarray(strict))


def test_the_error_estimate_and_its_norm() -> None:
    """The estimate against the formula case by case (a solve with gamma M - h J, not its
    inverse: 1e-11 for these matrices' conditioning), in both namespaces, and its norm."""
    from bendoframe.solver.radau_iia import E

    names = ["h", "force", "dphi", "Z", "frame", "algebraic", "inv_real"]
    here, strict = _both(arithmetic.error_estimate, names)
    _close(here, strict)
    v = _inputs()
    for b in range(B):
        rhs = v["h"][b] * v["force"][b] + E @ (v["dphi"][b] + v["Z"][b] @ v["frame"][b].T)
        rhs[v["algebraic"]] = v["h"][b] * v["force"][b][v["algebraic"]]
        np.testing.assert_allclose(here[b], np.linalg.solve(v["real"][b], rhs), rtol=1e-11, atol=1e-11)
    names = ["mass", "rows", "y", "y_new", "measured", "atol", "rtol", "scale_m"]
    norm_here = arithmetic.error_norm(here, *(v[n] for n in names), N)
    norm_strict = arithmetic.error_norm(xp.asarray(here), *(xp.asarray(v[n]) for n in names), N)
    _close(norm_here, np.asarray(norm_strict))
    here[0, 0] = np.nan  # a case whose estimate is not finite is rejected: +inf
    assert np.isposinf(arithmetic.error_norm(here, *(v[n] for n in names), N)[0])
