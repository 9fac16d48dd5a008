"""Overrides write values into the file at their dotted keys before the run,
and change what they should."""

from __future__ import annotations

import math

import pytest

import varmass


def test_an_exhaust_speed_override_scales_the_burnout_speed():
    # Tsiolkovsky's first problem (theory (8.29)): v_f = w ln(m0 / m_f), here
    # m0 / m_f = 1000 / 250.
    scenario = varmass.example("tsiolkovsky-free")
    for w in (1500.0, 2000.0, 3100.5):
        result = scenario.run({"parameters.w": w}, trajectory=False)
        burnout = result.event("burnout")
        assert math.isclose(burnout.state["v"], w * math.log(4.0), rel_tol=1e-9)


def test_an_override_equal_to_the_files_value_changes_nothing():
    scenario = varmass.example("tsiolkovsky-free")
    written = scenario.check()
    assert written["kind"] == "particle"
    plain = scenario.run(trajectory=False)
    same = scenario.run({"parameters.w": 2000.0}, trajectory=False)
    assert plain.summary == same.summary


def test_integer_and_formula_overrides_are_written_as_toml():
    scenario = varmass.example("tsiolkovsky-free")
    changed = scenario.with_overrides({"parameters.w": 1000, "particle.mass": "dry + propellant"})
    assert "w = 1000" in changed.text
    assert "mass = \"dry + propellant\"" in changed.text
    result = changed.run(trajectory=False)
    assert math.isclose(result.event("burnout").state["v"], 1000.0 * math.log(4.0), rel_tol=1e-9)


def test_tolerances_replace_the_files():
    scenario = varmass.example("tsiolkovsky-vertical")
    loose = scenario.run(rtol=1e-4, atol=1e-4, trajectory=False)
    tight = scenario.run(trajectory=False)
    assert loose.summary["stats"]["rhs_evals"] < tight.summary["stats"]["rhs_evals"]


def test_an_unknown_key_is_refused_with_the_nearest_suggested():
    scenario = varmass.example("tsiolkovsky-free")
    with pytest.raises(varmass.ScenarioError) as caught:
        scenario.run({"parameters.ww": 1.0})
    error = caught.value
    assert "parameters.ww" in error.message
    assert error.help is not None and "parameters.w" in error.help
    assert error.line is None


def test_a_value_the_kind_refuses_is_placed_at_its_line():
    scenario = varmass.example("tsiolkovsky-free")
    with pytest.raises(varmass.ScenarioError) as caught:
        scenario.run({"integrator.rtol": -1.0})
    error = caught.value
    line = next(i for i, text in enumerate(scenario.text.splitlines(), 1) if text.startswith("rtol"))
    assert error.line == line
    assert error.column is not None and error.column >= 1
    assert error.file.endswith("tsiolkovsky-free.toml")


def test_an_override_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError):
        varmass.example("tsiolkovsky-free").run({"parameters.w": [1.0]})
