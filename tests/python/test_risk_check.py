"""scripts/risk_check.py's statistics and risk-cost curve (issue 17), without running a plan.

The interval decides whether a limit R counts as confirmed, so it is checked against closed
forms: for k = 0 the exact upper end is 1 - (alpha/2)^(1/n), for k = n the lower end is
(alpha/2)^(1/n), and the interval is symmetric under k -> n - k.
"""
import importlib.util
import os

import pytest

SOURCE_DIR = os.environ.get(
    "CORRIDOR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="module")
def risk_check():
    spec = importlib.util.spec_from_file_location(
        "risk_check", os.path.join(SOURCE_DIR, "scripts", "risk_check.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_clopper_pearson_closed_forms(risk_check):
    for n in (10, 200, 10000):
        low, high = risk_check.clopper_pearson(0, n)
        assert low == 0.0
        assert high == pytest.approx(1.0 - 0.025 ** (1.0 / n), rel=1e-9)
        low, high = risk_check.clopper_pearson(n, n)
        assert high == 1.0
        assert low == pytest.approx(0.025 ** (1.0 / n), rel=1e-9)
    low, high = risk_check.clopper_pearson(29, 10000)
    mirrored = risk_check.clopper_pearson(10000 - 29, 10000)
    assert low == pytest.approx(1.0 - mirrored[1], abs=1e-12)
    assert high == pytest.approx(1.0 - mirrored[0], abs=1e-12)
    # The interval of docs/risk.md's table, 29 of 10 000.
    assert (round(100 * low, 3), round(100 * high, 3)) == (0.194, 0.416)


def test_risk_cost_curve_is_relative_to_the_two_sigma_plan(risk_check):
    rows = [
        {"scenario": "a", "plan": "2-sigma", "limit": None, "cost": 200.0, "length": 50.0,
         "status": "ok"},
        {"scenario": "a", "plan": "R = 0.001", "limit": 1e-3, "status": "no path"},
        {"scenario": "a", "plan": "R = 0.01", "limit": 1e-2, "cost": 230.0, "length": 55.0,
         "bound": 9e-3, "status": "ok"},
        {"scenario": "a", "plan": "R = 0.03", "limit": 3e-2, "cost": 210.0, "length": 50.0,
         "bound": 2e-2, "status": "planned"},
        {"scenario": "b", "plan": "R = 0.01", "limit": 1e-2, "cost": 1.0, "length": 1.0,
         "status": "ok"},  # no 2-sigma plan to compare with: left out
    ]
    curves = risk_check.risk_cost_curve(rows)
    assert list(curves) == ["a"]
    limits = [p["limit"] for p in curves["a"]]
    assert limits == [3e-2, 1e-2, 1e-3]  # loosest first
    assert curves["a"][0]["cost_ratio"] == pytest.approx(1.05)
    assert curves["a"][1]["cost_ratio"] == pytest.approx(1.15)
    assert curves["a"][1]["length_ratio"] == pytest.approx(1.1)
    assert curves["a"][1]["flown"] and not curves["a"][0]["flown"]
    table = "\n".join(risk_check.curve_table(curves))
    assert "| a | 0.001 | | no path |" in table
    svg = risk_check.curve_figure(curves)
    assert svg.startswith("<svg") and svg.count("<circle") == 2  # the no-path limit has no point
