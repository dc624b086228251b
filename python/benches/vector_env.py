"""The environment benchmark (BENCHMARKS.md): ``DriveVectorEnv.step`` with
1,024 environments of the paper's robot on ``track_circle`` (setpoint
control, 10 ms a step, the runtime's RK4 at 1 ms inside, friction with
stick/slip), against the same environment written here in plain NumPy
(its own PI loop, friction and stick/slip, explicit Euler at 1 ms); and a
single ``DriveEnv.step`` (``examples/step_rust.rs`` times the Rust step it
wraps).

    python python/benches/vector_env.py [NUM_ENVS]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Callable, Tuple

import numpy as np
import numpy.typing as npt

import chassis
from chassis.gym import DriveEnv, DriveVectorEnv

ROOT = Path(__file__).resolve().parents[2]
Array = npt.NDArray[np.float64]


class NumpyDrive:
    """The paper's robot on ``track_circle`` for ``n`` environments at once:
    eq. (21) and (24) with the body PI loop of Fig. 4 (anti-windup by
    stopping the integrals while saturated), the friction law of eq. 25-29
    per wheel (a wheel at rest sticks while the force on it is within
    static friction; a rim speed crossing 0 stops there), explicit Euler."""

    def __init__(self, model: chassis.Model, n: int, dt: float = 0.01, step: float = 1e-3) -> None:
        p = model.parameters
        self.m, self.J, self.b = p["m"], p["J"], p["b"]
        normal = p["friction.normal"]
        self.f_k, self.f_s = p["friction.mu_k"] * normal, p["friction.mu_s"] * normal
        self.mu_v, self.c_s = p["friction.mu_v"], p["friction.c_s"]
        self.kp = np.array([p["controller.kp.v"], p["controller.kp.omega"]])
        self.ki = np.array([p["controller.ki.v"], p["controller.ki.omega"]])
        self.limit = p["controller.force_limit"]
        self.n, self.dt, self.h = n, dt, step
        self.pose = np.zeros((n, 3))
        self.eta = np.zeros((n, 2))
        self.integral = np.zeros((n, 2))
        self.t = 0.0
        self.target = np.tile([0.0, 0.0, 0.0, 0.5, 0.5], (n, 1))

    def friction(self, rim: Array, force: Array) -> Array:
        moving = np.sign(rim) * (self.f_k + (self.f_s - self.f_k) * np.exp(-self.c_s * np.abs(rim))) + self.mu_v * rim
        stuck = np.clip(force, -self.f_s, self.f_s)
        return np.where(rim == 0.0, stuck, moving)

    def step(self, setpoint: Array) -> Tuple[npt.NDArray[np.float32], Array]:
        for _ in range(round(self.dt / self.h)):
            error = setpoint - self.eta
            command = self.kp * error + self.ki * self.integral
            # Body force and torque to the wheels: F_R = F/2 + tau/(2b).
            right = command[:, 0] / 2 + command[:, 1] / (2 * self.b)
            left = command[:, 0] / 2 - command[:, 1] / (2 * self.b)
            forces = np.clip(np.stack([right, left], axis=1), -self.limit, self.limit)
            saturated = np.any(np.abs(np.stack([right, left], axis=1)) > self.limit, axis=1)
            self.integral += np.where(saturated[:, None], 0.0, error * self.h)
            rim = np.stack([self.eta[:, 0] + self.b * self.eta[:, 1], self.eta[:, 0] - self.b * self.eta[:, 1]], axis=1)
            net = forces - self.friction(rim, forces)
            v_dot = net.sum(axis=1) / self.m
            omega_dot = self.b * (net[:, 0] - net[:, 1]) / self.J
            new_rim = rim + self.h * np.stack([v_dot + self.b * omega_dot, v_dot - self.b * omega_dot], axis=1)
            # A rim speed that crosses 0, or a stuck wheel the force cannot break away, stops.
            stops = (np.sign(new_rim) != np.sign(rim)) & (rim != 0.0) | (rim == 0.0) & (np.abs(forces) <= self.f_s)
            new_rim = np.where(stops, 0.0, new_rim)
            phi = self.pose[:, 2]
            self.pose += self.h * np.stack([self.eta[:, 0] * np.cos(phi), self.eta[:, 0] * np.sin(phi), self.eta[:, 1]], axis=1)
            self.eta = np.stack([(new_rim[:, 0] + new_rim[:, 1]) / 2, (new_rim[:, 0] - new_rim[:, 1]) / (2 * self.b)], axis=1)
            self.t += self.h
        return self.observe()

    def observe(self) -> Tuple[npt.NDArray[np.float32], Array]:
        x0, y0, phi0, v, omega = self.target.T
        turned = phi0 + omega * self.t
        ref = np.stack([x0 + v / omega * (np.sin(turned) - np.sin(phi0)), y0 - v / omega * (np.cos(turned) - np.cos(phi0))], axis=1)
        d = self.pose[:, :2] - ref
        c, s = np.cos(turned), np.sin(turned)
        heading = self.pose[:, 2] - turned
        rim = np.stack([self.eta[:, 0] + self.b * self.eta[:, 1], self.eta[:, 0] - self.b * self.eta[:, 1]], axis=1)
        obs = np.concatenate(
            [np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], np.cos(heading), np.sin(heading)], axis=1), self.eta, rim],
            axis=1,
        ).astype(np.float32)
        return obs, -np.hypot(d[:, 0], d[:, 1])


def median_time(step: Callable[[], object], repeats: int) -> Tuple[float, float]:
    """The median wall time of ``step`` and the median CPU time of this
    thread, which a machine shared with other work inflates less."""
    wall, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.thread_time()
        step()
        wall.append(time.perf_counter() - start)
        cpu.append(time.thread_time() - start_cpu)
    return float(np.median(wall)), float(np.median(cpu))


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1024
    model = chassis.load(ROOT / "models" / "paper_diff_drive.chassis")
    setpoint = np.tile(np.array([0.5, 0.5], dtype=np.float32), (n, 1))

    vector = DriveVectorEnv(model, n, max_episode_steps=100_000)
    vector.reset(seed=0)
    for _ in range(20):
        vector.step(setpoint)
    rust, rust_cpu = median_time(lambda: vector.step(setpoint), 50)
    print(f"DriveVectorEnv.step, {n} envs: {rust * 1e3:.2f} ms wall, {rust_cpu * 1e3:.2f} ms CPU: {n / rust_cpu:,.0f} env steps per CPU second")

    numpy_env = NumpyDrive(model, n)
    for _ in range(5):
        numpy_env.step(setpoint.astype(np.float64))
    numpy_time, numpy_cpu = median_time(lambda: numpy_env.step(setpoint.astype(np.float64)), 20)
    print(f"NumPy step, {n} envs, Euler at 1 ms: {numpy_time * 1e3:.2f} ms wall, {numpy_cpu * 1e3:.2f} ms CPU")
    print(f"DriveVectorEnv / NumPy speed: {numpy_time / rust:.2f}x wall, {numpy_cpu / rust_cpu:.2f}x CPU")

    single = DriveEnv(model, max_episode_steps=10_000_000)
    single.reset(seed=0)
    action = setpoint[0]
    for _ in range(200):
        single.step(action)
    one, one_cpu = median_time(lambda: single.step(action), 5000)
    print(f"DriveEnv.step: {one * 1e6:.2f} us wall, {one_cpu * 1e6:.2f} us CPU")


if __name__ == "__main__":
    main()
