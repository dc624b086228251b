"""Gymnasium environments of a chassis model (python.md, needs ``gymnasium``).

:class:`DriveEnv` is one robot, :class:`DriveVectorEnv` ``num_envs`` of them
stepped together in Rust in one call. Each step holds the action for ``dt``
seconds of the runtime's dynamics (RK4 in steps of ``step``, friction with
stick/slip): a setpoint of the model's internal PI loop (``control =
"setpoint"``) or each actuated wheel's traction force (``"forces"``).

The observation is the robot's position relative to the task's target, in
the target's frame (``dx``, ``dy``), the cosine and sine of its heading
relative to the target's, its mobility velocities and its wheels' rim
speeds (``env.observation_names``). A target is ``[x, y, phi, v, omega]``: a
pose that moves from the start of the episode at forward speed ``v`` and
turn rate ``omega`` (a goal when both are 0).

Tasks: ``"track_circle"`` (:class:`TrackCircle`) and ``"goto"``
(:class:`Goto`), or any object with ``reset(rng) -> target`` and
``reward(obs, target) -> (reward, terminated)``.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, List, Mapping, Optional, Protocol, Tuple, Union

import gymnasium
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import Model, Number, _input_error, _named, _native

__all__ = ["DriveEnv", "DriveVectorEnv", "Goto", "Task", "TrackCircle"]

Obs = npt.NDArray[np.float32]


class Task(Protocol):
    """What an environment asks of a task."""

    def reset(self, rng: np.random.Generator) -> npt.ArrayLike:
        """A new episode's target ``[x, y, phi, v, omega]`` (or a still goal
        ``[x, y, phi]``)."""
        ...

    def reward(self, obs: Obs, target: npt.NDArray[np.float64]) -> Tuple[float, bool]:
        """The reward of a step that ends at ``obs``, and whether the
        episode ends there."""
        ...


class TrackCircle:
    """The paper's closed-loop experiment: follow the circle of ``radius``
    at ``speed``, counter-clockwise, from the robot's start. The reference
    point starts within ``offset`` of the robot (heading within ``offset``
    rad); the reward is minus its distance from the robot."""

    name = "track_circle"

    def __init__(self, speed: float = 0.5, radius: float = 1.0, offset: float = 0.1) -> None:
        self.speed = speed
        self.radius = radius
        self.offset = offset

    def reset(self, rng: np.random.Generator) -> npt.NDArray[np.float64]:
        start = rng.uniform(-self.offset, self.offset, size=3)
        return np.array([start[0], start[1], start[2], self.speed, self.speed / self.radius])

    def reward(self, obs: Obs, target: npt.NDArray[np.float64]) -> Tuple[float, bool]:
        return _native.Envs.task_reward(self.name, [float(v) for v in obs])


class Goto:
    """Reach a goal pose drawn within ``extent`` m of the start, any heading:
    the reward is minus the distance plus 0.1 m per radian of heading error,
    and the episode ends within 5 cm and 0.2 rad of the goal."""

    name = "goto"

    def __init__(self, extent: float = 1.0, speed: float = 0.5, radius: float = 1.0) -> None:
        self.extent = extent
        #: The speed and turn radius the setpoint's bounds are made from.
        self.speed = speed
        self.radius = radius

    def reset(self, rng: np.random.Generator) -> npt.NDArray[np.float64]:
        x, y = rng.uniform(-self.extent, self.extent, size=2)
        return np.array([x, y, rng.uniform(-np.pi, np.pi), 0.0, 0.0])

    def reward(self, obs: Obs, target: npt.NDArray[np.float64]) -> Tuple[float, bool]:
        return _native.Envs.task_reward(self.name, [float(v) for v in obs])


#: The built-in tasks by name.
TASKS: Dict[str, Callable[[], Task]] = {"track_circle": TrackCircle, "goto": Goto}


def _task(task: Union[str, Task]) -> Tuple[Task, Optional[str]]:
    """The task object and, for a built-in one, the name the native side
    computes its reward by."""
    if isinstance(task, str):
        if task not in TASKS:
            raise _input_error("task", f"`{task}` is not a task; expected one of {sorted(TASKS)} or a task object")
        made: Task = TASKS[task]()
        return made, task
    if not (callable(getattr(task, "reset", None)) and callable(getattr(task, "reward", None))):
        raise _input_error("task", f"a task object needs reset(rng) and reward(obs, target), not {task!r}")
    builtin = type(task) in (TrackCircle, Goto)
    return task, getattr(task, "name") if builtin else None


def _target(given: npt.ArrayLike) -> npt.NDArray[np.float64]:
    target = np.asarray(given, dtype=np.float64).ravel()
    if target.shape == (3,):
        target = np.concatenate([target, [0.0, 0.0]])
    if target.shape != (5,) or not np.all(np.isfinite(target)):
        raise _input_error("task", f"reset(rng) must give [x, y, phi] or [x, y, phi, v, omega], not {given!r}")
    return target


class _Setup:
    """What both environments build from their arguments: the native runs,
    the task and the spaces of one environment."""

    def __init__(
        self,
        model: Model,
        num_envs: int,
        task: Union[str, Task],
        control: str,
        dt: float,
        step: float,
        max_episode_steps: int,
        friction: bool,
        at: Optional[Mapping[str, Number]],
        action_high: Optional[npt.ArrayLike],
    ) -> None:
        if not isinstance(model, Model):
            raise _input_error("model", f"expected a chassis.Model, not {model!r}")
        if isinstance(max_episode_steps, bool) or not isinstance(max_episode_steps, int) or max_episode_steps < 1:
            raise _input_error("max_episode_steps", f"must be an integer >= 1, not {max_episode_steps!r}")
        self.task, builtin = _task(task)
        self.builtin = builtin is not None
        self.native = _native.Envs(
            model._native,
            num_envs=num_envs,
            control=str(control),
            task=builtin,
            dt=float(dt),
            step=float(step),
            friction=bool(friction),
            values=_named("at", at),
        )
        self.max_episode_steps = max_episode_steps
        inputs = self.native.inputs
        if action_high is not None:
            high = np.broadcast_to(np.asarray(action_high, dtype=np.float64), (len(inputs),))
        elif control == "forces":
            if self.native.force_limit is None:
                raise _input_error("action_high", "the model has no force limit (no `controller` block); give action_high")
            high = np.full(len(inputs), self.native.force_limit)
        else:
            speed = float(getattr(self.task, "speed", 0.5))
            radius = float(getattr(self.task, "radius", 1.0))
            # Twice the task's speed, and twice its turn rate for a turn rate.
            high = np.array([2 * speed / radius if name == "omega" else 2 * speed for name in inputs])
        self.action_space = spaces.Box(-high.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        width = len(self.native.observations)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(width,), dtype=np.float32)

    def rewards(
        self, obs: Obs, targets: npt.NDArray[np.float64], reward: npt.NDArray[np.float64], terminated: npt.NDArray[np.bool_], stepped: npt.NDArray[np.bool_]
    ) -> None:
        """A Python task's rewards and terminations, in place, for the
        environments that stepped (a built-in task's come from Rust)."""
        if self.builtin:
            return
        for i in np.flatnonzero(stepped):
            r, done = self.task.reward(obs[i], targets[i])
            reward[i], terminated[i] = float(r), bool(done)


class DriveEnv(gymnasium.Env[Obs, Obs]):
    """One robot of ``model`` on ``task`` (a name or a task object), driven
    by ``control`` (``"setpoint"`` or ``"forces"``) for ``dt`` s a step, in
    RK4 steps of ``step`` s; episodes are truncated after
    ``max_episode_steps``. ``at`` replaces model values, ``friction=False``
    drops the friction block, ``action_high`` overrides the action bounds
    (default: the force limit, or twice the task's speeds)."""

    metadata: Dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        model: Model,
        task: Union[str, Task] = "track_circle",
        control: str = "setpoint",
        dt: float = 0.01,
        *,
        step: float = 1e-3,
        max_episode_steps: int = 1000,
        friction: bool = True,
        at: Optional[Mapping[str, Number]] = None,
        action_high: Optional[npt.ArrayLike] = None,
    ) -> None:
        self._setup = _Setup(model, 1, task, control, dt, step, max_episode_steps, friction, at, action_high)
        self.task = self._setup.task
        self.action_space = self._setup.action_space
        self.observation_space = self._setup.observation_space
        #: The names of the action's and the observation's entries.
        self.action_names: List[str] = self._setup.native.inputs
        self.observation_names: List[str] = self._setup.native.observations
        self._target = np.zeros(5)
        self._steps = 0
        self._never = np.zeros(1, dtype=np.bool_)
        self._always = np.ones(1, dtype=np.bool_)

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None) -> Tuple[Obs, Dict[str, Any]]:
        super().reset(seed=seed)
        self._target = _target(self.task.reset(self.np_random))
        self._setup.native.reset([0], self._target[None, :])
        self._steps = 0
        return self._setup.native.observe()[0], {"t": 0.0, "pose": np.zeros(3), "target": self._target.copy()}

    def step(self, action: Obs) -> Tuple[Obs, float, bool, bool, Dict[str, Any]]:
        actions = np.asarray(action, dtype=np.float64).reshape(1, -1)
        obs, reward, terminated, t, pose = self._setup.native.step(actions, self._never)
        if not self._setup.builtin:
            self._setup.rewards(obs, self._target[None, :], reward, terminated, self._always)
        self._steps += 1
        truncated = self._steps >= self._setup.max_episode_steps
        info = {"t": float(t[0]), "pose": pose[0], "target": self._target.copy()}
        return obs[0], float(reward[0]), bool(terminated[0]), truncated, info


