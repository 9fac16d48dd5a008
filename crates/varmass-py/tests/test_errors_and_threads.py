"""Errors are Python exceptions with their positions or their time and state;
the GIL is released while a run solves; Ctrl-C interrupts a long run."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

import varmass
from conftest import EXAMPLES, REPOSITORY, run_cli

OSCILLATOR = textwrap.dedent(
    """
    [scenario]
    name = "oscillator"
    kind = "ode"

    [parameters]
    k = 4.0

    [ode]
    variables = ["x", "v"]
    units = ["m", "m/s"]
    initial = [1.0, 0.0]
    rhs = ["v", "-k * x"]
    span = [0.0, SPAN]

    [integrator]
    rtol = 1e-12
    atol = 1e-12
    max_steps = STEPS
    """
)


def oscillator(span: float = 10.0, steps: int = 100000) -> str:
    return OSCILLATOR.replace("SPAN", repr(span)).replace("STEPS", str(steps))


def test_a_syntax_error_carries_file_line_and_column():
    text = oscillator().replace("k = 4.0", "k = 4.0.0")
    with pytest.raises(varmass.ScenarioError) as caught:
        varmass.loads(text, "broken.toml")
    error = caught.value
    assert error.file == "broken.toml"
    assert error.line == text.splitlines().index("k = 4.0.0") + 1
    assert error.column >= 1
    assert str(error).startswith(f"broken.toml:{error.line}:{error.column}:")
    assert isinstance(error, ValueError)


def test_a_bad_formula_is_placed_inside_the_string():
    text = oscillator().replace('"-k * x"', '"-k * y"')
    with pytest.raises(varmass.ScenarioError) as caught:
        varmass.loads(text)
    line = text.splitlines()[caught.value.line - 1]
    assert line.startswith("rhs")
    assert line[caught.value.column - 1 :].startswith("y")


def test_a_missing_file_is_a_scenario_error_without_position(tmp_path):
    with pytest.raises(varmass.ScenarioError) as caught:
        varmass.load(tmp_path / "nothing.toml")
    assert caught.value.line is None
    assert "nothing.toml" in caught.value.file


def test_the_python_error_says_what_the_command_line_says(cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(oscillator().replace("k = 4.0", "k = \"four\""))
    done = run_cli(cli, "check", str(path))
    assert done.returncode == 2
    with pytest.raises(varmass.ScenarioError) as caught:
        varmass.load(path)
    assert str(caught.value).splitlines()[0] in done.stderr


def test_a_solve_that_cannot_go_on_is_a_solve_error_with_time_and_state():
    scenario = varmass.loads(oscillator(span=10.0, steps=5))
    with pytest.raises(varmass.SolveError) as caught:
        scenario.run()
    error = caught.value
    assert "more than 5 steps" in error.message
    assert 0.0 < error.time < 10.0
    assert set(error.state) == {"x", "v"}
    # The state is the oscillator's at that time, x = cos 2t.
    assert math.isclose(error.state["x"], math.cos(2.0 * error.time), rel_tol=1e-6, abs_tol=1e-9)
    assert isinstance(error, RuntimeError)


def test_tolerances_below_what_f64_can_honour_are_a_value_error_naming_them():
    scenario = varmass.example("ode-oscillator")
    with pytest.raises(ValueError, match=r"rtol: .*out of range.*2\.2e-15"):
        scenario.run(rtol=1e-16)
    with pytest.raises(ValueError, match=r"atol: must be positive"):
        scenario.run(atol=0.0)
    with pytest.raises(ValueError, match=r"rtol"):
        scenario.monte_carlo(4, rtol=1e-300)
    assert scenario.run(rtol=1e-14, atol=1e-14).stop == "end_time"


def test_an_unknown_example_is_a_key_error_listing_the_examples():
    with pytest.raises(KeyError, match="tsiolkovsky-vertical"):
        varmass.example("no-such-example")


def test_other_python_threads_run_while_a_run_solves():
    # About 0.2-1 s of solving (2e5 steps of the oscillator); a thread that
    # counts while it solves gets the GIL only if the run released it.
    scenario = varmass.loads(oscillator(span=20000.0, steps=10_000_000))
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        started = time.perf_counter()
        scenario.run(trajectory=False)
        finished = time.perf_counter()
    finally:
        stop.set()
        counter.join()
    during = [t for t in ticks if started < t < finished]
    assert finished - started > 0.05
    assert len(during) >= 10


def test_ctrl_c_interrupts_a_long_run():
    # A run of minutes; SIGINT after it starts must end it with
    # KeyboardInterrupt within a second or so. The child installs Python's
    # own SIGINT handler, as an interactive session has it: a child started
    # from a background job of a non-interactive shell inherits SIGINT
    # ignored, and Python then leaves it ignored (no KeyboardInterrupt).
    program = textwrap.dedent(
        f"""
        import signal, sys, time, varmass
        signal.signal(signal.SIGINT, signal.default_int_handler)
        sys.path.insert(0, {str(REPOSITORY / 'crates' / 'varmass-py' / 'tests')!r})
        from test_errors_and_threads import oscillator
        scenario = varmass.loads(oscillator(span=1e9, steps=2_000_000_000))
        print("started", flush=True)
        try:
            scenario.run(trajectory=False)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        sys.exit(3)
        """
    )
    child = subprocess.Popen(
        [sys.executable, "-c", program], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert child.stdout.readline().strip() == "started"
        time.sleep(0.3)
        sent = time.perf_counter()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=30)
        waited = time.perf_counter() - sent
    finally:
        # A child that did not stop is not left solving.
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 0, err
    assert out.strip() == "interrupted"
    assert waited < 5.0


def test_a_motor_file_reads_as_the_command_line_reads_it(cli):
    path = REPOSITORY / "data" / "motors" / "Cesaroni_M1670.eng"
    motor = varmass.motor(path)
    done = run_cli(cli, "motor", str(path), "--json")
    assert done.returncode == 0, done.stderr
    import json

    assert motor.summary == json.loads(done.stdout)
    assert motor.impulse_class == "M"
    # The curve's impulse: the trapezoids of its points (linear thrust).
    impulse = float(((motor.thrust_n[1:] + motor.thrust_n[:-1]) / 2 * (motor.time_s[1:] - motor.time_s[:-1])).sum())
    assert math.isclose(impulse, motor.total_impulse_n_s, rel_tol=1e-12)


def test_a_bad_motor_file_is_a_scenario_error_at_its_line(tmp_path):
    path = tmp_path / "bad.eng"
    path.write_text("M1670 75 757 0 3.101 5.231 CTI\n0.1 x\n")
    with pytest.raises(varmass.ScenarioError) as caught:
        varmass.motor(path)
    assert caught.value.line == 2
