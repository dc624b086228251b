"""CasADi's count for the paper robot's `discrete_kinematics_jacobians`.

One classical RK4 step of the kinematic model q_dot = S(q) u (paper eq. 19,
q = [x, y, phi, theta_right, theta_left], u = the wheel speeds, held over the
step) and its Jacobians F = dPhi/dq, G = dPhi/du by `casadi.jacobian`, as one
SX Function of (q, u, h, r, b) -> (q_next, F, G): the inputs and outputs of the
generated function, which reads r and b from its `Params`. Its instructions
are counted the way ../shared/bench/race/casadi_gen.py counts a step
(`n_instructions`, and the arithmetic operations without OP_CONST, OP_INPUT,
OP_OUTPUT), without and with CasADi's common-subexpression pass `cse`.

Usage (the venv is not part of the build):
    python3 -m venv target/casadi-venv && target/casadi-venv/bin/pip install casadi
    target/casadi-venv/bin/python benches/casadi_jacobians.py
"""
import json

import casadi as ca

q = ca.SX.sym("q", 5)
u = ca.SX.sym("u", 2)
h = ca.SX.sym("h")
r = ca.SX.sym("r")
b = ca.SX.sym("b")


def rates(state):
    """Paper eq. (19): x_dot = r/2 cos(phi) (uR + uL), y_dot likewise with sin,
    phi_dot = r/(2b) (uR - uL), theta_dot = u."""
    phi = state[2]
    return ca.vertcat(
        r / 2 * ca.cos(phi) * (u[0] + u[1]),
        r / 2 * ca.sin(phi) * (u[0] + u[1]),
        r / (2 * b) * (u[0] - u[1]),
        u[0],
        u[1],
    )


k1 = rates(q)
k2 = rates(q + h / 2 * k1)
k3 = rates(q + h / 2 * k2)
k4 = rates(q + h * k3)
q_next = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
F = ca.jacobian(q_next, q)
G = ca.jacobian(q_next, u)


def op_stats(fun):
    """casadi_gen.py's op_stats: every instruction, and the arithmetic ones."""
    n = fun.n_instructions()
    skip = {ca.OP_CONST, ca.OP_INPUT, ca.OP_OUTPUT}
    ops = {}
    for k in range(n):
        op = fun.instruction_id(k)
        if op in skip:
            continue
        ops[op] = ops.get(op, 0) + 1
    names = {getattr(ca, a): a for a in dir(ca) if a.startswith("OP_") and isinstance(getattr(ca, a), int)}
    named = {names.get(k, str(k)): v for k, v in sorted(ops.items())}
    return {"n_instructions": n, "arith_ops": sum(ops.values()), "by_op": named}


inputs = [q, u, h, r, b]
plain = ca.Function("discrete_kinematics_jacobians", inputs, [q_next, F, G])
cse = ca.Function("discrete_kinematics_jacobians_cse", inputs, [ca.cse(e) for e in (q_next, F, G)])
print(json.dumps({"casadi_version": ca.__version__, "plain": op_stats(plain), "cse": op_stats(cse)}, indent=1))
