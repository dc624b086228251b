"""`Model.simulate` against `chassis simulate`: the same run, the same bits."""

from __future__ import annotations

import numpy as np
import pytest

import chassis

from conftest import MODELS

# The car's front wheels straight ahead: beta = pi/2 - alpha with alpha = -pi/6.
CAR_STRAIGHT = 2.0943951023931953


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def assert_same_run(run: chassis.Run, cli: tuple) -> None:
    header, columns = cli
    assert run.columns == header
    for name in header:
        assert run[name].dtype == np.float64
        assert run[name].shape == columns[name].shape, name
        assert np.array_equal(bits(run[name]), bits(columns[name])), f"column {name} differs"


def test_paper_closed_loop_equals_the_cli(cli_csv) -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    run = model.simulate(duration=4.0, dt=1e-3, setpoint={"v": 0.5, "omega": 0.5})
    assert len(run) == 4001
    assert_same_run(run, cli_csv("paper_diff_drive.chassis", "--duration", "4", "--dt", "1e-3", "--setpoint", "v=0.5,omega=0.5"))
    # The PI loop of Fig. 4 holds the setpoint at the end.
    assert abs(run["v"][-1] - 0.5) < 1e-3 and abs(run["omega"][-1] - 0.5) < 1e-2


def test_car_with_steering_equals_the_cli(cli_csv) -> None:
    model = chassis.load(MODELS / "car.chassis")
    run = model.simulate(
        duration=3.0,
        dt=0.01,
        setpoint={"v": 0.5},
        initial={"beta_front_right": CAR_STRAIGHT},
        steer={"front_right": ([0.0, 1.0], [CAR_STRAIGHT, 2.3])},
        integrator="rk4",
        step=1e-3,
    )
    cli = cli_csv(
        "car.chassis",
        "--duration", "3", "--dt", "0.01", "--setpoint", "v=0.5",
        "--initial", f"beta_front_right={CAR_STRAIGHT}",
        "--steer", f"front_right=0:{CAR_STRAIGHT},1:2.3",
        "--integrator", "rk4", "--step", "1e-3",
    )
    assert_same_run(run, cli)
    assert run["beta_front_right"][-1] == pytest.approx(2.3, abs=1e-12)


def test_car_steered_from_straight_ahead_equals_the_cli(cli_csv) -> None:
    # `delta` counts from straight ahead: the same manoeuvre as `steer` above.
    model = chassis.load(MODELS / "car.chassis")
    run = model.simulate(
        duration=3.0,
        dt=0.01,
        setpoint={"v": 0.5},
        delta={"front_right": ([0.0, 1.0], [0.0, 0.2])},
        integrator="rk4",
        step=1e-3,
    )
    cli = cli_csv(
        "car.chassis",
        "--duration", "3", "--dt", "0.01", "--setpoint", "v=0.5",
        "--delta", "front_right=0:0,1:0.2",
        "--integrator", "rk4", "--step", "1e-3",
    )
    assert_same_run(run, cli)
    assert run["delta_front_right"][-1] == pytest.approx(0.2, abs=1e-12)
    assert run["beta_front_right"][-1] == pytest.approx(CAR_STRAIGHT + 0.2, abs=1e-12)


def test_open_loop_forces_equal_the_cli(cli_csv) -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    run = model.simulate(
        duration=2.0,
        dt=0.01,
        forces={"right": ([0.0, 1.0], [0.1, 0.3]), "left": 0.2},
        at={"friction.mu_k": 0.04},
    )
    cli = cli_csv(
        "paper_diff_drive.chassis",
        "--duration", "2", "--dt", "0.01",
        "--force", "right=0:0.1,1:0.3", "--force", "left=0:0.2",
        "--at", "friction.mu_k=0.04",
    )
    assert_same_run(run, cli)
    # Open loop: no command columns, and the forces are the knots'.
    assert not any(c.startswith("u_") for c in run.columns)
    assert run["F_left"][0] == 0.2 and run["F_right"][50] == pytest.approx(0.2)


def test_setpoint_knots_and_kinematic_equal_the_cli(cli_csv) -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    run = model.simulate(duration=2.0, dt=0.01, setpoint=([0.0, 1.0], {"v": [0.3, 0.5], "omega": [0.0, 0.5]}))
    cli = cli_csv(
        "paper_diff_drive.chassis", "--duration", "2", "--dt", "0.01",
        "--setpoint", "0:v=0.3,omega=0", "--setpoint", "1:v=0.5,omega=0.5",
    )
    assert_same_run(run, cli)
    run = model.simulate(duration=2.0, dt=0.01, setpoint={"v": 0.5, "omega": 0.2}, kinematic=True)
    cli = cli_csv(
        "paper_diff_drive.chassis", "--duration", "2", "--dt", "0.01", "--kinematic", "--setpoint", "v=0.5,omega=0.2",
    )
    assert_same_run(run, cli)
    # The ideal kinematic model turns at exactly omega: phi = omega t.
    assert run["phi"][-1] == pytest.approx(0.4, rel=1e-12)


def test_contract_example_of_a_model_and_a_run() -> None:
    model = chassis.load(str(MODELS / "paper_diff_drive.chassis"))
    assert model.name == "PaperDiffDrive"
    assert model.wheels == ["right", "left"]
    source = (MODELS / "paper_diff_drive.chassis").read_text()
    assert chassis.parse(source).parameters == model.parameters
    parameters = model.parameters
    assert parameters["r"] == 0.02 and parameters["b"] == 0.05
    # every value --at can name, block values with them
    assert {"friction.mu_k", "body.mass", "controller.force_limit"} <= set(parameters)
    run = model.simulate(duration=10.0, dt=1e-3, setpoint={"v": 0.5, "omega": 0.5})
    assert run.columns[:6] == ["t", "x", "y", "phi", "v", "omega"]
    assert run["x"].dtype == np.float64 and run["x"].shape == (10001,)
    assert run["t"][-1] == 10.0
    pandas = pytest.importorskip("pandas")
    frame = run.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == run.columns and len(frame) == 10001
    assert np.array_equal(frame["y"].to_numpy(), run["y"])


def test_a_value_set_through_at_changes_the_run() -> None:
    # 0.4 N per wheel is above static friction, mu_s m g = 0.05 * 0.5 * 9.81 = 0.245 N
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    slow = model.simulate(duration=1.0, dt=0.01, forces={"right": 0.4, "left": 0.4}, at={"friction.mu_k": 0.05})
    fast = model.simulate(duration=1.0, dt=0.01, forces={"right": 0.4, "left": 0.4}, values={"friction.mu_k": 0.03})
    assert fast["v"][-1] > slow["v"][-1]
