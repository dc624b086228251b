"""One RK4 step of the paper's closed loop with friction through SymPy's `lambdify`, for scale
against `step/paper_closed_loop/evaluator` (issue 3 quotes about 11 us for this).

The model of `models/paper_diff_drive.chassis`: eq. (21)-(24) in `[v, omega]`, the friction of
eq. (25)-(29) with the sign of the rim speed (smooth between events: no stick/slip location, which
only makes this side cheaper), the body PI loop with the pinv allocation and the force limit.
State `[x, y, phi, v, omega, theta_right, theta_left, int_v, int_omega]`, `dt = 1 ms`, from the
state 2 s into the experiment. Run: python3 benches/sympy_step.py (needs `pip install sympy`).
"""
import math
import time

import sympy as sp

R, B, M, J, G = 0.02, 0.05, 0.5, 0.0005, 9.81
MU_K, MU_S, MU_V, C_S = 0.05, 0.05, 0.1, 20.0
KP, KI, LIMIT = (10.0, 0.01), (50.0, 0.05), 1.0
SETPOINT = (0.5, 0.5)
DT = 1e-3


def rhs():
    x, y, phi, v, w, th_r, th_l, i_v, i_w = sp.symbols("x y phi v w th_r th_l i_v i_w")
    e_v, e_w = SETPOINT[0] - v, SETPOINT[1] - w
    u_v, u_w = KP[0] * e_v + KI[0] * i_v, KP[1] * e_w + KI[1] * i_w
    sat = lambda f: sp.Max(-LIMIT, sp.Min(LIMIT, f))
    f_r, f_l = sat(u_v / 2 + u_w / (2 * B)), sat(u_v / 2 - u_w / (2 * B))
    f_k, f_s = MU_K * M * G, MU_S * M * G

    def friction(rim):
        return sp.sign(rim) * (f_k + (f_s - f_k) * sp.exp(-C_S * sp.Abs(rim))) + MU_V * rim

    v_r, v_l = v + B * w, v - B * w
    net_r, net_l = f_r - friction(v_r), f_l - friction(v_l)
    rates = [
        v * sp.cos(phi),
        v * sp.sin(phi),
        w,
        (net_r + net_l) / M,
        B * (net_r - net_l) / J,
        v_r / R,
        v_l / R,
        e_v,
        e_w,
    ]
    return sp.lambdify([(x, y, phi, v, w, th_r, th_l, i_v, i_w)], rates, modules="math")


def rk4(f, s, h):
    k1 = f(s)
    k2 = f([a + 0.5 * h * k for a, k in zip(s, k1)])
    k3 = f([a + 0.5 * h * k for a, k in zip(s, k2)])
    k4 = f([a + h * k for a, k in zip(s, k3)])
    return [a + h / 6 * (p + 2 * q + 2 * r + t) for a, p, q, r, t in zip(s, k1, k2, k3, k4)]


def main():
    f = rhs()
    s = [0.0] * 9
    for _ in range(2000):
        s = rk4(f, s, DT)
    runs = []
    for _ in range(20):
        n = 2000
        start = time.perf_counter()
        for _ in range(n):
            rk4(f, s, DT)
        runs.append((time.perf_counter() - start) / n)
    runs.sort()
    print(f"sympy lambdify RK4 step: median {runs[len(runs) // 2] * 1e6:.2f} us over {len(runs)} runs")
    print(f"state at t = 2 s: v = {s[3]:.6f} m/s, omega = {s[4]:.6f} rad/s")


if __name__ == "__main__":
    main()
