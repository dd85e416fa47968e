"""Tests of the spring-support plugin: the standard checks, then its own physics.

Run with ``python -m pytest tests`` once the package is installed (``pip install -e .``).
"""

from __future__ import annotations

import numpy as np
import pytest
from bendoframe_spring_support import SpringParams, SpringSupport
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from bendoframe.host.manager import default_plugins
from bendoframe.testing import check_reduces_to, parametrize_with_checks, point_load_deflection

stiffness = st.floats(min_value=0.0, max_value=1e4, allow_nan=False)


def support(k_t: float = 0.0, k_r: float = 0.0) -> SpringSupport:
    return SpringSupport(SpringParams(k_translation=k_t, k_rotation=k_r))


def tip_deflection(k_t: float, k_r: float) -> float:
    """w(1) under a unit point load at the tip x = 1."""
    return float(point_load_deflection(support(k_t, k_r).conditions(), 1.0, np.array([1.0]))[0])


def test_is_discovered_through_its_entry_point() -> None:
    registry = default_plugins()["support"]
    assert registry.get("spring-support") is SpringSupport
    assert registry.provider("spring-support").distribution == "bendoframe-spring-support"


@parametrize_with_checks([SpringSupport])
def test_conforms(plugin, check) -> None:
    check()


def test_zero_springs_are_the_papers_free_end() -> None:
    check_reduces_to(
        "support", SpringSupport, {"k_translation": 0.0, "k_rotation": 0.0}, "clamped-free"
    )


@pytest.mark.parametrize(
    "bad", [{"k_translation": -1.0}, {"k_rotation": -0.1}, {"k_translation": float("nan")}]
)
def test_negative_or_nan_stiffness_is_rejected_by_name(bad: dict) -> None:
    with pytest.raises(ValidationError, match=next(iter(bad))):
        SpringParams.model_validate(bad)


def test_tip_load_on_a_translational_spring() -> None:
    """A cantilever on a tip spring under a tip load P: w(L) = P / (3 B / L^3 + k_t).

    In our scaling, w(1) = 1 / (3 + K_t): the beam's own tip stiffness 3 B / L^3 and the
    spring act in parallel.
    """
    for k_t in (0.0, 1.0, 30.0):
        assert tip_deflection(k_t, 0.0) == pytest.approx(
            1.0 / (3.0 + k_t), rel=1e-12
        )  # exact cubics


def test_stiff_rotational_spring_is_a_guided_end() -> None:
    """K_r -> infinity: w_x(1) = 0 and w_xxx(1) = 0, the guided cantilever, w(1) = 1/12."""
    # The correction is O(1 / K_r): at K_r = 1e6 it is ~1e-7 of 1/12.
    assert tip_deflection(0.0, 1e6) == pytest.approx(1.0 / 12.0, rel=1e-5)


def test_stiff_translational_spring_pins_the_end() -> None:
    """K_t -> infinity: w(1) = 0, w_xx(1) = 0, the propped cantilever.

    A load at s = 1/2 on a propped cantilever deflects the midpoint by 7 / 768 (w = 7 P
    L^3 / (768 B)).
    """
    mid = point_load_deflection(support(1e8).conditions(), 0.5, np.array([0.5]))[0]
    assert mid == pytest.approx(7.0 / 768.0, rel=1e-6)  # O(1 / K_t) = 1e-8 correction


@settings(max_examples=40, deadline=None)
@given(k_t=stiffness, k_r=stiffness, dk=st.floats(min_value=0.1, max_value=100.0))
def test_stiffer_springs_deflect_the_tip_less(k_t: float, k_r: float, dk: float) -> None:
    """Adding stiffness can only reduce the tip's compliance (it stays positive)."""
    base = tip_deflection(k_t, k_r)
    assert base > 0.0
    assert tip_deflection(k_t + dk, k_r) < base
    assert tip_deflection(k_t, k_r + dk) <= base * (1 + 1e-12)  # equal when the end is already held


def small_drop_time(k_t: float, k_r: float, nu: float, volume: float, X: float) -> float:
    """t_X in the small-drop limit (supplement, "Asymptotics for small droplets").

    The drop is a point force -nu V_hat at x_+, and dx_+/dt = |nu| V_hat g_x(x_+; x_+) / 3
    with g the unit point-load deflection (eqs. ``E:asy_KBC``, ``E:asy_eq1``-``E:asy_eq4``
    with the spring conditions in place of ``E:asy_eq4``); for the free end g_x = s^2 / 2
    and t_X = 6 (1 - X) / (|nu| V_hat X) (eq. ``E:asy_result``).
    """
    conditions = support(k_t, k_r).conditions()
    s = np.linspace(X, 1.0, 201)
    d = 1e-6
    slope = np.array(
        [
            (
                point_load_deflection(conditions, p, np.array([p + d]))[0]
                - point_load_deflection(conditions, p, np.array([p - d]))[0]
            )
            / (2 * d)
            for p in s
        ]
    )
    speed = abs(nu) * volume * slope / 3.0
    return float(np.trapezoid(1.0 / speed, s))


def test_small_drop_time_of_the_free_end_is_the_supplements() -> None:
    # trapezoid rule on 201 points for a smooth integrand: error ~1e-6 relative
    assert small_drop_time(0.0, 0.0, 5.0, 0.1, 0.7) == pytest.approx(
        6 * 0.3 / (5 * 0.1 * 0.7), rel=1e-5
    )


@pytest.mark.slow
def test_a_sprung_end_slows_a_small_drop_as_the_asymptotics_say() -> None:
    """The full model at V_hat = 0.1 against the small-drop limit, with K_t = 2.

    The spring stiffens the strip, so the wall slope at the drop, and with it the speed,
    falls: t_0.7 rises from 5.14 (free) to 8.83 in the limit. At V_hat = 0.1 the full
    model differs from the limit by O(V_hat) (measured: 12 % for the free end, 0.5 % with
    this spring at 25 cells), so 15 % is the tolerance; the free end is run as well so
    that the slowing-down is measured, not assumed.
    """
    import bendoframe as bf

    times = {}
    for k_t in (0.0, 2.0):
        scene = bf.validate(
            {
                "channel": {"support": {"name": "spring-support", "k_translation": k_t}},
                "drop": {"volume": 0.1, "x_plus": 0.7},
                "physics": {"bendability": 5.0},
                "numerics": {"discretiser": {"name": "finite-volume", "cells": 25}, "rtol": 1e-6},
            }
        )
        result = bf.run_scene(scene)
        assert result.status.value == "reached_x1", result.message
        times[k_t] = result.t_X(0.7)
        assert times[k_t] == pytest.approx(small_drop_time(k_t, 0.0, 5.0, 0.1, 0.7), rel=0.15)
    assert times[2.0] > 1.5 * times[0.0]
