#!/usr/bin/env python3
"""Issue 14's observability advisor against the simulated cell (scripts/advise_cell.py): X, Y,
Z, B trained with the Fig. 4 sensors leaves B poorly observable; `mpos advise` names B and a
sensor whose geometry sees it; that sensor added to the cell, a second training measures the R²
the advisor predicted from the first trace.

Usage: test_cell_advise.py BIN_DIR
"""
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
import advise_cell  # noqa: E402

# Predicted against measured R² per DOF: the prediction's noise is a draw like the training's.
R2_TOLERANCE = 0.002
SENSITIVITY_TOLERANCE = 0.05  # relative, of the new sensor's B row (the box is tilted a little)

problems = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        problems.append(what)


def b_per_degree(origin, direction):
    """What a point distance sensor reads per degree of B (rotation about Y at the TCP):
    −((p × d)·Y)·π/180, the reading growing as the tool backs away from the surface."""
    p, d = origin, direction
    cross_y = p[2] * d[0] - p[0] * d[2]
    return -cross_y * math.pi / 180


def main(bin_dir):
    with tempfile.TemporaryDirectory() as tmp:
        out = advise_cell.run(bin_dir, tmp)
    before, after = out["before"]["r2"], out["after"]["r2"]
    check(before["B"] < 0.9 and not out["before"]["activated"],
          f"four sensors: B poorly observable (R² {before['B']:.5f}), model not activated")
    check(all(before[d] > 0.99 for d in "XYZ"), f"four sensors: X, Y, Z above 0.99: {before}")
    dofs = [a["dof"] for a in out["advice"]]
    check(dofs == ["B"], f"the advice is for B alone: {dofs}")
    s = out["advice"][0]["suggestions"][0]["sensor"]
    seen = b_per_degree(s["origin"], s["direction"])
    check(abs(seen) >= 1.0, f"the suggested sensor {s['spec']} sees B by kinematics: "
          f"{seen:+.3f} mm/deg")
    check(after["B"] >= 0.99 and out["after"]["activated"],
          f"with {out['sensor']}: B observable (R² {after['B']:.5f}), model activated")
    for d in advise_cell.DOFS:
        p, m = out["predicted_r2"][d], after[d]
        check(abs(p - m) <= R2_TOLERANCE, f"{d}: predicted R² {p:.5f}, measured {m:.5f}")
    g_p, g_m = out["predicted_sensitivity"]["B"], out["after"]["sensitivity"]["B"]
    check(abs(g_m - g_p) <= SENSITIVITY_TOLERANCE * abs(g_p),
          f"ds5/dB predicted {g_p:+.4f}, measured {g_m:+.4f} mm/deg")
    if problems:
        print(f"{len(problems)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
