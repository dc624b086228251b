"""A policy for ``track_circle`` trained with plain NumPy: the cross-entropy
method over a linear policy ``action = clip(W obs + c)``, each generation's
candidates run side by side in one :class:`chassis.gym.DriveVectorEnv`.
Prints the untrained and trained returns; with matplotlib installed, plots
the trained robot's path against the circle and the learning curve.

    python python/examples/train_tracking.py [--generations 20] [--out train_tracking.png]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import List, Tuple

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

import chassis
from chassis.gym import DriveVectorEnv

ROOT = Path(__file__).resolve().parents[2]
Array = npt.NDArray[np.float64]


def episode(env: DriveVectorEnv, weights: Array, seed: int) -> Tuple[Array, Array]:
    """Each environment runs one episode with its own policy ``weights[i]``
    (``[actions, observations + 1]``): the returns, and environment 0's path."""
    obs, _ = env.reset(seed=seed)
    space = env.single_action_space
    assert isinstance(space, spaces.Box)
    low, high = space.low, space.high
    returns = np.zeros(env.num_envs)
    path: List[Array] = []
    while True:
        features = np.concatenate([obs, np.ones((env.num_envs, 1), dtype=np.float32)], axis=1)
        actions = np.clip(np.einsum("nao,no->na", weights, features), low, high)
        obs, reward, terminated, truncated, info = env.step(actions.astype(np.float32))
        returns += reward
        path.append(info["pose"][0].copy())
        if np.all(terminated | truncated):
            return returns, np.array(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generations", type=int, default=20)
    parser.add_argument("--population", type=int, default=48)
    parser.add_argument("--out", type=Path, default=Path("train_tracking.png"))
    args = parser.parse_args()
    model = chassis.load(ROOT / "models" / "paper_diff_drive.chassis")
    # 8 s episodes: the reference point goes most of the way round the circle.
    env = DriveVectorEnv(model, args.population, task="track_circle", control="setpoint", max_episode_steps=800)
    shape = (len(env.action_names), len(env.observation_names) + 1)
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    untrained, _ = episode(env, np.zeros((args.population, *shape)), seed=1)
    mean, std = np.zeros(shape), np.full(shape, 0.5)
    elite = args.population // 6
    curve = []
    for generation in range(args.generations):
        candidates = mean + std * rng.standard_normal((args.population, *shape))
        # The same starts for every candidate of a generation.
        returns, _ = episode(env, candidates, seed=100 + generation)
        best = candidates[np.argsort(returns)[-elite:]]
        mean, std = best.mean(axis=0), best.std(axis=0) + 0.02
        curve.append(float(np.mean(np.sort(returns)[-elite:])))
        print(f"generation {generation + 1:2d}: elite return {curve[-1]:8.2f}")
    trained, path = episode(env, np.broadcast_to(mean, (args.population, *shape)).copy(), seed=1)
    elapsed = time.perf_counter() - start
    print(f"untrained policy (zero action): return {untrained.mean():.2f} (per step {untrained.mean() / 800:.4f} m)")
    print(f"trained policy: return {trained.mean():.2f} (per step {trained.mean() / 800:.4f} m), min {trained.min():.2f}")
    print(f"trained in {elapsed:.1f} s ({(args.generations + 2) * args.population * 800} environment steps)")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot")
        return
    figure, (ax_path, ax_curve) = plt.subplots(1, 2, figsize=(10, 4.5))
    angle = np.linspace(0, 2 * np.pi, 200)
    ax_path.plot(np.sin(angle), 1 - np.cos(angle), "k--", label="unit circle")
    ax_path.plot(path[:, 0], path[:, 1], label="trained policy")
    ax_path.set_aspect("equal")
    ax_path.set_xlabel("x [m]")
    ax_path.set_ylabel("y [m]")
    ax_path.legend()
    ax_curve.plot(np.arange(1, len(curve) + 1), curve)
    ax_curve.axhline(untrained.mean(), color="gray", linestyle=":", label="untrained")
    ax_curve.set_xlabel("generation")
    ax_curve.set_ylabel("elite return")
    ax_curve.legend()
    figure.tight_layout()
    figure.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
