#!/usr/bin/env python3
"""Makes the worked example of `chassis identify` (README, "Friction from
measured runs"): two runs of the paper's robot simulated by `chassis simulate`
(Dormand-Prince at rtol 1e-10) at hidden friction values, with the rim speeds
measured as a wheel encoder would: seeded Gaussian noise, then quantised to the
encoder's speed resolution. Only the standard library; the binary is `$CHASSIS`
(default `chassis` on the PATH).

    CHASSIS=target/release/chassis python3 datasets/identify/make.py
"""

import csv
import os
import random
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "..", "..", "models", "paper_diff_drive.chassis")
# The values the fit should find; the model file says 0.05, 0.05, 0.1, 20.
HIDDEN = "friction.mu_k=0.042,friction.mu_s=0.065,friction.mu_v=0.12,friction.c_s=25"
RUNS = {
    # Both wheels through breakaway (mu_s N = 0.319 N), up to speed, and back to rest.
    "ramp": ["right=0:0,1:0.5,2:0.5,2.5:0", "left=0:0,1:0.5,2:0.5,2.5:0"],
    # A turn: the wheels break away at different times, and stop at different times.
    "turn": ["right=0:0,1.2:0.45,2.5:0.45,3:0", "left=0:0,1.5:0.38,2.5:0.38,3:0"],
}
SIGMA = 2e-3  # the speed noise, m/s
RESOLUTION = 1e-3  # the encoder's speed resolution, m/s
KEEP = ["t", "F_right", "F_left", "v_right", "v_left"]


def main():
    chassis = os.environ.get("CHASSIS", "chassis")
    rng = random.Random(27)
    for name, forces in RUNS.items():
        with tempfile.TemporaryDirectory() as tmp:
            raw = os.path.join(tmp, "raw.csv")
            command = [chassis, "simulate", MODEL, "--duration", "4", "--dt", "0.01",
                       "--rtol", "1e-10", "--at", HIDDEN, "--out", raw]
            for f in forces:
                command += ["--force", f]
            subprocess.run(command, check=True)
            with open(raw, newline="") as f:
                rows = list(csv.DictReader(f))
        with open(os.path.join(HERE, f"{name}.csv"), "w", newline="") as f:
            out = csv.writer(f, lineterminator="\n")
            out.writerow(KEEP)
            for row in rows:
                values = [row[k] for k in KEEP[:3]]
                for k in KEEP[3:]:
                    measured = float(row[k]) + rng.gauss(0.0, SIGMA)
                    values.append(f"{round(measured / RESOLUTION) * RESOLUTION:.3f}")
                out.writerow(values)


if __name__ == "__main__":
    main()
