"""Stubs of the native module `chassis._native` (python/src)."""

from os import PathLike
from typing import Dict, List, Optional, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = ["Envs", "InputError", "Model", "ModelError", "SimulationError", "load", "parse", "rollout"]

_Knots = List[Tuple[float, float]]
_ArrayKnots = List[Tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64]]]

class ModelError(Exception):
    line: int
    column: int
    message: str
    origin: str

class InputError(Exception):
    argument: str
    message: str

class SimulationError(Exception): ...

@final
class Model:
    @property
    def name(self) -> str: ...
    @property
    def wheels(self) -> List[str]: ...
    @property
    def actuated_wheels(self) -> List[str]: ...
    @property
    def parameters(self) -> Dict[str, float]: ...
    @property
    def parameter_names(self) -> List[str]: ...
    def derive_json(self, at: Dict[str, float]) -> Tuple[str, List[str]]: ...
    def simulate(
        self,
        *,
        duration: float,
        dt: float,
        integrator: str,
        step: Optional[float],
        rtol: float,
        atol: float,
        friction: bool,
        kinematic: bool,
        values: Dict[str, float],
        initial: Dict[str, float],
        forces: Optional[List[Tuple[str, _Knots]]],
        setpoint: Optional[Dict[str, float]],
        schedule: Optional[List[Tuple[float, Dict[str, float]]]],
        steer: List[Tuple[str, _Knots]],
        delta: List[Tuple[str, _Knots]],
    ) -> Tuple[List[str], List[str], List[npt.NDArray[np.float64]]]: ...

def load(path: Union[str, PathLike[str]]) -> Model: ...
def parse(text: str, origin: str = "<string>") -> Model: ...
def rollout(
    model: Model,
    *,
    n: int,
    threads: int,
    duration: float,
    dt: float,
    integrator: str,
    step: Optional[float],
    rtol: float,
    atol: float,
    friction: bool,
    kinematic: bool,
    values: Dict[str, npt.NDArray[np.float64]],
    initial: Dict[str, npt.NDArray[np.float64]],
    forces: Optional[_ArrayKnots],
    setpoint: Optional[Dict[str, npt.NDArray[np.float64]]],
    steer: _ArrayKnots,
    delta: _ArrayKnots,
) -> Tuple[List[str], List[str], List[npt.NDArray[np.float64]], List[str]]: ...

@final
class Envs:
    def __new__(
        cls,
        model: Model,
        *,
        num_envs: int,
        control: str,
        task: Optional[str],
        dt: float,
        step: float,
        friction: bool,
        values: Dict[str, float],
    ) -> "Envs": ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def observations(self) -> List[str]: ...
    @property
    def force_limit(self) -> Optional[float]: ...
    def reset(self, indices: List[int], targets: npt.NDArray[np.float64]) -> None: ...
    def observe(self) -> npt.NDArray[np.float32]: ...
    def step(
        self, actions: npt.NDArray[np.float64], skip: npt.NDArray[np.bool_]
    ) -> Tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
    ]: ...
    @staticmethod
    def task_reward(task: str, obs: List[float]) -> Tuple[float, bool]: ...
