"""The Python side of the rollout benchmark (BENCHMARKS.md): 1,000
closed-loop runs of the paper's robot, 10 s each (the unit circle at
0.5 m/s, samples every 10 ms), through ``Model.rollout`` on 1 and 2
threads; ``examples/rollout_rust.rs`` makes the same runs from Rust.

    python python/benches/rollout.py [N]
"""

import sys
import time
from pathlib import Path

import chassis

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    model = chassis.load(ROOT / "models" / "paper_diff_drive.chassis")
    for threads in (1, 2):
        start = time.perf_counter()
        batch = model.rollout(n=n, duration=10.0, dt=0.01, setpoint={"v": 0.5, "omega": 0.5}, threads=threads)
        elapsed = time.perf_counter() - start
        assert batch.status == ["ok"] * n
        print(f"{n} runs on {threads} threads in {elapsed:.3f} s")


if __name__ == "__main__":
    main()
