"""Benchmarks are timings, not checks: every test here carries the ``benchmark`` marker, which
the default suite deselects (``python -m pytest tests/benchmarks -m benchmark --benchmark-only``)."""

import pytest


def pytest_collection_modifyitems(items):
    for item in items:
        if "benchmarks" in item.path.parts:
            item.add_marker(pytest.mark.benchmark)
