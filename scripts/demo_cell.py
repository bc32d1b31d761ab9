#!/usr/bin/env python3
"""The main job's simulated cell, end to end: mposd against mpos-cellsim over loopback.

Trains on the paper's Fig. 4 cell, positions new parts through the robot program's RSI tags,
kills sensors in the middle of a positioning, and prints a summary table.
Usage: demo_cell.py BIN_DIR OUT_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from cell_harness import Cell  # noqa: E402
import added_sensor  # noqa: E402

rows = []


def line(title):
    print(f"\n=== {title} ===", flush=True)


def show_position(label, program):
    e = program["true_error"]
    worst = max(abs(e[d]) for d in "XYZ")
    print(f"{label}: {program['state']} after {program['cycles']} cycles "
          f"({program['seconds']:.3f} s); true error X {e['X']:+.4f}  Y {e['Y']:+.4f}  "
          f"Z {e['Z']:+.4f} mm  A {e['A']:+.4f} deg", flush=True)
    rows.append((label, program["state"], program["cycles"], program["seconds"], worst))


def plots(bin_dir, out, trace):
    line("Plots (paper Figs. 3 and 6-7)")
    for args in (["trace", trace, "--out", os.path.join(out, "fig3-trace.png")],
                 ["run", os.path.join(out, "run.csv"), "--tolerance-deg", "0.01", "--out",
                  os.path.join(out, "fig6-run.png")]):
        r = subprocess.run([f"{bin_dir}/mpos", "plot"] + args, capture_output=True, text=True)
        print((r.stdout + r.stderr).strip() or f"mpos plot {args[0]}: exit {r.returncode}")


def main():
    bin_dir, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    started = time.time()

    line("Training X, Y, Z and A (rotation about Z) through RSI at 12 ms (paper 4.2)")
    tmp = os.path.join(out, "xyza")
    os.makedirs(tmp)
    cell = Cell(bin_dir, tmp, cycle_ms=12)
    cell.start()
    try:
        result, t = cell.train()
        print(result.stdout, end="")
        if t.get("state") != "done":
            raise SystemExit(f"training failed: {t}")
        trace = t.get("trace")
        for n, part in enumerate([(3.0, -2.0, 1.5, 0.3, 0, 0), (-4.5, 3.5, -2.0, -0.5, 0, 0)]):
            line(f"A new part, off by {part[:3]} mm and {part[3]} deg: positioning")
            recorder = cell.record(3.0, os.path.join(out, "run.csv")) if n == 0 else None
            time.sleep(0.5 if recorder else 0)  # let the recorder find mposd on DDS
            show_position(f"part {part[:4]}", cell.position(part)["program"])
            if recorder:
                print(recorder.communicate()[0].strip())
        plots(bin_dir, out, trace)
        c = cell.cell("status")["counters"]
        print(f"robot side: {c['packets']} packets, {c['late']} late answers, "
              f"largest step {cell.cell('status')['max_step']}")
    finally:
        cell.stop()

    line("Sensor failure: X, Y, Z from four signals (one spare), 4 ms, absolute mode")
    tmp = os.path.join(out, "xyz")
    os.makedirs(tmp)
    cell = Cell(bin_dir, tmp, cycle_ms=4, mode="absolute",
                training_dofs=("X", "Y", "Z"))
    cell.start()
    try:
        result, t = cell.train()
        print(f"trained: R² {t.get('r2')} (total {t.get('r2_total', 0):.5f})")
        show_position("part (2, -1, 1)", cell.position((2, -1, 1, 0, 0, 0))["program"])
        s = cell.position((-3, 2, 2.5, 0, 0, 0), kill=("s4", "dead"))
        show_position("s4 dies mid-positioning", s["program"])
        killed = next(x["fault_since_ipoc"] for x in s["sensors"] if x["name"] == "s4")
        switch = [h for h in cell.status()["history"] if h.get("event") == "model_switch"
                  and h.get("variant") == "without s4" and h["ipoc"] >= killed]
        if switch:
            print(f"s4 died at IPOC {killed}; mposd switched to '{switch[0]['variant']}' at IPOC "
                  f"{switch[0]['ipoc']} ({(switch[0]['ipoc'] - killed) // 4} cycles later; the "
                  f"switch is in the compute step that first sees the loss)")
        s = cell.position((1, 1, -1, 0, 0, 0), kill=("s1", "nan"))
        st = cell.status()
        print(f"s1 lost too: the robot program ended in '{s['program']['state']}'; mposd: fault "
              f"{st['fault']} — the remaining signals cannot see {st.get('fault_dof')}; "
              f"corrections held")
        lost = next(x["fault_since_ipoc"] for x in s["sensors"] if x["name"] == "s1")
        resolve = [h for h in st["history"] if h.get("event") == "re_solve" and h["ipoc"] >= lost]
        fault = [h for h in st["history"] if h.get("event") == "fault" and h["ipoc"] >= lost]
        if resolve and fault:
            print(f"s1 lost at IPOC {lost}; re-solved without s1 and s4 at IPOC "
                  f"{resolve[0]['ipoc']}; fault at IPOC {fault[0]['ipoc']} "
                  f"({(fault[0]['ipoc'] - resolve[0]['ipoc']) // 4} cycles after the re-solve)")
        rows.append(("s1 lost too (Y blind)", s["program"]["state"], s["program"]["cycles"],
                     s["program"]["seconds"], float("nan")))
    finally:
        cell.stop()

    line("A sensor added without a training, and a replaced one re-taught (paper 5.2)")
    print("12 ms: trained with s1..s4; s5 added to the configuration; mposd learns it from ten\n"
          "ordinary positionings (the control trace), `mpos model accept s5`; then s3 killed;\n"
          "then s3 replaced by one whose zero is 1 mm off, with and without `mpos model reteach`.")
    added_dir = os.path.join(out, "added_sensor")
    os.makedirs(added_dir, exist_ok=True)
    r = added_sensor.run(bin_dir, added_dir, runs=10, log=print)
    for label, key in (("s3 dead, 4-signal model", "s3_dead_without"),
                       ("s3 dead, s5 accepted", "s3_dead_with_s5"),
                       ("s3 replaced +1 mm, no re-teach", "replaced_without_reteach"),
                       ("s3 replaced +1 mm, re-taught", "replaced_with_reteach")):
        o = r[key]
        worst = o["true_error_mm"] if o["state"] == "done" else float("nan")
        rows.append((label, o["state"], o["cycles"], o["seconds"], worst))

    line("Summary")
    print(f"{'run':34} {'result':8} {'cycles':>7} {'seconds':>8} {'true error (mm)':>16}")
    for label, state, cycles, seconds, worst in rows:
        print(f"{label:34} {state:8} {cycles:7d} {seconds:8.3f} {worst:16.4f}")
    print(f"\n(whole demo {time.time() - started:.0f} s; logs, traces, models and per-cycle CSVs "
          f"under {out})")


if __name__ == "__main__":
    main()
