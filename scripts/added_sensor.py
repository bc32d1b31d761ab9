"""The paper's future works 5.2 on the simulated cell: a sensor added after the training, learnt
from the control trace and accepted; a sensor then killed that only the added one can replace;
and a replaced sensor whose zero differs, re-taught. Each against the method without it, in
one run. Used by the demo (scripts/demo_cell.py) and the acceptance test (tests/e2e/test_cell.py).

    python3 scripts/added_sensor.py build/bin [runs]     # prints the figures as JSON
"""
import json
import math
import os
import random
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cell_harness import Cell  # noqa: E402

DOFS = ("X", "Y", "Z", "A")


def worst_true_error(program):
    e = program.get("true_error") or {}
    return max(abs(e.get(d, math.inf)) for d in ("X", "Y", "Z"))


def outcome(program):
    """What the robot program's positioning came to, and the true error then."""
    return {"state": program.get("state"), "reason": program.get("reason"),
            "cycles": program.get("cycles", 0), "seconds": program.get("seconds", 0.0),
            "true_error_mm": worst_true_error(program)}


def weights_of(model_reply, signal):
    for a in model_reply.get("added", []):
        if a["signal"] == signal:
            return a
    return None


def relative_difference(a, b):
    """|a − b| / |b| over the DOFs' weights."""
    num = math.sqrt(sum((a[d] - b[d]) ** 2 for d in b))
    return num / math.sqrt(sum(b[d] ** 2 for d in b))


def row_of(model, signal):
    """The signal's row of a model's J (a model file or `mpos solve --json`), by DOF."""
    i = model["signals"].index(signal)
    return dict(zip(model["dof"], model["jacobian"][i]))


def sensitivity_of(model, signal):
    """The signal's forward row ∂s/∂r in a model file, by DOF."""
    for f in model["signal_figures"]:
        if f["name"] == signal:
            return dict(f["sensitivity"])
    raise KeyError(signal)


def solve_without(cell, trace, signal):
    """The model solved from `trace` with `signal` dropped (mpos solve --drop)."""
    out = cell.run_mpos("solve", "--trace", trace, "--drop", signal, "--json")
    return json.loads(out)


