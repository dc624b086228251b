"""`Model.derive`: the report of `chassis derive --json` as objects."""

from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

import chassis

from conftest import MODELS, chassis_command

# The car's front wheels straight ahead: beta = pi/2 - alpha with alpha = -pi/6.
STRAIGHT = 2.0943951023931953


def test_paper_kinematic_model_is_eq_19() -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    d = model.derive(at={"phi": 0.3})
    assert d.mobility_class == "(2,0)"
    assert d.coordinates == ["x", "y", "phi", "theta_right", "theta_left"]
    assert d.kinematic_model.inputs == ["theta_right_dot", "theta_left_dot"]
    # Eq. (19) by hand at phi = 0.3 with the model's r and b.
    r, b, phi = model.parameters["r"], model.parameters["b"], 0.3
    s = np.array(
        [
            [r * math.cos(phi) / 2, r * math.cos(phi) / 2],
            [r * math.sin(phi) / 2, r * math.sin(phi) / 2],
            [r / (2 * b), -r / (2 * b)],
            [1.0, 0.0],
            [0.0, 1.0],
        ]
    )
    assert d.kinematic_model.numeric.dtype == np.float64
    np.testing.assert_allclose(d.kinematic_model.numeric, s, rtol=1e-14, atol=1e-16)
    # Eq. (13): A(q) S(q) = 0, the kinematic model's motions satisfy the constraints.
    np.testing.assert_allclose(d.constraint_matrix.numeric @ s, 0.0, atol=1e-15)
    # Eq. (13)'s rows: the right wheel's rolling, the (shared) sliding row.
    assert d.constraint_matrix.rows[:2] == ["right.rolling", "right.sliding"]
    assert d.constraint_matrix.symbolic[:2] == [
        ["cos(phi)", "sin(phi)", "b", "-r", "0"],
        ["-sin(phi)", "cos(phi)", "0", "0", "0"],
    ]


@pytest.mark.parametrize("path", sorted(MODELS.glob("*.chassis")), ids=lambda p: p.stem)
def test_numeric_matrices_are_the_symbolic_ones_evaluated(path) -> None:
    pytest.importorskip("sympy")
    import sympy

    d = chassis.load(path).derive(at={"phi": 0.7, "x": 1.0})
    names = ["constraint_matrix", "kinematic_model", "inverse_kinematics"]
    if d.forward_kinematics is not None:
        names.append("forward_kinematics")
    for name in names:
        matrix = d.to_sympy(name)
        assert isinstance(matrix, sympy.Matrix)
        point = {s: d.at[s.name] for s in matrix.free_symbols}
        value = np.array(matrix.subs(point).evalf(30).tolist(), dtype=np.float64)
        np.testing.assert_allclose(value, getattr(d, name).numeric, rtol=1e-12, atol=1e-12, err_msg=name)


def test_derive_is_the_cli_json() -> None:
    model = chassis.load(MODELS / "car.chassis")
    done = subprocess.run(
        [*chassis_command(), "derive", str(MODELS / "car.chassis"), "--json", "--at", f"v=0.5,phi=0.2,beta_front_right={STRAIGHT},beta_front_left={STRAIGHT}"],
        capture_output=True,
        text=True,
        check=True,
    )
    d = model.derive(at={"v": 0.5, "phi": 0.2, "beta_front_right": STRAIGHT, "beta_front_left": STRAIGHT})
    assert d.json == json.loads(done.stdout)
    assert d.at["v"] == 0.5 and d.steering_coordination == d.json["steering_coordination"]


def test_to_sympy_is_eq_19() -> None:
    sympy = pytest.importorskip("sympy")
    s = chassis.load(MODELS / "paper_diff_drive.chassis").derive().to_sympy("kinematic_model")
    r, b, phi = sympy.symbols("r b phi", real=True)
    expected = sympy.Matrix(
        [
            [r * sympy.cos(phi) / 2, r * sympy.cos(phi) / 2],
            [r * sympy.sin(phi) / 2, r * sympy.sin(phi) / 2],
            [r / (2 * b), -r / (2 * b)],
            [1, 0],
            [0, 1],
        ]
    )
    assert sympy.simplify(s - expected) == sympy.zeros(5, 2)


def test_a_model_without_dynamics_derives_and_refuses_to_run() -> None:
    unicycle = chassis.load(MODELS / "unicycle.chassis")
    d = unicycle.derive(at={"phi": 0.5})
    assert d.robot == unicycle.name and set(unicycle.parameters) <= set(d.at)
    with pytest.raises(chassis.ModelError, match="has no `body` block") as caught:
        unicycle.simulate(duration=1.0, setpoint={"v": 0.5})
    assert caught.value.line >= 1


def test_bad_points_name_the_argument() -> None:
    model = chassis.load(MODELS / "paper_diff_drive.chassis")
    with pytest.raises(chassis.InputError, match="`zz` is not a parameter") as caught:
        model.derive(at={"zz": 1.0})
    assert caught.value.argument == "at"
    car = chassis.load(MODELS / "car.chassis")
    with pytest.raises(chassis.InputError, match="forward speed `v` or as `eta_1`") as caught:
        car.derive(at={"v": 1.0, "eta_1": 2.0})
    assert caught.value.argument == "at"
    with pytest.raises(chassis.InputError, match="`wrong` is not a matrix"):
        model.derive().to_sympy("wrong")
