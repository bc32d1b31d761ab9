#!/usr/bin/env python3
"""mpos_plot.py: the figures of `mpos plot`, as PNG (matplotlib's Agg backend, no display).

  mpos_plot.py trace TRACE --out PNG [--meta JSON] [--dof X,Z] [--title T]
  mpos_plot.py run CYCLES --out PNG [--meta JSON] [--dof X,Y,Z] [--title T]
               [--tolerance-mm 0.01] [--tolerance-deg 0.001] [--actuation dr|sent|offset]
               [--faults FAULTS]

trace (the paper's Fig. 3): one panel per DOF that moves in the trace (mpos-trace v1), each
  signal's deviation s - s0 against that DOF's deviation r - r0, over the rows where the DOF
  moves. A row belongs to a DOF's move when the DOF's value differs from the previous row's; it
  is forward when the value grew and backward when it fell. The two directions get their own
  marker (pointing the way the robot moved) and shade, so the gap between them (hysteresis and
  sensor delay, section 4.2 of the paper) shows.

run (Figs. 6 and 7): from a cycles CSV of `mpos record`, against the time since its first row:
  the actuation of each controlled DOF (a DOF whose column is not all zero, or --dof), X Y Z
  (mm) and A B C (deg) in panels of their own, with the ±tolerance band around 0 for dr (the
  value the stop criterion tests); below, each signal's deviation Δs (samples whose state is not
  valid left out). Vertical lines mark state changes (grey, labelled), faults (red) and the
  events of --faults (red, dotted).

--meta writes JSON saying what was drawn: the rows read, the panels and the points of every
series (the tests compare them with the input).

Exit codes: 0 written; 2 the input cannot be plotted (why on stderr); 3 matplotlib is missing.
`mpos plot` checks its input before it runs this, so 2 is rare from there.
"""

import argparse
import csv
import json
import math
import os
import sys

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 3

DOFS = ["X", "Y", "Z", "A", "B", "C"]
ROTATIONAL = {"A", "B", "C"}
# mpos::rt::LoopState and mpos::rt::FaultCode, in code order (rt/stages correction.hpp).
STATE_NAMES = ["idle", "positioning", "tracking", "done", "fault", "training"]
FAULT_NAMES = ["none", "no_model", "signal_invalid", "not_finite", "step_limit", "rate_limit",
               "offset_limit", "timeout", "robot_lost", "unobservable", "no_robot_pose"]
MAX_MARKER_LABELS = 24


class InputError(Exception):
    """The input cannot be plotted; the message says where and why."""


def load_pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"mpos_plot: matplotlib is not available to {sys.executable} ({e}); "
              "on Debian: apt-get install python3-matplotlib", file=sys.stderr)
        sys.exit(EXIT_NO_MATPLOTLIB)
    return plt


def number(text, where):
    text = text.strip()
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{where}: '{text}' is not a number") from None


def finite_count(values):
    return sum(1 for v in values if math.isfinite(v))


def dof_unit(dof):
    return "deg" if dof in ROTATIONAL else "mm"


def lighter(colour, amount=0.55):
    """The colour blended towards white."""
    from matplotlib.colors import to_rgb
    r, g, b = to_rgb(colour)
    return (r + (1 - r) * amount, g + (1 - g) * amount, b + (1 - b) * amount)


def write_meta(path, meta):
    if path:
        with open(path, "w", encoding="utf-8") as f:
            json.dump(meta, f, indent=2)
            f.write("\n")


# ---------------------------------------------------------------------------------------------
# trace: Fig. 3


def parse_units(text):
    """'t: s; X, Y, Z: mm; signals: mm' -> {'t': 's', 'X': 'mm', ..., 'signals': 'mm'}."""
    units = {}
    for part in text.split(";"):
        keys, sep, unit = part.rpartition(":")
        if sep:
            for key in keys.split(","):
                if key.strip():
                    units[key.strip()] = unit.strip()
    return units