def run(bin_dir, tmp, runs=10, seed=5, log=print):
    rnd = random.Random(seed)
    out = {"runs": []}
    cell = Cell(bin_dir, tmp, cycle_ms=12, mode="relative", training_dofs=DOFS,
                cellsim_args=["--added-sensor"], signal_count=4)
    cell.start()
    try:
        _, t4 = cell.train()
        if not t4.get("activated"):
            raise RuntimeError(f"the four-signal training was not activated: {t4}")
        out["trained_signals"] = t4["signals"]
        log(f"trained with {', '.join(t4['signals'])}: R² {t4['r2_total']:.5f}")

        def part():
            return (rnd.uniform(-2.5, 2.5), rnd.uniform(-2.5, 2.5), rnd.uniform(-2, 2),
                    rnd.uniform(-0.3, 0.3), 0, 0)

        # Without the added signal: s3 dead, X is seen only by s1's tenth of it.
        s = cell.position(part(), kill=("s3", "dead"))
        out["s3_dead_without"] = outcome(s["program"])
        log(f"s3 dead, four-signal model: {out['s3_dead_without']}")
        cell.cell("fault", "s3", "ok")

        # The integrator adds s5 to the configuration; mposd starts on the old model.
        cell.restart_mposd(signal_count=5, model=t4["model"])
        for i in range(runs):
            s = cell.position(part())
            m = json.loads(cell.mpos("model").stdout)
            a = weights_of(m, "s5")
            offered = (a or {}).get("offered") or {}
            out["runs"].append({"run": i + 1, "samples": a["samples"], "state": a["state"],
                                "verdict": a.get("verdict", ""), "r2": a["r2"],
                                "sensitivity": a["sensitivity"],
                                "weights": offered.get("weights"),
                                "true_error_mm": worst_true_error(s["program"])})
            log(f"run {i + 1}: s5 {a['state']} ({a.get('verdict', '')}), {a['samples']} "
                f"samples, R² {a['r2']:.4f}, ds/dr {a['sensitivity']}")

        accepted = cell.mpos("model", "accept", "s5", check=False)
        out["accept"] = (accepted.stdout + accepted.stderr).strip()
        log(out["accept"])
        accepted_model = json.loads(cell.mpos("model").stdout)
        accepted_trace = accepted_model.get("source_trace", "")

        # With the accepted model: s3 dead again; s5 stands in for it.
        s = cell.position(part(), kill=("s3", "dead"))
        out["s3_dead_with_s5"] = outcome(s["program"])
        log(f"s3 dead, model with the added s5: {out['s3_dead_with_s5']}")
        cell.cell("fault", "s3", "ok")

        # A replaced s3 whose zero is 1 mm off: without and with the re-teach.
        cell.cell("zero", "s3", 1.0)
        s = cell.position(part())
        out["replaced_without_reteach"] = outcome(s["program"])
        r = cell.mpos("model", "reteach", "s3", check=False)
        out["reteach"] = (r.stdout + r.stderr).strip()
        s = cell.position(part())
        out["replaced_with_reteach"] = outcome(s["program"])
        log(f"s3 replaced (+1 mm zero): without re-teach {out['replaced_without_reteach']}, "
            f"with {out['replaced_with_reteach']}; {out['reteach']}")
        cell.cell("zero", "s3", 0.0)

        # The reference: two full retrainings with all five signals. Compared: the forward row
        # (what is learnt), the weight of s5 in the model without s3 (where it stands in for
        # s3: 4 signals for 4 DOFs, a well-posed J), and its row of the full J (with one
        # signal more than DOFs, one direction of signal space is at the noise level, so this
        # row differs between two retrainings too: its spread is the yardstick).
        refs = []
        for _ in range(2):
            _, t5 = cell.train()
            with open(t5["model"]) as f:
                model5 = json.load(f)
            refs.append({"sensitivity": sensitivity_of(model5, "s5"),
                         "weights": row_of(model5, "s5"),
                         "without_s3": row_of(solve_without(cell, t5["trace"], "s3"), "s5")})
        out["retrained"] = refs

        def mean_of(key):
            return {d: (refs[0][key][d] + refs[1][key][d]) / 2 for d in DOFS}
        out["retrain_to_retrain"] = {k: relative_difference(refs[0][k], refs[1][k])
                                     for k in ("sensitivity", "weights", "without_s3")}
        for r in out["runs"]:
            r["sensitivity_vs_retraining"] = relative_difference(r["sensitivity"],
                                                                 mean_of("sensitivity"))
            r["weights_vs_retraining"] = (relative_difference(r["weights"], mean_of("weights"))
                                          if r["weights"] else None)
        if accepted_trace and "-with-s5" in accepted_trace:
            learnt = row_of(solve_without(cell, accepted_trace, "s3"), "s5")
            out["without_s3_learnt"] = learnt
            out["without_s3_vs_retraining"] = relative_difference(learnt, mean_of("without_s3"))
        within = [r["run"] for r in out["runs"] if r["sensitivity_vs_retraining"] <= 0.05]
        out["first_run_within_5pct"] = within[0] if within else None
        log("retraining vs retraining: " + ", ".join(
            f"{k} {100 * v:.1f} %" for k, v in out["retrain_to_retrain"].items()))
        log("learnt ds/dr vs the retrainings' mean per run: " + ", ".join(
            f"{r['run']}: {100 * r['sensitivity_vs_retraining']:.1f} %" for r in out["runs"]))
        log("learnt J row vs the retrainings' mean per run: " + ", ".join(
            f"{r['run']}: {100 * r['weights_vs_retraining']:.1f} %" for r in out["runs"]
            if r["weights_vs_retraining"] is not None))
        if "without_s3_vs_retraining" in out:
            log(f"s5's weight without s3, accepted vs retrained: "
                f"{100 * out['without_s3_vs_retraining']:.2f} %")
    finally:
        cell.stop()
    return out


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        result = run(sys.argv[1], tmp, int(sys.argv[2]) if len(sys.argv) > 2 else 10,
                     log=lambda line: print(line, file=sys.stderr))
        print(json.dumps(result, indent=2))