class DriveVectorEnv(VectorEnv[Obs, Obs, npt.NDArray[Any]]):
    """``num_envs`` robots of ``model``, as :class:`DriveEnv` takes them,
    stepped together in Rust. Autoreset is ``NEXT_STEP``: the step after an
    episode ends resets that environment (its action ignored, reward 0).
    ``reset(seed=s)`` seeds environment ``i`` with ``s + i``, so it runs as
    a :class:`DriveEnv` reset with seed ``s + i``."""

    metadata: Dict[str, Any] = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        model: Model,
        num_envs: int,
        task: Union[str, Task] = "track_circle",
        control: str = "setpoint",
        dt: float = 0.01,
        *,
        step: float = 1e-3,
        max_episode_steps: int = 1000,
        friction: bool = True,
        at: Optional[Mapping[str, Number]] = None,
        action_high: Optional[npt.ArrayLike] = None,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise _input_error("num_envs", f"must be an integer >= 1, not {num_envs!r}")
        self._setup = _Setup(model, num_envs, task, control, dt, step, max_episode_steps, friction, at, action_high)
        self.num_envs = num_envs
        self.task = self._setup.task
        self.single_action_space = self._setup.action_space
        self.single_observation_space = self._setup.observation_space
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_names: List[str] = self._setup.native.inputs
        self.observation_names: List[str] = self._setup.native.observations
        self._rngs = [seeding.np_random()[0] for _ in range(num_envs)]
        self._targets = np.zeros((num_envs, 5))
        self._steps = np.zeros(num_envs, dtype=np.int64)
        self._autoreset = np.zeros(num_envs, dtype=np.bool_)

    def _start(self, indices: npt.NDArray[np.intp]) -> None:
        targets = np.stack([_target(self.task.reset(self._rngs[i])) for i in indices])
        self._setup.native.reset([int(i) for i in indices], targets)
        self._targets[indices] = targets
        self._steps[indices] = 0

    def reset(
        self, *, seed: Optional[Union[int, List[Optional[int]]]] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Obs, Dict[str, Any]]:
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, int) else list(seed)
            if len(seeds) != self.num_envs:
                raise _input_error("seed", f"expected one seed per environment ({self.num_envs}), not {len(seeds)}")
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
        self._start(np.arange(self.num_envs))
        self._autoreset[:] = False
        return self._setup.native.observe(), {"target": self._targets.copy()}

    def step(self, actions: Obs) -> Tuple[Obs, npt.NDArray[Any], npt.NDArray[Any], npt.NDArray[Any], Dict[str, Any]]:
        resetting = self._autoreset.copy()
        if resetting.any():
            self._start(np.flatnonzero(resetting))
        batch = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        obs, reward, terminated, t, pose = self._setup.native.step(batch, resetting)
        self._setup.rewards(obs, self._targets, reward, terminated, ~resetting)
        self._steps += ~resetting
        truncated = (self._steps >= self._setup.max_episode_steps) & ~resetting
        self._autoreset = terminated | truncated
        return obs, reward, terminated, truncated, {"t": t, "pose": pose, "target": self._targets.copy()}
