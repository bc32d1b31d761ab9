#!/usr/bin/env python3
"""The dead time a training measures and the lag when tracking a moving part, on the simulated
cell: the figures issue 11 asks for before and after a change to the RT pipeline.

  measure_dead_time.py BIN_DIR [--sensors rsi|udp] [--cycle-ms 12] [--speed-mm-s 1]

Trains X, Y, Z; prints the robot response the training fitted (delay in cycles, lag in ms);
then tracks a part moving along X at the given speed for 3 s and prints the true error in X
over the last 2 s (mean and worst). Each cycle of dead time costs speed × cycle of lag.
"""
import argparse
import json
import os
import statistics
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cell_harness import Cell  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bin_dir")
    ap.add_argument("--sensors", default="rsi", choices=["rsi", "udp"])
    ap.add_argument("--cycle-ms", type=int, default=12)
    ap.add_argument("--speed-mm-s", type=float, default=1.0)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cell = Cell(a.bin_dir, tmp, cycle_ms=a.cycle_ms, training_dofs=("X", "Y", "Z"),
                    sensors=a.sensors)
        try:
            cell.start()
            out, training = cell.train()
            if out.returncode != 0:
                print("training failed:", out.stdout, out.stderr)
                return 1
            with open(training["model"]) as f:
                response = json.load(f)["response"]
            print(f"sensors {a.sensors}, {a.cycle_ms} ms: the training measured a robot dead time "
                  f"of {response['delay_cycles']} cycles and a lag of {response['lag_s'] * 1e3:.1f} ms")
            x0, y0, z0 = 1.0, -1.0, 0.5
            cell.cell("part", x0, y0, z0, 0, 0, 0)
            cell.mpos("track")
            time.sleep(1.5)
            errors = []
            start = time.time()
            while time.time() - start < 3.0:
                t = time.time() - start
                cell.cell("part", x0 + a.speed_mm_s * t, y0, z0, 0, 0, 0)
                if t > 1.0:
                    errors.append(cell.cell("status")["true_error"]["X"])
                time.sleep(0.005)
            st = cell.status()
            cell.mpos("stop")
            if st["state"] != "tracking":
                print(f"mposd stopped tracking: state {st['state']}, fault {st['fault']} "
                      f"{st.get('fault_detail', '')}")
                for log in ("mposd.log", "cellsim.log"):
                    with open(os.path.join(tmp, log)) as f:
                        print(f"--- {log}, last lines:\n" + "".join(f.readlines()[-8:]))
            print(f"tracking at {a.speed_mm_s} mm/s: true error X over the last 2 s mean "
                  f"{statistics.mean(errors):+.4f} mm, worst {max(map(abs, errors)):.4f} mm "
                  f"({len(errors)} samples); one cycle of dead time is "
                  f"{a.speed_mm_s * a.cycle_ms / 1000:.4f} mm")
        finally:
            cell.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
