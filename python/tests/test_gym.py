"""`chassis.gym`: the Gymnasium environments over the runtime."""

from __future__ import annotations

import math

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import chassis  # noqa: E402
from chassis.gym import DriveEnv, DriveVectorEnv  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

from conftest import MODELS  # noqa: E402


@pytest.fixture(scope="module")
def paper() -> chassis.Model:
    return chassis.load(MODELS / "paper_diff_drive.chassis")


@pytest.mark.parametrize("task", ["track_circle", "goto"])
@pytest.mark.parametrize("control", ["setpoint", "forces"])
def test_check_env_passes(paper, task, control) -> None:
    env = DriveEnv(paper, task=task, control=control, max_episode_steps=20)
    check_env(env, skip_render_check=True)
    assert env.action_names == (["v", "omega"] if control == "setpoint" else ["right", "left"])
    assert env.observation_names == ["dx", "dy", "cos_dphi", "sin_dphi", "v", "omega", "v_right", "v_left"]
    assert env.action_space.dtype == np.float32
    # The bounds: the model's force limit (1 N), or twice the task's speed
    # (0.5 m/s) and turn rate (0.5 rad/s).
    assert np.array_equal(env.action_space.high, [1.0, 1.0])


@pytest.mark.parametrize("task, control", [("track_circle", "setpoint"), ("goto", "forces")])
def test_vector_env_is_num_envs_single_envs(paper, task, control) -> None:
    n, seed, steps = 3, 11, 12
    vector = DriveVectorEnv(paper, n, task=task, control=control, max_episode_steps=4)
    assert vector.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    singles = [DriveEnv(paper, task=task, control=control, max_episode_steps=4) for _ in range(n)]
    obs, _ = vector.reset(seed=seed)
    expected = [env.reset(seed=seed + i)[0] for i, env in enumerate(singles)]
    assert np.array_equal(obs, np.stack(expected))
    rng = np.random.default_rng(5)
    done = [False] * n
    ended = 0
    for _ in range(steps):
        actions = rng.uniform(-1, 1, size=(n, 2)).astype(np.float32)
        obs, reward, terminated, truncated, _ = vector.step(actions)
        for i, env in enumerate(singles):
            if done[i]:
                # NEXT_STEP: this step resets the environment.
                o, r, te, tr = env.reset()[0], 0.0, False, False
            else:
                o, r, te, tr, _ = env.step(actions[i])
            assert np.array_equal(obs[i], o), i
            assert (reward[i], terminated[i], truncated[i]) == (r, te, tr), i
            done[i] = te or tr
            ended += done[i]
    # Every environment ended an episode (max_episode_steps = 4) and was reset.
    assert ended >= n


def test_track_circle_reward_is_the_distance_from_the_reference(paper) -> None:
    env = DriveEnv(paper, task="track_circle", max_episode_steps=1000)
    _, info = env.reset(seed=3)
    x0, y0, phi0, v, omega = info["target"]
    assert (v, omega) == (0.5, 0.5)
    # The unit circle through the reference's start, tangent to its heading.
    cx, cy = x0 - math.sin(phi0), y0 + math.cos(phi0)
    rewards = []
    for _ in range(1000):
        _, reward, terminated, truncated, info = env.step(np.array([0.5, 0.5], dtype=np.float32))
        a = phi0 + omega * info["t"]
        ref = (cx + math.sin(a), cy - math.cos(a))
        x, y, _ = info["pose"]
        assert reward == pytest.approx(-math.hypot(x - ref[0], y - ref[1]), abs=1e-12)
        assert not terminated
        rewards.append(reward)
    assert truncated and info["t"] == pytest.approx(10.0)
    # The PI loop (Fig. 4) holds the setpoint, so the robot runs a unit
    # circle too: the distance stays within the start's offset and the lag.
    assert min(rewards) > -0.5 and np.mean(rewards[-100:]) > -0.3


def test_a_task_object_gives_the_reward(paper) -> None:
    class Ahead:
        def reset(self, rng: np.random.Generator) -> list:
            return [1.0, 0.0, 0.0]

        def reward(self, obs: np.ndarray, target: np.ndarray) -> tuple:
            return -abs(float(obs[0])), bool(obs[0] > -0.9)

    env = DriveEnv(paper, task=Ahead(), control="forces")
    obs, _ = env.reset(seed=0)
    assert obs[0] == -1.0 and obs[1] == 0.0
    terminated = False
    for _ in range(300):
        obs, reward, terminated, _, info = env.step(np.array([0.5, 0.5], dtype=np.float32))
        assert reward == -abs(float(obs[0]))
        assert obs[0] == pytest.approx(info["pose"][0] - 1.0, abs=1e-6)
        if terminated:
            break
    # 0.5 N a wheel against 0.245 N of Coulomb friction moves it forward.
    assert terminated and info["pose"][0] > 0.1


def test_bad_arguments_name_themselves(paper) -> None:
    with pytest.raises(chassis.InputError, match="`circle` is not a task") as caught:
        DriveEnv(paper, task="circle")
    assert caught.value.argument == "task"
    with pytest.raises(chassis.InputError, match="`torque` is not a control") as caught:
        DriveEnv(paper, control="torque")
    assert caught.value.argument == "control"
    env = DriveVectorEnv(paper, 2)
    env.reset(seed=0)
    with pytest.raises(chassis.InputError, match=r"expected shape \(2, 2\)"):
        env.step(np.zeros((2, 3), dtype=np.float32))
