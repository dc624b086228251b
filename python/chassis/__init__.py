"""chassis from Python: load a wheeled robot's model, simulate it, roll it out.

Every run goes through the runtime that ``chassis simulate`` calls, so a run
described by the same names gives the same bits (python.md)::

    import chassis
    model = chassis.load("models/paper_diff_drive.chassis")
    run = model.simulate(duration=10.0, dt=1e-3, setpoint={"v": 0.5, "omega": 0.5})
    run["x"]          # numpy float64 array, one entry per sample

The native module ``chassis._native`` does the work; this module turns
keyword arguments in their Python forms (numbers, knot arrays, dicts) into
the runtime's, and wraps the results.
"""

from __future__ import annotations

import json
import os
import re
import warnings
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _native
from ._native import InputError, ModelError, SimulationError

if TYPE_CHECKING:
    import pandas  # type: ignore[import-untyped, unused-ignore]

__all__ = [
    "Batch",
    "DerivedMatrix",
    "Derivation",
    "InputError",
    "Model",
    "ModelError",
    "Run",
    "SimulationError",
    "load",
    "parse",
]

Number = Union[float, int]
ArrayLike = npt.ArrayLike
#: Knots of one wheel: ``(knot_t, values)``, piecewise linear, held after the last.
KnotsLike = Tuple[ArrayLike, ArrayLike]


def _input_error(argument: str, message: str) -> InputError:
    error = InputError(f"{argument}: {message}")
    error.argument = argument
    error.message = message
    return error


def _number(argument: str, value: Any, what: str) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
        raise _input_error(argument, f"{what} must be a number, not {value!r}")
    return float(value)


def _named(argument: str, given: Optional[Mapping[str, Any]]) -> Dict[str, float]:
    if given is None:
        return {}
    if not isinstance(given, Mapping):
        raise _input_error(argument, f"expected a dict of names to numbers, not {given!r}")
    return {str(k): _number(argument, v, f"`{k}`") for k, v in given.items()}


def _knots(argument: str, name: str, given: Any) -> List[Tuple[float, float]]:
    """A number (held from t = 0) or ``(knot_t, values)`` as runtime knots."""
    if isinstance(given, (int, float, np.number)) and not isinstance(given, bool):
        return [(0.0, float(given))]
    if not (isinstance(given, tuple) and len(given) == 2):
        raise _input_error(argument, f"`{name}`: expected a number or (knot_t, values), not {given!r}")
    t = np.asarray(given[0], dtype=np.float64)
    values = np.asarray(given[1], dtype=np.float64)
    if t.ndim != 1 or values.shape != t.shape:
        raise _input_error(
            argument,
            f"`{name}`: knot_t and values must be 1-D of one length, not shapes {t.shape} and {values.shape}",
        )
    return [(float(a), float(b)) for a, b in zip(t, values)]


def _wheels(argument: str, given: Optional[Mapping[str, Any]]) -> List[Tuple[str, List[Tuple[float, float]]]]:
    if given is None:
        return []
    if not isinstance(given, Mapping):
        raise _input_error(argument, f"expected a dict of wheels to knots, not {given!r}")
    return [(str(w), _knots(argument, str(w), k)) for w, k in given.items()]


def _setpoint(
    given: Any,
) -> Tuple[Optional[Dict[str, float]], Optional[List[Tuple[float, Dict[str, float]]]]]:
    """A dict (one setpoint) or knots ``(knot_t, {name: values})``, each held
    from its time to the next."""
    if given is None:
        return None, None
    if isinstance(given, Mapping):
        return _named("setpoint", given), None
    if isinstance(given, tuple) and len(given) == 2 and isinstance(given[1], Mapping):
        t = np.asarray(given[0], dtype=np.float64)
        columns = {str(k): np.asarray(v, dtype=np.float64) for k, v in given[1].items()}
        if t.ndim != 1 or any(v.shape != t.shape for v in columns.values()):
            raise _input_error("setpoint", "knot_t and each name's values must be 1-D of one length")
        return None, [
            (float(tk), {k: float(v[i]) for k, v in columns.items()}) for i, tk in enumerate(t)
        ]
    raise _input_error("setpoint", f"expected a dict or (knot_t, {{name: values}}), not {given!r}")


