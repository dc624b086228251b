"""`Model.rollout`: many runs in parallel, each equal to `Model.simulate`."""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

import chassis

from conftest import MODELS


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def test_64_open_loop_runs_equal_simulate_run_by_run() -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    n = 64
    rng = np.random.default_rng(26)
    knot_t = np.array([0.0, 0.5, 1.0, 1.5])
    f_right = rng.uniform(0.0, 0.5, (n, 4))
    f_left = rng.uniform(0.0, 0.5, (n, 4))
    mu_k = np.linspace(0.03, 0.07, n)
    v0 = rng.uniform(0.0, 0.2, n)
    batch = model.rollout(
        n=n,
        duration=2.0,
        dt=0.01,
        values={"friction.mu_k": mu_k, "friction.mu_s": 0.08, "body.mass": 0.6},
        initial={"v": v0},
        forces={"right": (knot_t, f_right), "left": (knot_t, f_left)},
    )
    assert batch.status == ["ok"] * n
    assert len(batch) == n and batch["x"].shape == (n, 201)
    for i in range(n):
        run = model.simulate(
            duration=2.0,
            dt=0.01,
            values={"friction.mu_k": mu_k[i], "friction.mu_s": 0.08, "body.mass": 0.6},
            initial={"v": v0[i]},
            forces={"right": (knot_t, f_right[i]), "left": (knot_t, f_left[i])},
        )
        assert batch.columns == run.columns
        for name in run.columns:
            assert np.array_equal(bits(batch[name][i]), bits(run[name])), f"run {i}, column {name}"


def test_64_closed_loop_runs_equal_simulate_and_threads_do_not_change_bits() -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    n = 64
    v = np.linspace(0.1, 0.6, n)
    kwargs = dict(n=n, duration=1.0, dt=0.01, setpoint={"v": v, "omega": 0.5}, integrator="rk4", step=1e-3)
    one = model.rollout(threads=1, **kwargs)
    two = model.rollout(threads=2, **kwargs)
    for name in one.columns:
        assert np.array_equal(bits(one[name]), bits(two[name])), name
    for i in range(n):
        run = model.simulate(duration=1.0, dt=0.01, setpoint={"v": v[i], "omega": 0.5}, integrator="rk4", step=1e-3)
        for name in run.columns:
            assert np.array_equal(bits(one[name][i]), bits(run[name])), f"run {i}, column {name}"


def test_contract_example_of_a_rollout() -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    n = 1000
    knot_t = np.array([0.0, 2.0, 4.0])
    # Equal forces on both wheels: the robot drives straight along x.
    f_right = np.tile([0.3, 0.4, 0.3], (n, 1))
    f_left = f_right.copy()
    batch = model.rollout(
        n=n,
        duration=5.0,
        dt=0.01,
        values={"friction.mu_k": np.linspace(0.03, 0.07, n)},
        initial={"v": np.zeros(n)},
        forces={"right": (knot_t, f_right), "left": (knot_t, f_left)},
    )
    assert batch["x"].shape == (n, 501) and batch["x"].dtype == np.float64
    # The model's mu_s is 0.05: a run with more kinetic friction than that is
    # refused with its reason, the others run.
    mu_k = np.linspace(0.03, 0.07, n)
    ok = mu_k <= 0.05
    assert [s == "ok" for s in batch.status] == list(ok)
    assert all("static friction must be at least kinetic friction" in s for s, k in zip(batch.status, ok) if not k)
    assert np.isnan(batch["x"][~ok]).all()
    # More kinetic friction, the same forces: the robot gets less far.
    assert np.all(np.diff(batch["x"][ok, -1]) < 0)


def test_a_run_that_fails_keeps_its_status_and_the_others_run() -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    # A setpoint the force limit cannot hold against friction in one run.
    batch = model.rollout(n=3, duration=0.5, dt=0.01, setpoint={"v": [0.5, 0.5, 0.5]}, values={"friction.mu_k": [0.05, 5.0, 0.05], "friction.mu_s": 10.0})
    assert batch.status[0] == "ok" and batch.status[2] == "ok"
    assert "cannot be held" in batch.status[1]
    assert np.isnan(batch["x"][1]).all() and not np.isnan(batch["x"][0]).any()


def test_keyboard_interrupt_stops_a_long_rollout_within_a_second() -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    sent = []

    def interrupt() -> None:
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            # About a minute and a half of runs on one thread.
            model.rollout(n=50_000, duration=10.0, dt=0.01, setpoint={"v": 0.5, "omega": 0.5}, threads=1)
        stopped = time.perf_counter()
    finally:
        timer.cancel()
    assert sent and stopped - sent[0] < 1.0, stopped - sent[0]
