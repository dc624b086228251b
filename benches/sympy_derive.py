"""The paper robot's derivation in SymPy, for scale against `derive/paper_diff_drive`.

The same steps chassis takes: the wheels' rolling and sliding rows (conventions.md), the null
space of C1*, pinv(J1a Sigma) J2a, S(q) = R(phi) Sigma pinv(J1a Sigma) J2a, every entry
simplified. Run: python3 benches/sympy_derive.py
"""
import time
import sympy as sp


def derive():
    r, b, phi = sp.symbols("r b phi", positive=True)
    wheels = [(-sp.pi / 2, sp.pi, b), (sp.pi / 2, 0, b)]
    rolling = sp.Matrix([[sp.sin(a + be), -sp.cos(a + be), -l * sp.cos(be)] for a, be, l in wheels])
    sliding = sp.Matrix([[sp.cos(a + be), sp.sin(a + be), l * sp.sin(be)] for a, be, l in wheels])
    sigma = sp.Matrix.hstack(*sliding.nullspace())
    j2 = sp.diag(r, r)
    rot = sp.Matrix([[sp.cos(phi), -sp.sin(phi), 0], [sp.sin(phi), sp.cos(phi), 0], [0, 0, 1]])
    s = rot * sigma * (rolling * sigma).pinv() * j2
    return s.applyfunc(sp.simplify)


def main():
    derive()
    runs = []
    for _ in range(10):
        start = time.perf_counter()
        derive()
        runs.append(time.perf_counter() - start)
    runs.sort()
    print(f"sympy paper derivation: median {runs[len(runs) // 2] * 1e3:.1f} ms over {len(runs)} runs")
    print(derive())


if __name__ == "__main__":
    main()
