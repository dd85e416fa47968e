"""The bracketed root finder that locates events: accurate, fast, never outside its bracket."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from bendoframe.toolkit.roots import bracketed_root

XTOL, RTOL = 1e-14, 4 * 2.220446049250313e-16


@settings(max_examples=300, deadline=None)
@given(root=st.floats(-0.9, 0.9), scale=st.floats(1e-3, 1e3), power=st.sampled_from([1, 3, 5]),
       wiggle=st.floats(0.0, 0.9))
def test_finds_the_root_of_a_monotone_function_to_the_tolerance(root, scale, power, wiggle):
    # f is strictly increasing on [-1, 1] (f' >= scale (1 - wiggle / 2) > 0) with its one
    # root at `root`: the answer must lie within xtol + rtol |x| of it.
    def f(x):
        return scale * ((x - root) ** power + wiggle * math.sin(x - root) / 2.0 + (x - root))

    x = bracketed_root(f, -1.0, 1.0, xtol=XTOL, rtol=RTOL)
    assert abs(x - root) <= XTOL + RTOL * abs(root)
    # as close as scipy's Brent method gets (the same tolerance)
    assert abs(x - brentq(f, -1.0, 1.0, xtol=XTOL, rtol=RTOL)) <= 2 * (XTOL + RTOL * abs(root))


def test_converges_superlinearly_on_a_smooth_function():
    # Bisection needs log2(2 / 1e-14) = 47 evaluations; interpolation on a smooth function
    # converges in a handful, as Brent's method does.
    calls = []

    def f(x):
        calls.append(x)
        return math.exp(x) - 2.0

    x = bracketed_root(f, 0.0, 1.0)
    assert x == pytest.approx(math.log(2.0), abs=1e-14)
    assert len(calls) <= 12


def test_never_slower_than_bisection_on_a_step():
    # A discontinuous sign change (an event function that jumps): the bracket still halves
    # at least every few steps, so the step is located to the tolerance.
    calls = []

    def f(x):
        calls.append(x)
        return -1.0 if x < 0.3 else 1.0

    x = bracketed_root(f, 0.0, 1.0, xtol=1e-12)
    assert abs(x - 0.3) <= 1e-12
    assert len(calls) <= 2 + 2 * 41  # twice bisection's count, log2(1 / 1e-12) = 40
    assert all(0.0 <= c <= 1.0 for c in calls)


def test_endpoints_that_are_roots_and_brackets_without_a_sign_change():
    assert bracketed_root(lambda x: x - 1.0, 0.0, 1.0) == 1.0
    assert bracketed_root(lambda x: x, 0.0, 1.0) == 0.0
    with pytest.raises(ValueError, match="same sign"):
        bracketed_root(lambda x: x * x + 1.0, -1.0, 1.0)