def _values(at: Optional[Mapping[str, Any]], values: Optional[Mapping[str, Any]]) -> Any:
    if at is not None and values is not None:
        raise _input_error("at", "give `at` or `values`, not both (they are one argument)")
    return at if at is not None else values


class DerivedMatrix:
    """One derived matrix of ``chassis derive --json``: the names of its rows
    and columns, its entries as text, and its values at the point."""

    def __init__(self, report: Mapping[str, Any]) -> None:
        #: The row names (``outputs`` of a kinematic matrix).
        self.rows: List[str] = list(report.get("rows", report.get("outputs", [])))
        #: The column names (``inputs`` of a kinematic matrix).
        self.columns: List[str] = list(report.get("columns", report.get("inputs", [])))
        #: Each entry as ``chassis derive`` prints it, row by row.
        self.symbolic: List[List[str]] = [list(row) for row in report["symbolic"]]
        #: The entries at the point, ``[rows, columns]``.
        self.numeric: npt.NDArray[np.float64] = np.array(report["numeric"], dtype=np.float64).reshape(
            len(self.symbolic), len(self.columns)
        )

    @property
    def inputs(self) -> List[str]:
        """The velocities the matrix maps (its columns)."""
        return self.columns

    @property
    def outputs(self) -> List[str]:
        """What the matrix gives (its rows)."""
        return self.rows

    def __repr__(self) -> str:
        return f"<chassis.DerivedMatrix {len(self.rows)}x{len(self.columns)}>"


#: The functions of the model language as SymPy reads them.
_SYMPY_FUNCTIONS = ("sin", "cos", "tan", "sqrt", "exp", "abs", "atan", "asin", "acos", "atan2", "hypot")


class Derivation:
    """A model's derivation at a point: the object ``chassis derive --json``
    prints, with each matrix a :class:`DerivedMatrix`."""

    def __init__(self, report: Dict[str, Any]) -> None:
        #: The whole report as ``chassis derive --json`` prints it.
        self.json = report
        self.robot: str = report["robot"]
        #: The generalised coordinates ``q`` in order.
        self.coordinates: List[str] = list(report["coordinates"])
        #: Every value the numeric matrices were evaluated at.
        self.at: Dict[str, float] = dict(report["at"])
        #: Degrees of mobility, steerability, maneuverability, the class.
        self.mobility: Dict[str, Any] = dict(report["mobility"])
        #: Campion's class ``"(delta_m,delta_s)"``.
        self.mobility_class: str = report["mobility"]["class"]
        #: ``A(q) q_dot = 0`` (paper eq. 13).
        self.constraint_matrix = DerivedMatrix(report["constraint_matrix"])
        #: ``q_dot = S(q) u`` (paper eq. 19).
        self.kinematic_model = DerivedMatrix(report["kinematic_model"])
        self.forward_kinematics = (
            DerivedMatrix(report["forward_kinematics"]) if "forward_kinematics" in report else None
        )
        self.inverse_kinematics = DerivedMatrix(report["inverse_kinematics"])
        #: Conditions ``c = 0`` the steering angles keep.
        self.steering_coordination: List[str] = list(report.get("steering_coordination", []))
        self.notes: List[str] = list(report["notes"])

    def __repr__(self) -> str:
        return f"<chassis.Derivation {self.robot} {self.mobility_class}>"

    def to_sympy(self, name: str) -> Any:
        """The symbolic matrix ``name`` (``"constraint_matrix"``,
        ``"kinematic_model"``, ``"forward_kinematics"``,
        ``"inverse_kinematics"``) as a ``sympy.Matrix`` (needs SymPy); every
        name in it is a real ``sympy.Symbol``."""
        import sympy  # type: ignore[import-untyped, unused-ignore]
        from sympy.parsing.sympy_parser import (  # type: ignore[import-untyped, unused-ignore]
            convert_xor,
            parse_expr,
            standard_transformations,
        )

        matrix = getattr(self, name, None) if not name.startswith("_") else None
        if not isinstance(matrix, DerivedMatrix):
            names = ["constraint_matrix", "kinematic_model", "inverse_kinematics"]
            if self.forward_kinematics is not None:
                names.insert(2, "forward_kinematics")
            raise _input_error("name", f"`{name}` is not a matrix of this derivation; its matrices are {names}")
        functions: Dict[str, Any] = {
            "hypot": lambda a, b: sympy.sqrt(a**2 + b**2),
            "abs": sympy.Abs,
            "pi": sympy.pi,
        }
        for f in _SYMPY_FUNCTIONS:
            if f not in functions:
                functions[f] = getattr(sympy, f)
        transformations = standard_transformations + (convert_xor,)

        def entry(text: str) -> Any:
            names = {
                word: functions.get(word, sympy.Symbol(word, real=True))
                for word in re.findall(r"[A-Za-z_][A-Za-z_0-9]*", text)
            }
            return parse_expr(text, local_dict=names, transformations=transformations)

        return sympy.Matrix([[entry(e) for e in row] for row in matrix.symbolic])


