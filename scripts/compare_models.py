#!/usr/bin/env python3
"""Compares models (mpos solve --json) with a reference model of a linear trace.

Usage: compare_models.py REFERENCE.json MODEL.json...
Per model: R² per DOF and in total, samples used, max |J − J_ref| and max |Jᵀ·S − I|, where S
(n x m) is the reference's forward-fit sensitivities ds/dr (signal_figures): how far the model's
Δr = Jᵀ·Δs is from the truth for small moves about the nominal pose. Standard library only.
"""
import json
import sys


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    ref = load(argv[1])
    dofs = ref["dof"]
    sens = {f["name"]: [f["sensitivity"][d] for d in dofs] for f in ref["signal_figures"]}
    jref = dict(zip(ref["signals"], ref["jacobian"]))
    for path in argv[2:]:
        model = load(path)
        if model["dof"] != dofs:
            sys.exit(f"{path}: DOFs {model['dof']} are not the reference's {dofs}")
        rows = dict(zip(model["signals"], model["jacobian"]))
        m = len(dofs)
        gain = max(
            abs(sum(rows[s][a] * sens[s][b] for s in rows) - (1.0 if a == b else 0.0))
            for a in range(m)
            for b in range(m)
        )
        dj = max(abs(rows[s][j] - jref[s][j]) for s in rows for j in range(m))
        r2 = " ".join(f"{r:.5f}" for r in model["r2"])
        print(f"{path}: R2 {r2} total {model['r2_total']:.5f}; used {model['samples_used']}; "
              f"max|J-Jref| {dj:.4f}; max|J^T S - I| {gain:.4f}")


if __name__ == "__main__":
    main(sys.argv)
