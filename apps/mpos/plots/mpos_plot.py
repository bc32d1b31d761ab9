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

The script reads its inputs itself, by the rules mpos writes them with (training/csv.hpp,
mpos/text/number_text.hpp, training/trace.hpp): '#' lines are comments (in a trace, metadata
before the header row, and the `# end: N rows` trailer after the data, whose N must match),
then the header row, then one record per line with RFC 4180 quotes. What is wrong is said as
file:line[:column] on stderr.

Exit codes: 0 written; 2 the input cannot be plotted (why on stderr); 3 matplotlib is missing.
"""

import argparse
import csv
import json
import math
import os
import re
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


def located(path, line, column=0):
    """file:line[:column], as mpos's C++ readers locate errors."""
    return f"{path}:{line}:{column}" if column else f"{path}:{line}"


BLANKS = " \t\r\n"
DECIMAL = re.compile(r"-?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
SPECIAL = {"nan", "-nan", "inf", "-inf", "infinity", "-infinity"}


def parse_number(text):
    """mpos's number rule (mpos/text/number_text.hpp): the whole text after trimming blanks and
    one leading '+', a decimal number (no hex, no '_') or nan / inf / infinity in any case;
    None for anything else and for a value beyond double's range (also one that would read as
    0, such as 1e-400)."""
    t = text.strip(BLANKS)
    if len(t) > 1 and t[0] == "+" and t[1] not in "+-":
        t = t[1:]
    if t.lower() in SPECIAL:
        return float(t)
    if not DECIMAL.match(t):
        return None
    value = float(t)
    mantissa = re.split("[eE]", t)[0]
    if math.isinf(value) or (value == 0.0 and any(c in "123456789" for c in mantissa)):
        return None
    return value


def number(text, where):
    """A value of a data row: empty is NaN (an invalid sample)."""
    if text.strip(BLANKS) == "":
        return math.nan
    value = parse_number(text)
    if value is None:
        raise InputError(f"{where}: '{text.strip(BLANKS)}' is not a number")
    return value


def read_lines(path):
    """The file's lines without their LF or CRLF, numbered from 1 (a final line break ends the
    last line). A byte-order mark, a NUL byte or text that is not UTF-8 is an error."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from None
    if data.startswith(b"\xef\xbb\xbf"):
        raise InputError(f"{located(path, 1, 1)}: UTF-8 byte-order mark: save the file without BOM")
    if data.startswith(b"\xff\xfe") or data.startswith(b"\xfe\xff"):
        raise InputError(f"{located(path, 1, 1)}: UTF-16 byte-order mark: save the file as UTF-8 "
                         "without BOM")
    nul = data.find(b"\0")
    if nul >= 0:
        where = located(path, data.count(b"\n", 0, nul) + 1, nul - data.rfind(b"\n", 0, nul))
        raise InputError(f"{where}: NUL byte: not a text file (a damaged or binary file?)")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise InputError(f"{located(path, line)}: not UTF-8 text") from None
    lines = text.split("\n")
    if text.endswith("\n"):
        lines.pop()
    return [(n, line[:-1] if line.endswith("\r") else line) for n, line in enumerate(lines, 1)]


def split_fields(line, path, lineno, first_column=1):
    """One line's fields as (text, column), by mpos's CSV rule (training/csv.hpp): commas
    between fields; a field that starts with a quote runs to its closing quote, "" inside
    standing for one quote, and only a comma or the end of the line may follow it."""
    fields = []
    i = 0
    while True:
        column = first_column + i
        if i < len(line) and line[i] == '"':
            i += 1
            text = []
            while True:
                quote = line.find('"', i)
                if quote < 0:
                    raise InputError(f"{located(path, lineno, column)}: the quote that opens this "
                                     "field is not closed on its line")
                if line.startswith('""', quote):
                    text.append(line[i:quote + 1])
                    i = quote + 2
                    continue
                text.append(line[i:quote])
                i = quote + 1
                break
            if i < len(line) and line[i] != ",":
                raise InputError(f"{located(path, lineno, first_column + i)}: text after the "
                                 f"closing quote of the field at column {column} (expected ',' "
                                 "or the end of the line)")
            fields.append(("".join(text), column))
        else:
            comma = line.find(",", i)
            end = len(line) if comma < 0 else comma
            quote = line.find('"', i, end)
            if quote >= 0:
                raise InputError(f"{located(path, lineno, first_column + quote)}: a quote inside "
                                 "an unquoted field (put the whole field in quotes and write the "
                                 'quote as "")')
            fields.append((line[i:end], column))
            i = end
        if i >= len(line):
            return fields
        i += 1


END_LINE = re.compile(r"#\s*end:\s*(.*)\Z")


def check_end_line(path, lineno, line, rows, what="file"):
    """`# end: N rows`, N the number of data rows above it."""
    value = END_LINE.match(line)
    m = re.fullmatch(r"([0-9]+) rows", value.group(1).strip(BLANKS))
    if not m:
        raise InputError(f"{located(path, lineno, 1)}: the end line is incomplete or malformed "
                         f"(was the file cut?): expected '# end: {rows} rows', found "
                         f"'{line[:60]}'")
    if int(m.group(1)) != rows:
        raise InputError(f"{located(path, lineno, value.start(1) + 1)}: the end line says "
                         f"{m.group(1)} rows, but the {what} has {rows} data rows (rows lost or "
                         "added after it was written)")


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


SIGNAL_NAME = re.compile(r"[A-Za-z0-9_.-]+\Z")
TRACE_MAGIC = "# mpos-trace v1"
TRACE_KEYS = ("dof", "signals", "nominal_r", "nominal_s")
KEY_VALUE = re.compile(r"# *([^:]*):")


def read_trace(path):
    """A trace (mpos-trace v1, training/trace.hpp), checked as `mpos solve` checks it: the magic
    line; `# key: value` metadata before the header row (dof, signals, nominal_r, nominal_s
    required); the header row t,<dofs>,<signals>; data rows of numbers (t and the DOFs finite; a
    signal nan or empty when invalid); `# end: N rows` last. Without the end line the trace is
    read with a warning that it may be cut."""
    lines = read_lines(path)
    if not lines or lines[0][1].strip(BLANKS) != TRACE_MAGIC:
        raise InputError(f"{located(path, 1, 1)}: expected the first line to be '{TRACE_MAGIC}'")
    meta = {}  # key: (value, line, column of the value)
    header = None
    rows = []
    end_line = 0
    for lineno, line in lines[1:]:
        if end_line:
            found = "an empty line" if not line.strip(BLANKS) else f"'{line[:40]}'"
            raise InputError(f"{located(path, lineno, 1)}: nothing may follow the end line (line "
                             f"{end_line}) but its newline; found {found}")
        if not line.strip(BLANKS):
            continue
        if line.startswith("#"):
            kv = KEY_VALUE.match(line)
            key = kv.group(1) if kv else ""
            if not SIGNAL_NAME.match(key):
                continue  # a comment
            if header is None:
                if key == "end":
                    raise InputError(f"{located(path, lineno, kv.start(1) + 1)}: 'end' is not a "
                                     "metadata key: '# end: N rows' is the last line of a trace, "
                                     "after its data rows")
                if key in meta:
                    raise InputError(f"{located(path, lineno, kv.start(1) + 1)}: metadata key "
                                     f"'{key}' given twice (first on line {meta[key][1]})")
                value_at = kv.end()
                while value_at < len(line) and line[value_at] == " ":
                    value_at += 1
                meta[key] = (line[value_at:].strip(BLANKS), lineno, value_at + 1)
            elif key == "end":
                check_end_line(path, lineno, line, len(rows), "trace")
                end_line = lineno
            continue
        if header is None:
            trace = trace_metadata(path, meta, lineno)
            header = ["t"] + trace["dofs"] + trace["signals"]
            check_trace_header(path, lineno, split_fields(line, path, lineno), header)
            continue
        rows.append(trace_row(path, lineno, line, header, len(trace["dofs"])))
    last = lines[-1][0]
    if header is None:
        trace = trace_metadata(path, meta, last + 1)
        expected = ",".join(["t"] + trace["dofs"] + trace["signals"])
        raise InputError(f"{located(path, last + 1)}: expected the header row '{expected}', found "
                         "the end of the file")
    if not end_line:
        warn(f"{path}: no end line ('# end: N rows'): the file may be cut short ({len(rows)} data "
             f"rows read, up to line {last}); traces written by mpos end with one")
    m = len(trace["dofs"])
    trace["r"] = {d: [row[1 + j] for row in rows] for j, d in enumerate(trace["dofs"])}
    trace["s"] = {s: [row[1 + m + k] for row in rows] for k, s in enumerate(trace["signals"])}
    trace["rows"] = len(rows)
    return trace


def trace_metadata(path, meta, header_line):
    """dof, signals, nominal_r, nominal_s and units from the metadata lines, checked."""
    for key in TRACE_KEYS:
        if key not in meta:
            raise InputError(f"{located(path, header_line)}: missing the required metadata line "
                             f"'# {key}: ...' before the header row (not an mpos-trace v1 file?)")

    def names(key):
        value, lineno, column = meta[key]
        return [(text.strip(BLANKS), lineno, at)
                for text, at in split_fields(value, path, lineno, column)]

    dofs = []
    for name, lineno, column in names("dof"):
        if name not in DOFS:
            raise InputError(f"{located(path, lineno, column)}: unknown DOF '{name}' (expected X, "
                             "Y, Z, A, B or C)")
        if name in dofs:
            raise InputError(f"{located(path, lineno, column)}: DOF '{name}' listed twice")
        dofs.append(name)
    signals = []
    for name, lineno, column in names("signals"):
        if not SIGNAL_NAME.match(name):
            raise InputError(f"{located(path, lineno, column)}: signal name '{name}' is not made "
                             "of [A-Za-z0-9_.-]+")
        if name == "t" or name in DOFS:
            raise InputError(f"{located(path, lineno, column)}: signal name '{name}' would "
                             "collide with the time or a DOF column")
        if name in signals:
            raise InputError(f"{located(path, lineno, column)}: signal '{name}' listed twice")
        signals.append(name)

    def vector(key, count, per):
        value, lineno, column = meta[key]
        fields = split_fields(value, path, lineno, column)
        if len(fields) != count:
            raise InputError(f"{located(path, lineno, column)}: {key} has {len(fields)} values, "
                             f"expected {count} (one per {per})")
        out = []
        for text, at in fields:
            v = parse_number(text)
            if v is None or not math.isfinite(v):
                raise InputError(f"{located(path, lineno, at)}: {key}: expected a finite number, "
                                 f"found '{text.strip(BLANKS)}'")
            out.append(v)
        return out

    return {"dofs": dofs, "signals": signals, "r0": vector("nominal_r", len(dofs), "DOF"),
            "s0": vector("nominal_s", len(signals), "signal"),
            "units": parse_units(meta.get("units", ("",))[0])}


def check_trace_header(path, lineno, fields, expected):
    for i, ((name, column), want) in enumerate(zip(fields, expected)):
        if name.strip(BLANKS) != want:
            raise InputError(f"{located(path, lineno, column)}: header column {i + 1}: expected "
                             f"'{want}' (from the metadata), found '{name.strip(BLANKS)}'")
    if len(fields) != len(expected):
        raise InputError(f"{located(path, lineno)}: header has {len(fields)} columns, expected "
                         f"{len(expected)}: '{','.join(expected)}'")


def expect_fields(path, lineno, fields, count, line_end_column):
    """The row has `count` fields, or an error at the first one too many or the line's end."""
    if len(fields) != count:
        column = fields[count][1] if len(fields) > count else line_end_column
        raise InputError(f"{located(path, lineno, column)}: row has {len(fields)} columns, "
                         f"expected {count}")


def trace_row(path, lineno, line, header, dof_count):
    fields = split_fields(line, path, lineno)
    expect_fields(path, lineno, fields, len(header), len(line) + 1)
    values = []
    for i, (text, column) in enumerate(fields):
        is_signal = i > dof_count
        where = located(path, lineno, column)
        if is_signal and not text.strip(BLANKS):
            values.append(math.nan)
            continue
        v = parse_number(text)
        if v is None:
            raise InputError(f"{where}: column '{header[i]}': '{text.strip(BLANKS)}' is not a "
                             "number")
        if not math.isfinite(v) and not (is_signal and math.isnan(v)):
            hint = " (write an invalid sample as nan or leave it empty)" if is_signal else ""
            raise InputError(f"{where}: column '{header[i]}': expected a finite number, found "
                             f"'{text.strip(BLANKS)}'{hint}")
        values.append(v)
    return values


KIND = "trace"  # the subcommand, for messages (set by main)


def warn(message):
    print(f"mpos plot {KIND}: warning: {message}", file=sys.stderr)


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
FAULT_COLUMNS = ["daemon", "t_ns", "ipoc", "code", "detail", "text"]
ACTUATION = {
    "dr": ("dr_", "Δr = Jᵀ·Δs"),
    "sent": ("sent_", "correction sent"),
    "offset": ("offset_", "total offset"),
}


def data_lines(path):
    """The lines of a CSV of `mpos record` that are not '#' comments or blank, as (number,
    line); a `# end: N rows` trailer, where there is one, must count the rows above it."""
    out = []
    for lineno, line in read_lines(path):
        if line.startswith("#"):
            if END_LINE.match(line):
                check_end_line(path, lineno, line, max(len(out) - 1, 0))
            continue
        if line.strip(BLANKS):
            out.append((lineno, line))
    return out


def read_cycles(path):
    """A cycles CSV of `mpos record` (telemetry/record_csv.hpp): the fixed columns, then ds_ and
    state_ columns per signal, one row per cycle, each as wide as the header."""
    lines = data_lines(path)
    if not lines:
        raise InputError(f"{path}: empty file, expected the cycles CSV header of `mpos record`")
    head_line, text = lines[0]
    fields = split_fields(text, path, head_line)
    header = [name for name, _ in fields]
    for i, want in enumerate(FIXED_COLUMNS):
        if i >= len(header) or header[i] != want:
            column = fields[i][1] if i < len(header) else len(text) + 1
            found = f"'{header[i]}'" if i < len(header) else "the end of the line"
            raise InputError(f"{located(path, head_line, column)}: expected column '{want}' of a "
                             f"cycles CSV (mpos record), found {found}")
    signal_fields = fields[len(FIXED_COLUMNS):]
    half = len(signal_fields) // 2
    for i, (name, column) in enumerate(signal_fields):
        is_ds = i < half
        if is_ds:
            ok = len(signal_fields) % 2 == 0 and name.startswith("ds_")
        else:
            ok = name.startswith("state_") and name[6:] == signal_fields[i - half][0][3:]
        if not ok:
            want = "a ds_<signal> column" if is_ds else "the state_<signal> column of each ds_"
            raise InputError(f"{located(path, head_line, column)}: expected {want}, found "
                             f"'{name}'")
    columns = {name: [] for name in header}
    for lineno, line in lines[1:]:
        row = split_fields(line, path, lineno)
        if len(row) != len(header):
            raise InputError(f"{located(path, lineno)}: {len(row)} fields, the header has "
                             f"{len(header)}")
        for name, (value, column) in zip(header, row):
            columns[name].append((value, located(path, lineno, column)))
    rows = len(lines) - 1
    if rows == 0:
        raise InputError(f"{path}: no cycles (only the header): nothing to plot")
    signals = [name[3:] for name, _ in signal_fields[:half]]
    return header, columns, rows, signals


INTEGER = re.compile(r"\+?[0-9]+|-[0-9]+")


def integers(column, name):
    """Decimal integers, by the same rule as numbers (blanks and one '+' allowed)."""
    out = []
    for text, where in column:
        t = text.strip(BLANKS)
        if not INTEGER.fullmatch(t):
            raise InputError(f"{where}: column '{name}': '{t}' is not an integer")
        out.append(int(t))
    return out


def reals(column, name):
    return [number(text, f"{where}: column '{name}'") for text, where in column]


def read_fault_times(path):
    """The fault events CSV of `mpos record --faults`: its header, then t_ns (an integer), code
    and text of each event. Read with Python's csv module: a fault's text may hold a quoted line
    break."""
    try:
        f = open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}") from None
    times = []
    with f:
        reader = csv.reader((line for line in f if not line.startswith("#")), strict=True)
        try:
            header = next(reader, None)
            if header != FAULT_COLUMNS:
                raise InputError(f"{located(path, 1, 1)}: expected the header "
                                 f"'{','.join(FAULT_COLUMNS)}' of a faults CSV (mpos record "
                                 "--faults)")
            for fields in reader:
                if not fields:
                    continue
                where = located(path, reader.line_num)
                if len(fields) != len(FAULT_COLUMNS):
                    raise InputError(f"{where}: {len(fields)} fields, the header has "
                                     f"{len(FAULT_COLUMNS)}")
                row = dict(zip(FAULT_COLUMNS, fields))
                t_ns = integers([(row["t_ns"], where)], "t_ns")[0]
                times.append((t_ns, row["code"], row["text"]))
        except csv.Error as e:
            raise InputError(f"{located(path, reader.line_num)}: {e}") from None
        except UnicodeDecodeError:
            raise InputError(f"{path}: not UTF-8 text") from None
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
    t_ns = integers(columns["t_ns"], "t_ns")
    states = integers(columns["state"], "state")
    faults = integers(columns["fault"], "fault")
    t0 = t_ns[0]
    t = [(v - t0) * 1e-9 for v in t_ns]
    prefix, what = ACTUATION[args.actuation]
    actuation = {d: reals(columns[prefix + d], prefix + d) for d in DOFS}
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
        ds = reals(columns["ds_" + name], "ds_" + name)
        state = [text.strip(BLANKS) for text, _ in columns["state_" + name]]
        deviations[name] = [v if state[i] == "0" else math.nan for i, v in enumerate(ds)]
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
    global KIND
    KIND = args.kind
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
