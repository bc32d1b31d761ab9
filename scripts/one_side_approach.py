"""The one-side approach (issue 14, part 2) on the simulated cell: after each positioning a
process force pushes the tool (-X, +Y, -Z) across the robot's 0.15 mm play, as a press-fit or a
screwdriver would. The same random parts are positioned without the approach and then with it
(controller.approach: [+X, -Y, +Z], the last motion against the force), on one trained cell in
one run. For each: the true error when positioning ends, and under the force.

    python3 scripts/one_side_approach.py build/bin [RUNS]   # a table, then the figures as JSON
"""
import json
import os
import random
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cell_harness import Cell  # noqa: E402

FORCE = "-X,+Y,-Z"
APPROACH = "[+X, -Y, +Z]"


def outcome(program):
    return {"state": program["state"], "seconds": program["seconds"],
            "true_error_mm": program["true_error_max_mm"],
            "loaded_error_mm": program["loaded_error_max_mm"]}


def summary(rows):
    done = [r for r in rows if r["state"] == "done"]
    if not done:
        return {"done": 0, "runs": len(rows)}
    return {"done": len(done), "runs": len(rows),
            "true_error_max_mm": max(r["true_error_mm"] for r in done),
            "loaded_error_max_mm": max(r["loaded_error_mm"] for r in done),
            "loaded_error_mean_mm": sum(r["loaded_error_mm"] for r in done) / len(done),
            "seconds_mean": sum(r["seconds"] for r in done) / len(done)}


def run(bin_dir, tmp, runs=8, log=print):
    cell = Cell(bin_dir, tmp, cycle_ms=12, training_dofs=("X", "Y", "Z"),
                cellsim_args=[f"--process-force={FORCE}"])
    cell.start()
    rnd = random.Random(14)
    parts = [(rnd.uniform(-2.5, 2.5), rnd.uniform(-2.5, 2.5), rnd.uniform(-2, 2), 0, 0, 0)
             for _ in range(runs)]
    out = {"force": FORCE, "approach": APPROACH, "without": [], "with": []}
    try:
        _, t = cell.train()
        if not t.get("activated"):
            raise RuntimeError(f"training not activated: {t}")
        out["backlash_mm"] = (t.get("alignment") or {}).get("backlash")
        for key in ("without", "with"):
            if key == "with":
                cell.controller = f"predictive, approach: {APPROACH}"
                cell.restart_mposd(model=t["model"])
            for i, part in enumerate(parts):
                r = outcome(cell.position(part)["program"])
                out[key].append(r)
                log(f"{key:7s} approach, part {i + 1}: {r['state']}, true error "
                    f"{r['true_error_mm']:.4f} mm, under the force {r['loaded_error_mm']:.4f} mm, "
                    f"{r['seconds']:.2f} s")
        for key in ("without", "with"):
            out[key + "_summary"] = summary(out[key])
            s = out[key + "_summary"]
            log(f"{key:7s}: {s['done']}/{s['runs']} done; true error max "
                f"{s.get('true_error_max_mm', float('nan')):.4f} mm; under the force max "
                f"{s.get('loaded_error_max_mm', float('nan')):.4f}, mean "
                f"{s.get('loaded_error_mean_mm', float('nan')):.4f} mm; "
                f"{s.get('seconds_mean', float('nan')):.2f} s per positioning")
    finally:
        cell.stop()
    return out


def main():
    bin_dir = sys.argv[1] if len(sys.argv) > 1 else "build/bin"
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 8
    with tempfile.TemporaryDirectory() as tmp:
        out = run(bin_dir, tmp, runs)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