class Run:
    """One run: its columns as ``chassis simulate``'s CSV has them."""

    def __init__(self, columns: List[str], units: List[str], data: List[npt.NDArray[np.float64]]) -> None:
        #: The CSV's column names, in its order.
        self.columns = columns
        #: Each column's SI unit, empty for a flag.
        self.units = dict(zip(columns, units))
        self._data = dict(zip(columns, data))

    def __getitem__(self, name: str) -> npt.NDArray[np.float64]:
        """The column ``name``: a float64 array, one entry per sample
        (flags ``stuck_*`` as 1.0 and 0.0)."""
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(f"`{name}` is not a column of this run; its columns are {self.columns}") from None

    def __len__(self) -> int:
        """The number of samples."""
        return len(self._data[self.columns[0]])

    def to_pandas(self) -> "pandas.DataFrame":
        """The run as a pandas DataFrame (needs pandas)."""
        import pandas

        return pandas.DataFrame({name: self[name] for name in self.columns})


class Batch:
    """Many runs: each column an array ``[n, samples]``, run by run."""

    def __init__(
        self,
        columns: List[str],
        units: List[str],
        arrays: List[npt.NDArray[np.float64]],
        status: List[str],
    ) -> None:
        #: The CSV's column names, in its order.
        self.columns = columns
        self.units = dict(zip(columns, units))
        self._arrays = dict(zip(columns, arrays))
        #: Each run's ``"ok"`` or its error text; a failed run's samples after
        #: its error are NaN.
        self.status = status

    def __getitem__(self, name: str) -> npt.NDArray[np.float64]:
        try:
            return self._arrays[name]
        except KeyError:
            raise KeyError(f"`{name}` is not a column of this batch; its columns are {self.columns}") from None

    def __len__(self) -> int:
        """The number of runs."""
        return len(self.status)


