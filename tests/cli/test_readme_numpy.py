#!/usr/bin/env python3
"""The README's numpy recipe for traces, run as it is written there on every shipped trace.

Takes the `numpy.genfromtxt(...)` expression from README.md (the code between backticks on the
line that has it), evaluates it with `f` the trace's path, and checks what it gives against the
file read as text: the column names are the header row's, the row count is the data rows' and
the `# end: N rows` line's, and the values are the numbers in the file.

Usage: test_readme_numpy.py SOURCE_DIR
"""

import glob
import math
import os
import re
import sys

import numpy


def readme_expression(readme):
    with open(readme, encoding="utf-8") as f:
        text = f.read()
    found = re.findall(r"`(numpy\.genfromtxt\([^`]*\))`", text)
    if len(found) != 1:
        sys.exit(f"{readme}: expected one `numpy.genfromtxt(...)` recipe, found {len(found)}")
    return found[0]


def as_text(path):
    """Header names, data rows (as lists of strings) and N of `# end: N rows`."""
    header = None
    rows = []
    end = None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\r\n")
            if line.startswith("#"):
                m = re.fullmatch(r"# end: (\d+) rows", line)
                if m:
                    end = int(m.group(1))
                continue
            if not line:
                continue
            if header is None:
                header = line.split(",")
            else:
                rows.append(line.split(","))
    return header, rows, end


def main():
    source = sys.argv[1]
    expression = readme_expression(os.path.join(source, "README.md"))
    traces = sorted(glob.glob(os.path.join(source, "training", "examples", "*.trace.csv")))
    if not traces:
        sys.exit("no traces in training/examples")
    problems = []
    for path in traces:
        name = os.path.basename(path)
        header, rows, end = as_text(path)
        try:
            data = eval(expression, {"numpy": numpy, "f": path})  # the README's line, as written
        except Exception as e:  # noqa: BLE001 - any failure of the recipe is the finding
            problems.append(f"{name}: the README's line fails: {type(e).__name__}: {str(e)[:300]}")
            continue
        if list(data.dtype.names or ()) != header:
            problems.append(f"{name}: names {data.dtype.names}, the header row has {header}")
        if end is None or data.shape != (end,) or len(rows) != end:
            problems.append(f"{name}: {data.shape} rows read, the file has {len(rows)} data rows "
                            f"and says '# end: {end} rows'")
            continue
        for i in (0, len(rows) // 2, len(rows) - 1):
            for j, column in enumerate(header):
                want = float(rows[i][j])
                got = float(data[column][i])
                if not (got == want or (math.isnan(got) and math.isnan(want))):
                    problems.append(f"{name}: row {i}, {column}: read {got}, the file has {want}")
        print(f"{name}: {len(header)} columns, {end} rows, as the file says")
    print(f"README recipe: {expression}")
    for p in problems:
        print("FAIL " + p)
    print(f"{len(traces) - len({p.split(':')[0] for p in problems})} passed, "
          f"{len({p.split(':')[0] for p in problems})} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
