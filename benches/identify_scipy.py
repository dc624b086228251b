"""`chassis identify` against SciPy's `least_squares` on the same fit (issue 27): the paper's
robot's four friction values from 10 s of 1 kHz open-loop data, from the same start.

The data: `chassis simulate` (Dormand-Prince, rtol 1e-10) of `models/paper_diff_drive.chassis` at
hidden values, both wheels pushed through breakaway twice and coasting to rest twice, the rim
speeds with 2 mm/s of seeded Gaussian noise. The SciPy side is the same model written with NumPy:
eq. (21)-(24) in `[v, omega]`, the friction of eq. (25)-(29) with stick/slip as hybrid modes (a
stuck wheel's friction is what holds it, solved jointly with the body), every mode switch located
by `solve_ivp`'s events (RK45, rtol 1e-8, steps up to 10 ms), the inputs linear between samples; `least_squares`
(trf, bounds, its 2-point Jacobian). Both start from the same values with the same bounds and
weights.

Run (after `cargo build --release -p chassis`, with numpy and scipy installed):
    python3 benches/identify_scipy.py [path/to/chassis]
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MODEL = os.path.join(ROOT, "models", "paper_diff_drive.chassis")
B, M, J, G = 0.05, 0.5, 0.0005, 9.81
NORMAL = M * G  # eq. (25): F_N = m g on each wheel, as the model file says
NAMES = ["friction.mu_k", "friction.mu_s", "friction.mu_v", "friction.c_s"]
TRUTH = np.array([0.042, 0.065, 0.12, 25.0])
START = np.array([0.03, 0.08, 0.2, 15.0])
LOWER = np.array([0.0, 0.0, 0.0, 0.0])
UPPER = np.array([1.0, 1.0, np.inf, np.inf])
SIGMA = 2e-3
FORCES = ["right=0:0,1:0.5,2.5:0.5,3:0,5:0,6:0.45,7.5:0.45,8:0",
          "left=0:0,1.5:0.45,2.5:0.45,3:0,5.5:0,6.5:0.5,7.5:0.5,8:0"]
# The body's input map: generalised forces [m v', J w'] = BM (F - F_fr), rim speeds BM^T [v, w].
BM = np.array([[1.0, 1.0], [B, -B]])
MASS = np.array([M, J])


def make_data(chassis, folder):
    raw = os.path.join(folder, "raw.csv")
    truth = ",".join(f"{n}={v}" for n, v in zip(NAMES, TRUTH))
    command = [chassis, "simulate", MODEL, "--duration", "10", "--dt", "0.001", "--rtol",
               "1e-10", "--at", truth, "--out", raw]
    for f in FORCES:
        command += ["--force", f]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    with open(raw, newline="") as f:
        rows = list(csv.DictReader(f))
    column = lambda k: np.array([float(r[k]) for r in rows])
    t, f_r, f_l = column("t"), column("F_right"), column("F_left")
    rng = np.random.default_rng(27)
    v_r = column("v_right") + rng.normal(0.0, SIGMA, len(t))
    v_l = column("v_left") + rng.normal(0.0, SIGMA, len(t))
    path = os.path.join(folder, "run.csv")
    with open(path, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["t", "F_right", "F_left", "v_right", "v_left"])
        out.writerows(zip(*([repr(float(v)) for v in c] for c in (t, f_r, f_l, v_r, v_l))))
    return path, t, np.vstack([f_r, f_l]), np.vstack([v_r, v_l])


class Model:
    """The paper's robot with one set of friction values, in hybrid modes: per wheel 0 (stuck)
    or the sliding direction +-1."""

    def __init__(self, p, t, forces):
        self.mu_k, self.mu_s, self.mu_v, self.c_s = p
        self.f_k, self.f_s = self.mu_k * NORMAL, self.mu_s * NORMAL
        self.t, self.forces = t, forces

    def force(self, t):
        return np.array([np.interp(t, self.t, self.forces[0]), np.interp(t, self.t, self.forces[1])])

    def sliding(self, d, u):
        # eq. (28) along the mode's direction d, with the viscous term of eq. (26)
        return d * (self.f_k + (self.f_s - self.f_k) * np.exp(-self.c_s * abs(u))) + self.mu_v * u

    def solve(self, t, eta, mode):
        """The accelerations and every wheel's friction in `mode`; a stuck wheel's friction is
        the force that keeps its rim speed at 0."""
        f = self.force(t)
        u = BM.T @ eta
        stuck = [i for i in range(2) if mode[i] == 0]
        friction = np.array([0.0 if mode[i] == 0 else self.sliding(mode[i], u[i]) for i in range(2)])
        if not stuck:
            return BM @ (f - friction) / MASS, friction
        n = 2 + len(stuck)
        a = np.zeros((n, n))
        rhs = np.zeros(n)
        a[:2, :2] = np.diag(MASS)
        rhs[:2] = BM @ (f - friction)
        for k, i in enumerate(stuck):
            a[:2, 2 + k] = BM[:, i]
            a[2 + k, :2] = BM[:, i]
        x = np.linalg.solve(a, rhs)
        friction[stuck] = x[2:]
        return x[:2], friction

    def settle(self, t, eta, mode):
        """The mode the wheels at rest take: stuck while the friction holding them is within
        F_s (eq. 27), the worst one breaking away first."""
        mode = list(mode)
        while True:
            _, friction = self.solve(t, eta, mode)
            over = [(abs(friction[i]) / self.f_s, i) for i in range(2)
                    if mode[i] == 0 and abs(friction[i]) > self.f_s]
            if not over:
                return mode
            _, i = max(over)
            mode[i] = 1 if friction[i] > 0 else -1

    def simulate(self, times, eta0):
        eta = np.array(eta0, dtype=float)
        u = BM.T @ eta
        mode = self.settle(0.0, eta, [0 if u[i] == 0 else int(np.sign(u[i])) for i in range(2)])
        t, out = 0.0, []
        end = times[-1]
        while t < end:
            events = []
            for i in range(2):
                if mode[i] == 0:
                    def breakaway(s, y, i=i, mode=tuple(mode)):
                        return abs(self.solve(s, y, mode)[1][i]) - self.f_s
                    breakaway.terminal = True
                    breakaway.direction = 1
                    events.append(breakaway)
                else:
                    def stop(s, y, i=i, d=mode[i]):
                        return d * (BM[:, i] @ y)
                    stop.terminal = True
                    stop.direction = -1
                    events.append(stop)
            rhs = lambda s, y, mode=tuple(mode): self.solve(s, y, mode)[0]
            inside = times[(times >= t) & (times <= end)]
            # A robot at rest has a zero right-hand side, over which RK45 would step past a
            # whole push; 10 ms steps at most see every breakaway of these ramps.
            sol = solve_ivp(rhs, (t, end), eta, t_eval=inside, events=events, rtol=1e-8,
                            atol=1e-10, max_step=0.01)
            if sol.status < 0:
                raise RuntimeError(f"solve_ivp from t = {t}: {sol.message}")
            if len(sol.t):
                out.extend(zip(sol.t, sol.y.T))
            if sol.status != 1:
                break
            k = next(k for k, e in enumerate(sol.t_events) if len(e))
            t, eta = sol.t_events[k][0], sol.y_events[k][0].copy()
            i = k  # one event function per wheel, in wheel order
            if mode[i] == 0:
                _, friction = self.solve(t, eta, mode)
                mode[i] = 1 if friction[i] > 0 else -1
            else:
                # The rim speed is 0 here: hold it there if static friction can (eq. 29).
                col = BM[:, i]
                eta = eta - col * (col @ eta) / (col @ (col / MASS)) / MASS
                mode[i] = 0
                mode = self.settle(t, eta, mode)
        samples = dict((round(s * 1e6), y) for s, y in out)
        return np.array([BM.T @ samples[round(s * 1e6)] for s in times]).T


def scipy_fit(t, forces, measured):
    eta0 = np.linalg.solve(BM.T, measured[:, 0])

    def residual(p):
        simulated = Model(p, t, forces).simulate(t, eta0)
        return ((simulated - measured)[:, 1:] / SIGMA).ravel()

    return least_squares(residual, START, bounds=(LOWER, UPPER))


def main():
    chassis = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "release", "chassis")
    with tempfile.TemporaryDirectory() as folder:
        path, t, forces, measured = make_data(chassis, folder)
        fit = ",".join(f"{n}={lo}..{'' if np.isinf(hi) else hi}@{s}"
                       for n, lo, hi, s in zip(NAMES, LOWER, UPPER, START))
        began = time.perf_counter()
        done = subprocess.run([chassis, "identify", MODEL, "--data", path, "--fit", fit,
                               "--weights", f"v_right={SIGMA},v_left={SIGMA}", "--json"],
                              capture_output=True, text=True)
        rust_seconds = time.perf_counter() - began
        if done.returncode != 0:
            sys.exit(f"chassis identify failed: {done.stderr}")
        rust = json.loads(done.stdout)
        rust_x = np.array([rust["estimates"][n]["value"] for n in NAMES])
        rust_se = np.array([rust["estimates"][n]["std_error"] for n in NAMES])
        began = time.perf_counter()
        sci = scipy_fit(t, forces, measured)
        scipy_seconds = time.perf_counter() - began
    print(f"{'value':<15} {'true':>8} {'chassis':>12} {'(se)':>10} {'scipy':>12}")
    for k, n in enumerate(NAMES):
        print(f"{n:<15} {TRUTH[k]:>8} {rust_x[k]:>12.6g} {rust_se[k]:>10.2g} {sci.x[k]:>12.6g}")
    rel = lambda x: np.abs(x / TRUTH - 1.0)
    print(f"largest relative error: chassis {rel(rust_x).max():.2e}, scipy {rel(sci.x).max():.2e}")
    print(f"chassis identify: {rust_seconds:.2f} s, {rust['iterations']} iterations, {rust['stopped']}")
    print(f"scipy least_squares: {scipy_seconds:.2f} s, {sci.nfev} evaluations, {sci.message}")
    print(f"ratio: {scipy_seconds / rust_seconds:.1f}x")


if __name__ == "__main__":
    main()