class Model:
    """A robot's model, derived and ready to run."""

    def __init__(self, native: _native.Model) -> None:
        self._native = native

    def __repr__(self) -> str:
        return f"<chassis.Model {self.name}>"

    @property
    def name(self) -> str:
        """The robot's name in its model."""
        return self._native.name

    @property
    def wheels(self) -> List[str]:
        """Every wheel, in the model's order."""
        return self._native.wheels

    @property
    def actuated_wheels(self) -> List[str]:
        """The actuated wheels, which ``forces`` names."""
        return self._native.actuated_wheels

    @property
    def parameters(self) -> Dict[str, float]:
        """Every value ``at`` / ``values`` can name (``chassis simulate --at``),
        with the model's value, in the model's order."""
        values = self._native.parameters
        return {name: values[name] for name in self._native.parameter_names}

    def derive(self, at: Optional[Mapping[str, Number]] = None) -> Derivation:
        """The derivation as ``chassis derive --json --at ...`` reports it
        (cli.md): ``at`` gives parameters, pose coordinates, steering angles
        and, for a robot with one mobility velocity, its forward speed
        ``v``; the rest are the model's values and 0. A point that breaks a
        steering coordination condition warns (``UserWarning``)."""
        text, broken = self._native.derive_json(_named("at", at))
        for warning in broken:
            warnings.warn(warning, stacklevel=2)
        return Derivation(json.loads(text))

    def simulate(
        self,
        duration: float = 5.0,
        dt: float = 1e-3,
        *,
        forces: Optional[Mapping[str, Union[Number, KnotsLike]]] = None,
        setpoint: Optional[Union[Mapping[str, Number], Tuple[ArrayLike, Mapping[str, ArrayLike]]]] = None,
        initial: Optional[Mapping[str, Number]] = None,
        steer: Optional[Mapping[str, Union[Number, KnotsLike]]] = None,
        delta: Optional[Mapping[str, Union[Number, KnotsLike]]] = None,
        at: Optional[Mapping[str, Number]] = None,
        values: Optional[Mapping[str, Number]] = None,
        friction: bool = True,
        kinematic: bool = False,
        integrator: str = "dopri",
        step: Optional[float] = None,
        rtol: float = 1e-9,
        atol: float = 1e-12,
    ) -> Run:
        """One run, as ``chassis simulate`` makes it from the same flags
        (cli.md): ``forces`` per actuated wheel a number or knots ``(knot_t,
        F)`` (open loop), or ``setpoint`` a dict or knots ``(knot_t, {name:
        values})`` (closed loop); ``steer`` (Campion's ``beta``) or ``delta``
        (from straight ahead) per steered wheel;
        ``at`` (or ``values``) replaces the model's values."""
        set_one, schedule = _setpoint(setpoint)
        columns, units, data = self._native.simulate(
            duration=_number("duration", duration, "the duration"),
            dt=_number("dt", dt, "the sample interval"),
            integrator=str(integrator),
            step=None if step is None else _number("step", step, "the RK4 step"),
            rtol=_number("rtol", rtol, "the relative tolerance"),
            atol=_number("atol", atol, "the absolute tolerance"),
            friction=bool(friction),
            kinematic=bool(kinematic),
            values=_named("values", _values(at, values)),
            initial=_named("initial", initial),
            forces=None if forces is None else _wheels("forces", forces),
            setpoint=set_one,
            schedule=schedule,
            steer=_wheels("steer", steer),
            delta=_wheels("delta", delta),
        )
        return Run(columns, units, data)

    def rollout(
        self,
        n: int,
        duration: float = 5.0,
        dt: float = 1e-3,
        *,
        forces: Optional[Mapping[str, Union[ArrayLike, Tuple[ArrayLike, ArrayLike]]]] = None,
        setpoint: Optional[Mapping[str, ArrayLike]] = None,
        initial: Optional[Mapping[str, ArrayLike]] = None,
        steer: Optional[Mapping[str, Union[ArrayLike, Tuple[ArrayLike, ArrayLike]]]] = None,
        delta: Optional[Mapping[str, Union[ArrayLike, Tuple[ArrayLike, ArrayLike]]]] = None,
        at: Optional[Mapping[str, ArrayLike]] = None,
        values: Optional[Mapping[str, ArrayLike]] = None,
        friction: bool = True,
        kinematic: bool = False,
        integrator: str = "dopri",
        step: Optional[float] = None,
        rtol: float = 1e-9,
        atol: float = 1e-12,
        threads: Optional[int] = None,
    ) -> Batch:
        """``n`` runs in parallel, the interpreter lock released; each run
        equals :meth:`simulate` with its own entries. ``values``,
        ``initial`` and ``setpoint`` take per name a number (every run) or an
        array of ``n`` (one per run); ``forces`` and ``steer`` per wheel a
        number, an array of ``n``, or knots ``(knot_t [K], f [n, K])``, and
        ``delta`` as ``steer``, from straight ahead.
        ``threads`` (default: one per core) sizes the pool."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise _input_error("n", f"the number of runs must be an integer >= 1, not {n!r}")
        n = int(n)
        if threads is not None and (not isinstance(threads, (int, np.integer)) or threads < 1):
            raise _input_error("threads", f"must be an integer >= 1, not {threads!r}")
        if setpoint is not None and not isinstance(setpoint, Mapping):
            raise _input_error("setpoint", "a rollout takes one setpoint per run: {name: number or array of n}")
        columns, units, arrays, status = _native.rollout(
            self._native,
            n=n,
            threads=0 if threads is None else int(threads),
            duration=_number("duration", duration, "the duration"),
            dt=_number("dt", dt, "the sample interval"),
            integrator=str(integrator),
            step=None if step is None else _number("step", step, "the RK4 step"),
            rtol=_number("rtol", rtol, "the relative tolerance"),
            atol=_number("atol", atol, "the absolute tolerance"),
            friction=bool(friction),
            kinematic=bool(kinematic),
            values=_per_run("values", _values(at, values), n),
            initial=_per_run("initial", initial, n),
            forces=None if forces is None else _per_run_knots("forces", forces, n),
            setpoint=None if setpoint is None else _per_run("setpoint", setpoint, n),
            steer=_per_run_knots("steer", steer, n),
            delta=_per_run_knots("delta", delta, n),
        )
        return Batch(columns, units, arrays, status)


def _per_run(argument: str, given: Optional[Mapping[str, Any]], n: int) -> Dict[str, npt.NDArray[np.float64]]:
    """Per name an array of ``n`` (a number for every run); the native
    module checks the lengths."""
    if given is None:
        return {}
    if not isinstance(given, Mapping):
        raise _input_error(argument, f"expected a dict of names to numbers or arrays, not {given!r}")
    out = {}
    for name, value in given.items():
        array = _float_array(argument, str(name), value)
        if array.ndim == 0:
            array = np.full(n, float(array))
        elif array.ndim != 1:
            raise _input_error(argument, f"`{name}`: expected a number or an array of {n}, not shape {array.shape}")
        out[str(name)] = np.ascontiguousarray(array)
    return out


def _per_run_knots(
    argument: str, given: Optional[Mapping[str, Any]], n: int
) -> List[Tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64]]]:
    """Per wheel ``(knot_t [K], values [n, K])``: a number or an array of
    ``n`` is one knot at t = 0 per run; the native module checks the shapes."""
    if given is None:
        return []
    if not isinstance(given, Mapping):
        raise _input_error(argument, f"expected a dict of wheels to knots, not {given!r}")
    out = []
    for wheel, value in given.items():
        if isinstance(value, tuple) and len(value) == 2:
            t = _float_array(argument, str(wheel), value[0])
            f = _float_array(argument, str(wheel), value[1])
            if t.ndim != 1 or f.ndim != 2:
                raise _input_error(
                    argument,
                    f"`{wheel}`: knot_t must be 1-D [K] and the values 2-D [n, K], not shapes {t.shape} and {f.shape}",
                )
        else:
            f = _float_array(argument, str(wheel), value)
            if f.ndim == 0:
                f = np.full(n, float(f))
            if f.ndim != 1:
                raise _input_error(
                    argument, f"`{wheel}`: expected a number, an array of {n} or (knot_t, values), not shape {f.shape}"
                )
            t, f = np.zeros(1), f.reshape(-1, 1)
        out.append((str(wheel), np.ascontiguousarray(t), np.ascontiguousarray(f)))
    return out


def _float_array(argument: str, name: str, value: Any) -> npt.NDArray[np.float64]:
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise _input_error(argument, f"`{name}`: expected numbers, not {value!r}") from None


def load(path: Union[str, "os.PathLike[str]"]) -> Model:
    """Reads and derives the model file at ``path``; a mistake in its text
    raises :class:`ModelError` with its line and column."""
    return Model(_native.load(os.fspath(path)))


def parse(text: str, origin: str = "<string>") -> Model:
    """Derives model text; errors name ``origin``."""
    return Model(_native.parse(text, origin))
