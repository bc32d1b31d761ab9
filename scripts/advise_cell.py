"""The observability advisor checked on the simulated cell (issue 14): a training of X, Y, Z, B
with the Fig. 4 sensors (B poorly observable, paper eq. 17), `mpos advise` on its trace, the
suggested sensor added to the cell (mpos-cellsim --extra-sensor) and a second training with it;
the R² per DOF predicted from the first trace against the one the second training measures.
Used by the acceptance test (tests/e2e/test_cell_advise.py).

    python3 scripts/advise_cell.py build/bin     # prints the figures as JSON
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cell_harness import Cell  # noqa: E402

DOFS = ("X", "Y", "Z", "B")
# The advice leaves the sensor's place along its beam free (it does not change what the sensor
# sees); on this cell the sensors stand 100 mm out from the TCP along their beams (s3 at X = 100
# looks back at the box's +X face, about 30 mm beyond the TCP), in range of the surface.
STANDOFF_MM = 100.0


def advise(cell, trace, *sensors):
    args = ["advise", "--trace", trace, "--json"]
    for s in sensors:
        args += ["--sensor", s]
    return json.loads(cell.run_mpos(*args))


def mounted(suggestion, name):
    """The suggested sensor as mounted: its offset from the TCP, moved back along the beam."""
    s = suggestion["sensor"]
    origin = [p - STANDOFF_MM * d for p, d in zip(s["origin"], s["direction"])]

    def three(v):
        return ",".join(f"{x + 0.0:g}" for x in v)
    return f"{name}:{three(origin)}:{three(s['direction'])}:{s['noise_sigma']:g}"


def train(bin_dir, tmp, signal_count, cellsim_args=()):
    os.makedirs(tmp, exist_ok=True)
    cell = Cell(bin_dir, tmp, cycle_ms=12, mode="relative", training_dofs=DOFS,
                cellsim_args=list(cellsim_args), signal_count=signal_count)
    cell.start()
    try:
        _, training = cell.train()
    finally:
        cell.stop()
    if training.get("state") != "done":
        raise RuntimeError(f"the training did not finish: {training}")
    return cell, training


def run(bin_dir, tmp, log=print):
    out = {}
    cell, before = train(bin_dir, os.path.join(tmp, "four"), 4)
    out["before"] = {"signals": before["signals"], "r2": before["r2"],
                     "activated": before.get("activated")}
    log(f"trained {', '.join(DOFS)} with {', '.join(before['signals'])}: R² {before['r2']}")

    advice = advise(cell, before["trace"])
    out["advice"] = advice["advice"]
    b = next((a for a in advice["advice"] if a["dof"] == "B"), None)
    if b is None or not b["suggestions"]:
        raise RuntimeError(f"no advice for B: {advice}")
    suggestion = b["suggestions"][0]
    log(f"advice: B: {b['diagnosis']}. Fix: {suggestion['text']}")

    spec = mounted(suggestion, "s5")
    out["sensor"] = spec
    predicted = advise(cell, before["trace"], spec)["predictions"][0]
    out["predicted_r2"] = predicted["r2"]
    out["predicted_sensitivity"] = predicted["sensitivity"]
    log(f"predicted with {spec}: R² {predicted['r2']}")

    _, after = train(bin_dir, os.path.join(tmp, "five"), 5, ["--extra-sensor", spec])
    with open(after["model"]) as f:
        model = json.load(f)
    out["after"] = {"signals": after["signals"], "r2": after["r2"],
                    "activated": after.get("activated"),
                    "sensitivity": next(dict(s["sensitivity"]) for s in model["signal_figures"]
                                        if s["name"] == "s5")}
    log(f"trained with s5 added: R² {after['r2']}, ds5/dr {out['after']['sensitivity']}")
    return out


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        result = run(sys.argv[1], tmp, log=lambda line: print(line, file=sys.stderr))
        print(json.dumps(result, indent=2))
