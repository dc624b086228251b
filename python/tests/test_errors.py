"""Bad arguments and bad model text raise the contract's exceptions,
naming the argument or the position; never a crash."""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

import chassis

from conftest import MODELS


@pytest.fixture(scope="module")
def model() -> chassis.Model:
    return chassis.load(MODELS / "paper_diff_drive.chassis")


def test_a_syntax_error_has_its_line_and_column() -> None:
    source = (MODELS / "paper_diff_drive.chassis").read_text()
    lines = source.splitlines()
    assert lines[6].startswith("        r = 0.02,")
    # line 7 loses r's value: the comma stands where it should, after 8
    # spaces and `r = `, in column 13
    lines[6] = lines[6].replace("r = 0.02,", "r = ,")
    with pytest.raises(chassis.ModelError) as caught:
        chassis.parse("\n".join(lines), "broken.chassis")
    error = caught.value
    assert (error.line, error.column) == (7, 13)
    assert error.message.startswith("expected an expression")
    assert str(error) == f"broken.chassis:7:13: error: {error.message}"


def test_a_model_file_that_is_missing_names_its_path() -> None:
    with pytest.raises(OSError, match="no_such.chassis"):
        chassis.load(MODELS / "no_such.chassis")


def test_an_unknown_wheel_names_the_argument_and_the_wheel(model: chassis.Model) -> None:
    with pytest.raises(chassis.InputError) as caught:
        model.simulate(duration=1.0, forces={"front": 1.0})
    assert caught.value.argument == "forces"
    assert caught.value.message.startswith("`front` is not a")
    assert caught.value.message.endswith("expected one of `right`, `left`")
    with pytest.raises(chassis.InputError) as caught:
        model.rollout(n=2, duration=1.0, forces={"front": 1.0})
    assert caught.value.argument == "forces" and "`front`" in str(caught.value)


def test_a_knot_array_of_the_wrong_shape_names_the_wheel_and_the_shapes(model: chassis.Model) -> None:
    with pytest.raises(chassis.InputError) as caught:
        model.rollout(n=64, duration=1.0, forces={"right": (np.array([0.0, 1.0, 2.0]), np.zeros((64, 4)))})
    assert caught.value.argument == "forces"
    assert "`right`" in caught.value.message and "(64, 4)" in caught.value.message and "(64, 3)" in caught.value.message
    with pytest.raises(chassis.InputError) as caught:
        model.simulate(forces={"left": ([0.0, 1.0], [0.1, 0.2, 0.3])})
    assert caught.value.argument == "forces" and "`left`" in caught.value.message


def test_a_negative_duration_names_the_argument(model: chassis.Model) -> None:
    with pytest.raises(chassis.InputError) as caught:
        model.simulate(duration=-1.0, setpoint={"v": 0.5})
    assert caught.value.argument == "duration"
    assert str(caught.value) == "duration: the duration must be a number of seconds >= 0, not -1"
    with pytest.raises(chassis.InputError, match="^duration: "):
        model.rollout(n=4, duration=-1.0)


def test_other_bad_arguments_name_themselves(model: chassis.Model) -> None:
    cases = [
        (dict(at={"nope": 1.0}), "values", "`nope` is not a value of `PaperDiffDrive`"),
        (dict(setpoint={"v": 0.5}, forces={"right": 0.1}), "forces", "exclude each other"),
        (dict(setpoint={"w": 0.5}), "setpoint", "`w` is not a mobility velocity"),
        (dict(initial={"q": 0.5}), "initial", "`q`"),
        (dict(steer={"right": 0.1}), "steer", "`right` is not a steered wheel"),
        (dict(dt=0.0), "dt", "the sample interval must be"),
        (dict(integrator="euler"), "integrator", "`euler` is not an integrator"),
        (dict(forces={"right": ([1.0, 0.5], [0.1, 0.2])}), "forces", "knot times must increase"),
        (dict(duration="long"), "duration", "must be a number"),
    ]
    for kwargs, argument, text in cases:
        with pytest.raises(chassis.InputError) as caught:
            model.simulate(**kwargs)
        assert caught.value.argument == argument, kwargs
        assert text in caught.value.message, (kwargs, caught.value.message)
    with pytest.raises(chassis.InputError) as caught:
        model.rollout(n=3, values={"friction.mu_k": np.zeros(4)})
    assert caught.value.argument == "values" and "4 entries" in caught.value.message


def test_keyboard_interrupt_stops_a_long_rollout_within_a_second(model: chassis.Model) -> None:
    def interrupt() -> None:
        time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        # Many minutes of work: 100,000 runs of 10 s.
        model.rollout(n=100_000, duration=10.0, dt=0.01, setpoint={"v": 0.5, "omega": 0.5})
    assert time.monotonic() - start < 0.5 + 1.0


def test_a_run_that_cannot_start_raises_simulation_error(model: chassis.Model) -> None:
    with pytest.raises(chassis.SimulationError, match="must be finite"):
        model.simulate(duration=1.0, forces={"right": ([0.0, 1.0], [0.1, float("inf")])})
    # In a rollout the run fails alone, with the same text as its status.
    f = np.array([[0.3, 0.3], [0.3, float("nan")]])
    batch = model.rollout(n=2, duration=1.0, dt=0.01, forces={"right": (np.array([0.0, 1.0]), f)})
    assert batch.status[0] == "ok" and "must be finite" in batch.status[1]