def read_trace(path):
    meta = {}
    header = None
    rows = []
    with open(path, newline="", encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            line = line.rstrip("\r\n")
            if line.startswith("#"):
                if header is None and ":" in line:
                    key, _, value = line[1:].partition(":")
                    meta.setdefault(key.strip(), value.strip())
                continue
            if not line.strip():
                continue
            fields = line.split(",")
            if header is None:
                header = [x.strip() for x in fields]
                continue
            if len(fields) != len(header):
                raise InputError(f"{path}:{lineno}: {len(fields)} fields, the header has "
                                 f"{len(header)}")
            rows.append([number(x, f"{path}:{lineno}") for x in fields])
    for key in ("dof", "signals", "nominal_r", "nominal_s"):
        if key not in meta:
            raise InputError(f"{path}: no '# {key}:' line (not an mpos-trace v1 file?)")
    if header is None:
        raise InputError(f"{path}: no header row")
    dofs = [x.strip() for x in meta["dof"].split(",")]
    signals = [x.strip() for x in meta["signals"].split(",")]
    r0 = [number(x, f"{path}: nominal_r") for x in meta["nominal_r"].split(",")]
    s0 = [number(x, f"{path}: nominal_s") for x in meta["nominal_s"].split(",")]
    if len(r0) != len(dofs) or len(s0) != len(signals):
        raise InputError(f"{path}: nominal_r / nominal_s do not match dof / signals")
    index = {name: i for i, name in enumerate(header)}
    missing = [n for n in dofs + signals if n not in index]
    if missing:
        raise InputError(f"{path}: header lacks {', '.join(missing)}")
    return {
        "dofs": dofs, "signals": signals, "r0": r0, "s0": s0,
        "units": parse_units(meta.get("units", "")),
        "r": {d: [row[index[d]] for row in rows] for d in dofs},
        "s": {s: [row[index[s]] for row in rows] for s in signals},
        "rows": len(rows),
    }


def move_directions(values):
    """Per row: +1 when the value grew since the previous row, -1 when it fell, 0 otherwise."""
    directions = [0] * len(values)
    for i in range(1, len(values)):
        if values[i] > values[i - 1]:
            directions[i] = 1
        elif values[i] < values[i - 1]:
            directions[i] = -1
    return directions


def line_fit(xs, ys):
    """Least-squares a, b of y = a x + b (a = 0 when x does not vary)."""
    n = len(xs)
    if n == 0:
        return 0.0, 0.0
    mx = sum(xs) / n
    my = sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    a = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
    return a, my - a * mx


def median(values):
    v = sorted(values)
    if not v:
        return math.nan
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else 0.5 * (v[mid - 1] + v[mid])


def plot_trace(args):
    trace = read_trace(args.input)
    dofs = trace["dofs"]
    if args.dof:
        wanted = [d.strip() for d in args.dof.split(",") if d.strip()]
        unknown = [d for d in wanted if d not in dofs]
        if unknown:
            raise InputError(f"{args.input}: the trace has no DOF {', '.join(unknown)}")
        dofs = wanted
    panels = []
    for d in dofs:
        directions = move_directions(trace["r"][d])
        if any(directions):
            panels.append((d, directions))
    if not panels:
        raise InputError(f"{args.input}: no DOF moves in the trace: nothing to plot")

    plt = load_pyplot()
    from matplotlib.lines import Line2D
    units = trace["units"]
    signal_unit = units.get("signals", "signal units")
    # Top row: Δs against Δr (Fig. 3). Bottom row: what is left of Δs after each signal's
    # straight line, where the gap between the forward and backward branches (the hysteresis)
    # is visible at its own scale.
    fig, axes = plt.subplots(2, len(panels), figsize=(5.4 * len(panels), 8.4), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 2]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    meta_panels = []
    for n, (d, directions) in enumerate(panels):
        ax = axes[0][n]
        rax = axes[1][n]
        j = trace["dofs"].index(d)
        dr = [v - trace["r0"][j] for v in trace["r"][d]]
        forward = [i for i, x in enumerate(directions) if x > 0]
        backward = [i for i, x in enumerate(directions) if x < 0]
        series = []
        handles = []
        for k, name in enumerate(trace["signals"]):
            colour = colours[k % len(colours)]
            ds = [v - trace["s0"][k] for v in trace["s"][name]]
            rows = [i for i in forward + backward if math.isfinite(ds[i])]
            a, b = line_fit([dr[i] for i in rows], [ds[i] for i in rows])
            counts = {}
            branch = {}
            for label, idx, marker, shade in (("forward", forward, ">", colour),
                                              ("backward", backward, "<", lighter(colour))):
                use = [i for i in idx if math.isfinite(ds[i])]
                xs = [dr[i] for i in use]
                ys = [ds[i] for i in use]
                residual = [y - (a * x + b) for x, y in zip(xs, ys)]
                ax.plot(xs, ys, linestyle="none", marker=marker, markersize=2.5, color=shade)
                rax.plot(xs, residual, linestyle="none", marker=marker, markersize=2.0,
                         color=shade)
                counts[label] = len(xs)
                branch[label] = median(residual)
            gap = branch["forward"] - branch["backward"]
            series.append({"signal": name, "forward": counts["forward"],
                           "backward": counts["backward"], "slope": a,
                           "hysteresis": gap if math.isfinite(gap) else None})
            handles.append(Line2D([], [], color=colour, linewidth=4,
                                  label=f"{name}: slope {a:.3g}, gap {abs(gap):.3g}"))
        handles += [Line2D([], [], color="0.2", marker=">", linestyle="none",
                           label=f"forward ({d} increasing)"),
                    Line2D([], [], color="0.7", marker="<", linestyle="none",
                           label=f"backward ({d} decreasing)")]
        unit = units.get(d, dof_unit(d))
        ax.set_xlabel(f"Δ{d} = {d} − {d}₀ [{unit}]")
        ax.set_ylabel(f"Δs = s − s₀ [{signal_unit}]")
        ax.set_title(f"{d} moved: {len(forward)} rows forward, {len(backward)} backward",
                     fontsize=9)
        rax.set_xlabel(f"Δ{d} [{unit}]")
        rax.set_ylabel(f"Δs − straight line [{signal_unit}]")
        rax.set_title("residual from each signal's line: forward/backward gap = hysteresis",
                      fontsize=8)
        for a_ in (ax, rax):
            a_.axhline(0.0, color="0.6", linewidth=0.6)
            a_.axvline(0.0, color="0.6", linewidth=0.6)
            a_.grid(True, linewidth=0.3)
        ax.legend(handles=handles, fontsize=7, loc="best")
        meta_panels.append({"dof": d, "unit": unit, "rows": len(forward) + len(backward),
                            "forward_rows": len(forward), "backward_rows": len(backward),
                            "series": series})
    title = args.title or (f"Training trace {os.path.basename(args.input)}: signal deviations "
                           "against the moved DOF (paper Fig. 3)")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(args.out, format="png", dpi=100)
    write_meta(args.meta, {"kind": "trace", "input": args.input, "rows": trace["rows"],
                           "dofs": trace["dofs"], "signals": trace["signals"],
                           "panels": meta_panels})


# ---------------------------------------------------------------------------------------------
# run: Figs. 6-7

FIXED_COLUMNS = (["ipoc", "t_ns", "packet_received_ns", "answer_sent_ns", "state", "fault",
                  "model_variant", "signals"] +
                 [p + d for p in ("dr_", "sent_", "offset_") for d in DOFS])
ACTUATION = {
    "dr": ("dr_", "Δr = Jᵀ·Δs"),
    "sent": ("sent_", "correction sent"),
    "offset": ("offset_", "total offset"),
}


def read_cycles(path):
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise InputError(f"{path}: empty file") from None
        if header[:len(FIXED_COLUMNS)] != FIXED_COLUMNS:
            raise InputError(f"{path}:1: not a cycles CSV of `mpos record`")
        columns = {name: [] for name in header}
        for fields in reader:
            if not fields:
                continue
            where = f"{path}:{reader.line_num}"
            if len(fields) != len(header):
                raise InputError(f"{where}: {len(fields)} fields, the header has {len(header)}")
            for name, text in zip(header, fields):
                columns[name].append(text)
    rows = len(columns["ipoc"])
    if rows == 0:
        raise InputError(f"{path}: no cycles: nothing to plot")
    signals = [n[3:] for n in header[len(FIXED_COLUMNS):] if n.startswith("ds_")]
    return header, columns, rows, signals


def read_fault_times(path):
    times = []
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames is None or "t_ns" not in reader.fieldnames:
            raise InputError(f"{path}:1: not a faults CSV of `mpos record --faults`")
        for row in reader:
            times.append((int(row["t_ns"]), row.get("code", ""), row.get("text", "")))
    return times


def code_name(names, code):
    return names[code] if 0 <= code < len(names) else f"#{code}"


def draw_markers(axes, markers, span):
    """Vertical lines on every panel; labels (merged when closer than 1% of the time span)
    along the top of the first one. markers: (t, colour, style, label), in time order."""
    for when, colour, style, _ in markers:
        for ax in axes:
            ax.axvline(when, color=colour, linestyle=style, linewidth=0.9, alpha=0.8)
    groups = []
    for when, colour, _, label in markers:
        if not label:
            continue
        if groups and when - groups[-1][0] <= 0.01 * span:
            if label not in groups[-1][2]:
                groups[-1][2].append(label)
            if colour == "tab:red":
                groups[-1][1] = colour
        else:
            groups.append([when, colour, [label]])
    for when, colour, labels in groups[:MAX_MARKER_LABELS]:
        axes[0].text(when, 0.98, " " + "; ".join(labels)[:60], rotation=90, va="top",
                     ha="right", fontsize=7, color=colour,
                     transform=axes[0].get_xaxis_transform())


def plot_run(args):
    header, columns, rows, signals = read_cycles(args.input)
    try:
        t_ns = [int(x) for x in columns["t_ns"]]
        states = [int(x) for x in columns["state"]]
        faults = [int(x) for x in columns["fault"]]
    except ValueError:
        raise InputError(f"{args.input}: t_ns, state and fault must be integers") from None
    t0 = t_ns[0]
    t = [(v - t0) * 1e-9 for v in t_ns]
    prefix, what = ACTUATION[args.actuation]
    actuation = {d: [number(x, f"{args.input}: {prefix}{d}") for x in columns[prefix + d]]
                 for d in DOFS}
    if args.dof:
        dofs = [d.strip() for d in args.dof.split(",") if d.strip()]
        unknown = [d for d in dofs if d not in DOFS]
        if unknown:
            raise InputError(f"--dof: unknown DOF {', '.join(unknown)} (X, Y, Z, A, B, C)")
    else:
        dofs = [d for d in DOFS if any(math.isfinite(v) and v != 0.0 for v in actuation[d])]
        if not dofs:
            dofs = ["X", "Y", "Z"]
    deviations = {}
    for name in signals:
        ds = [number(x, f"{args.input}: ds_{name}") for x in columns["ds_" + name]]
        state = columns.get("state_" + name, [])
        deviations[name] = [v if i < len(state) and state[i].strip() == "0" else math.nan
                            for i, v in enumerate(ds)]
    shown_signals = [n for n in signals if finite_count(deviations[n]) > 0]
    fault_events = read_fault_times(args.faults) if args.faults else []

    plt = load_pyplot()
    groups = [g for g in ([d for d in dofs if d not in ROTATIONAL],
                          [d for d in dofs if d in ROTATIONAL]) if g]
    # Per group of DOFs: the actuation, and for dr a panel zoomed to ±3 tolerances around the
    # target (where the stop criterion decides); then the signals.
    zoom = args.actuation == "dr"
    kinds = [(g, False) for g in groups]
    if zoom:
        kinds = [(g, z) for g in groups for z in (False, True)]
    ratios = [1.0 if z else 2.2 for _, z in kinds] + [2.2]
    fig, axes = plt.subplots(len(kinds) + 1, 1, sharex=True,
                             figsize=(11.5, 1.5 * sum(ratios) + 1.2), squeeze=False,
                             gridspec_kw={"height_ratios": ratios})
    axes = [a[0] for a in axes]
    legend = {"fontsize": 8, "loc": "upper left", "bbox_to_anchor": (1.005, 1.0)}
    for ax, (group, zoomed) in zip(axes, kinds):
        unit = dof_unit(group[0])
        tolerance = args.tolerance_deg if unit == "deg" else args.tolerance_mm
        if args.actuation == "dr":
            ax.axhspan(-tolerance, tolerance, color="tab:green", alpha=0.2, linewidth=0,
                       label=f"±{tolerance:g} {unit} tolerance")
        for d in group:
            ax.plot(t, actuation[d], linewidth=1.0, label=d)
        ax.axhline(0.0, color="0.5", linewidth=0.5)
        ax.grid(True, linewidth=0.3)
        if zoomed:
            ax.set_ylim(-3 * tolerance, 3 * tolerance)
            ax.set_ylabel(f"near 0 [{unit}]")
        else:
            ax.set_ylabel(f"{what} [{unit}]")
            ax.legend(**legend)
    axes[0].set_title(f"Actuation ({what}) per controlled DOF (paper Fig. 6)", fontsize=9)
    sig_ax = axes[-1]
    for name in shown_signals:
        sig_ax.plot(t, deviations[name], linewidth=1.0, label=name)
    sig_ax.axhline(0.0, color="0.5", linewidth=0.5)
    sig_ax.set_ylabel("Δs = s − s₀ [signal units]")
    sig_ax.set_xlabel("time since the first cycle [s]")
    sig_ax.set_title("Signal deviations Δs (paper Fig. 7); samples not valid are left out",
                     fontsize=9)
    sig_ax.grid(True, linewidth=0.3)
    if shown_signals:
        sig_ax.legend(**legend)
    else:
        sig_ax.text(0.5, 0.5, "no valid signal samples", transform=sig_ax.transAxes,
                    ha="center", va="center", color="0.4")

    markers = []
    state_changes = 0
    fault_markers = 0
    for i in range(1, rows):
        if states[i] != states[i - 1]:
            state_changes += 1
            markers.append((t[i], "0.35", "--", code_name(STATE_NAMES, states[i])))
        if faults[i] != 0 and faults[i] != faults[i - 1]:
            fault_markers += 1
            markers.append((t[i], "tab:red", "-", code_name(FAULT_NAMES, faults[i])))
    events_marked = 0
    for when, code, text in fault_events:
        x = (when - t0) * 1e-9
        if t[0] <= x <= t[-1]:
            events_marked += 1
            markers.append((x, "tab:red", ":", (text or f"fault {code}")))
    markers.sort(key=lambda m: m[0])
    draw_markers(axes, markers, max(t[-1] - t[0], 1e-9))

    title = args.title or (f"Positioning run {os.path.basename(args.input)}: {rows} cycles, "
                           f"{t[-1] - t[0]:.3g} s")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(args.out, format="png", dpi=110)
    write_meta(args.meta, {
        "kind": "run", "input": args.input, "rows": rows, "t_span_s": t[-1] - t[0],
        "actuation": args.actuation, "tolerance_mm": args.tolerance_mm,
        "tolerance_deg": args.tolerance_deg,
        "dofs": {d: finite_count(actuation[d]) for d in dofs},
        "signals": {n: finite_count(deviations[n]) for n in shown_signals},
        "state_changes": state_changes, "fault_markers": fault_markers,
        "fault_events": events_marked,
    })


def main():
    parser = argparse.ArgumentParser(description="The figures of `mpos plot`.")
    sub = parser.add_subparsers(dest="kind", required=True)
    for kind in ("trace", "run"):
        p = sub.add_parser(kind)
        p.add_argument("input")
        p.add_argument("--out", required=True)
        p.add_argument("--meta")
        p.add_argument("--dof")
        p.add_argument("--title")
        if kind == "run":
            p.add_argument("--tolerance-mm", type=float, default=0.01)
            p.add_argument("--tolerance-deg", type=float, default=0.001)
            p.add_argument("--actuation", choices=sorted(ACTUATION), default="dr")
            p.add_argument("--faults")
    args = parser.parse_args()
    try:
        if args.kind == "trace":
            plot_trace(args)
        else:
            plot_run(args)
    except InputError as e:
        print(f"mpos plot {args.kind}: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:
        print(f"mpos plot {args.kind}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
