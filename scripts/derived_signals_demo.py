"""Derived signals on the simulated cell (the paper's evaluation step, Fig. 2): s1 and s4 both
look at the box's +Y face, 130 mm apart along X, so each alone reads a mix of Y and the yaw A.
Trained four times on X, Y, Z, A, with the per-DOF R² of each solve:

  all_raw       s1..s4 in the model (the reference)
  one_sensor    s4 `model: false`: one sensor on the +Y face (s1), with s2, s3
  raw_out       s1, s4 measured but `model: false`: the model has s2, s3 only
  derived       as raw_out, plus y_face (line_offset) and yaw (line_angle) fitted through s1, s4
  raw_and_derived  s1..s4 and the two derived signals, all in the model

In the linear least-squares J a derived signal that is a (nearly) linear function of model
signals adds no information: raw_and_derived can only match all_raw. A derived signal matters
where its inputs are not model signals: raw_out against derived.

    python3 scripts/derived_signals_demo.py build/bin [case…]   # prints the figures as JSON
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cell_harness import Cell  # noqa: E402

DOFS = ("X", "Y", "Z", "A")
# The sensors' X positions in the tool frame (drivers/sim cell_geometry.cpp, paper_fig4).
DERIVED = ("{name: y_face, source: derived, op: line_offset, inputs: [s1, s4], "
           "positions: [-20, -150]}\n"
           "{name: yaw, source: derived, op: line_angle, inputs: [s1, s4], "
           "positions: [-20, -150]}\n")
CASES = {
    "all_raw": {},
    "one_sensor": {"raw_signals": ("s4",)},
    "raw_out": {"raw_signals": ("s1", "s4")},
    "derived": {"raw_signals": ("s1", "s4"), "derived_yaml": DERIVED},
    "raw_and_derived": {"derived_yaml": DERIVED},
}


def train_case(bin_dir, name, options):
    with tempfile.TemporaryDirectory(prefix=f"mpos-derived-{name}-") as tmp:
        cell = Cell(bin_dir, tmp, cycle_ms=12, training_dofs=DOFS, **options)
        try:
            cell.start()
            _, t = cell.train(force=False)
        finally:
            cell.stop()
    if t.get("state") != "done":
        raise RuntimeError(f"{name}: training {t}")
    return {"signals": t["signals"], "r2": t["r2"], "acceptable": t["acceptable"],
            "verdict": t["verdict"]}


def main():
    bin_dir = sys.argv[1] if len(sys.argv) > 1 else "build/bin"
    names = sys.argv[2:] or list(CASES)
    out = {}
    for name in names:
        options = CASES[name]
        out[name] = train_case(bin_dir, name, options)
        r2 = ", ".join(f"{d} {out[name]['r2'].get(d) or float('nan'):.5f}" for d in DOFS)
        print(f"{name:16} [{', '.join(out[name]['signals'])}]: R² {r2}", file=sys.stderr)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
