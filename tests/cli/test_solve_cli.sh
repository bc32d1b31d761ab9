#!/usr/bin/env bash
# `mpos solve` as an integrator runs it: exit codes, the paper-like table, the model file.
# Usage: test_solve_cli.sh <mpos binary> <source dir>
set -u
mpos=$(realpath "$1")
src=$2
xyz=$src/training/examples/xyz.trace.csv
xyzb=$src/training/examples/xyzb.trace.csv
. "$(dirname "$0")/cli_harness.sh"
# Every R^2 on the table's R^2 line is above the given bound, for the first N DOFs.
r2_above() {
  local bound=$1 count=$2
  awk -v b="$bound" -v n="$count" '/^  R\^2 = /{ok=1; for(i=3;i<3+2*n;i+=2) if ($i+0 <= b) ok=0; found=1}
       END{exit !(found && ok)}' "$tmp/out" || { echo "  R^2 not above $bound:"; grep 'R^2' "$tmp/out"; return 1; }
}

t_xyz() { run 0 "$mpos" solve --trace "$xyz" && out_has "Jacobian J" && r2_above 0.99 3 &&
  ! grep -q "poorly observable" "$tmp/out"; }
t_xyzb() { run 0 "$mpos" solve --trace "$xyzb" && r2_above 0.99 3 &&
  out_has "B: R² =" && out_has "poorly observable" && out_has "ds/dB"; }
t_strict() { run 3 "$mpos" solve --trace "$xyzb" --strict && err_has "poorly observable"; }
t_drop() { run 0 "$mpos" solve --trace "$xyz" --drop s4 && out_has "signals: s1, s2, s3" &&
  ! grep -q '^  s4 ' "$tmp/out"; }
t_dof() { run 0 "$mpos" solve --trace "$xyzb" --dof X,Z && out_has "DOFs: X, Z" &&
  ! grep -q "poorly observable" "$tmp/out"; }
t_out() {
  run 0 "$mpos" solve --trace "$xyz" --out "$tmp/model.json" && out_has "Model written to" &&
    grep -q '"format": "mpos-model v1"' "$tmp/model.json" &&
    ! ls -a "$tmp" | grep -q '\.tmp[.-]'
}
t_json() {
  run 0 "$mpos" solve --trace "$xyzb" --json && python3 -m json.tool "$tmp/out" >/dev/null &&
    grep -q '"dof": "B"' "$tmp/out" && err_has "warning: B:"
}
t_malformed() {
  # The second data row gets a robot X that is not a number.
  local row=$(($(grep -n '^t,' "$xyz" | cut -d: -f1) + 2))
  sed "${row}s/^\([^,]*\),[^,]*/\1,abc/" "$xyz" >"$tmp/bad.csv"
  run 2 "$mpos" solve --trace "$tmp/bad.csv" &&
    err_has "bad.csv:$row:7: column 'X': 'abc' is not a number"
}
t_truncated() {
  head -c 2000 "$xyz" | head -n -1 >"$tmp/cut.csv"
  printf '0.5,1000,0\n' >>"$tmp/cut.csv"
  run 2 "$mpos" solve --trace "$tmp/cut.csv" && err_has "columns, expected 8"
}
# The first N data rows of xyz.trace.csv, as a copy cut at a row boundary leaves them.
first_rows() { awk -v n="$1" 'h && !/^#/ {if (++k > n) exit} {print} /^t,/ {h=1}' "$xyz"; }
t_cut_warns() {
  # The issue's reproduction: 1856 of 2750 rows solved without a word.
  first_rows 1856 >"$tmp/cut.csv"
  run 0 "$mpos" solve --trace "$tmp/cut.csv" && out_has "samples: 1856 used" &&
    err_has "mpos solve: warning: $tmp/cut.csv: no end line ('# end: N rows'): the file may be cut short (1856 data rows read" &&
    out_has "may be cut short"
}
t_cut_in_field_warns() {
  # Cut inside the last field of a row: still a number, so still a row.
  first_rows 1857 | head -c -3 >"$tmp/cut2.csv"
  run 0 "$mpos" solve --trace "$tmp/cut2.csv" && err_has "cut2.csv: no end line"
}
t_cut_json_warns_once() {
  first_rows 1856 >"$tmp/cut.csv"
  run 0 "$mpos" solve --trace "$tmp/cut.csv" --json --out "$tmp/cut.model.json" &&
    [ "$(grep -c 'may be cut' "$tmp/err")" -eq 1 ] &&
    grep -q 'may be cut short' "$tmp/cut.model.json"
}
t_end_line_disagrees() {
  { first_rows 1856; echo "# end: 2750 rows"; } >"$tmp/short.csv"
  local line=$(($(grep -n '^t,' "$xyz" | cut -d: -f1) + 1857))
  run 2 "$mpos" solve --trace "$tmp/short.csv" &&
    err_has "short.csv:$line:8: the end line says 2750 rows, but the trace has 1856 data rows"
}
t_bom() {
  { printf '\xef\xbb\xbf'; cat "$xyz"; } >"$tmp/bom.csv"
  run 2 "$mpos" solve --trace "$tmp/bom.csv" &&
    err_has "bom.csv:1:1: UTF-8 byte-order mark: save the file without BOM"
}
t_nul() {
  # A NUL in place of the '.' of the first data row's time (0.012 -> 0<NUL>012 on line hdr+2).
  local row=$(($(grep -n '^t,' "$xyz" | cut -d: -f1) + 2))
  sed "${row}s/^0\./0\x00/" "$xyz" >"$tmp/nul.csv"
  run 2 "$mpos" solve --trace "$tmp/nul.csv" && err_has "nul.csv:$row:2: NUL byte"
}
# --out naming the trace itself (by its name, another spelling, a hard link, a symlink) is
# refused before anything is written; the trace stays as it was.
t_out_is_trace() {
  cp "$xyz" "$tmp/own.csv"
  ln -f "$tmp/own.csv" "$tmp/hard.csv"
  ln -sf "$tmp/own.csv" "$tmp/soft.csv"
  local out
  for out in "$tmp/own.csv" "$tmp/./own.csv" "$tmp/../$(basename "$tmp")/own.csv" "$tmp/hard.csv" \
    "$tmp/soft.csv"; do
    run 2 "$mpos" solve --trace "$tmp/own.csv" --out "$out" &&
      err_has "mpos solve: --out $out is the trace being read (--trace $tmp/own.csv)" &&
      cmp -s "$xyz" "$tmp/own.csv" || return 1
  done
  (cd "$tmp" && run 2 "$mpos" solve --trace own.csv --out "$tmp/own.csv") && cmp -s "$xyz" "$tmp/own.csv"
}

t_unknown_dof() { run 2 "$mpos" solve --trace "$xyz" --dof X,Q && err_has "no DOF 'Q'"; }
t_unknown_signal() { run 2 "$mpos" solve --trace "$xyz" --drop s9 && err_has "no signal 's9'"; }
t_drop_all() { run 2 "$mpos" solve --trace "$xyz" --drop s1,s2,s3,s4 && err_has "leaves no signal"; }
t_missing_file() { run 2 "$mpos" solve --trace "$tmp/none.csv"; }
t_no_solution() {
  # Every signal frozen at its nominal value: nothing to train on.
  awk -F, 'BEGIN{OFS=","} /^#/ || /^t,/ {print; next} {print $1,$2,$3,$4,61.2,49.8,70.1,89.9}' \
    "$xyz" | sed 's/^# nominal_s: .*/# nominal_s: 61.2,49.8,70.1,89.9/' >"$tmp/flat.csv"
  run 3 "$mpos" solve --trace "$tmp/flat.csv" && err_has "no usable solution"
}
t_unwritable() {
  run 1 "$mpos" solve --trace "$xyz" --out "$tmp/no/such/dir/model.json" && err_has "cannot write"
}
t_bad_option() { run 2 "$mpos" solve --trace "$xyz" --min-r2 1.5; }
# The example has 6 ms of delay and 0.15 mm of backlash: found and removed by default, not with
# --no-align; the plain solve fits worse (total R^2, the number after "=").
total_r2() { awk '/^  R\^2 = /{print $NF}' "$tmp/out"; }
t_align() {
  run 0 "$mpos" solve --trace "$xyz" && out_has "alignment: sensor delay" && out_has "; applied" &&
    local aligned=$(total_r2) && run 0 "$mpos" solve --trace "$xyz" --no-align &&
    out_has "alignment: off" && awk -v a="$aligned" -v p="$(total_r2)" 'BEGIN{exit !(a > p)}' ||
    { echo "  total R^2 aligned ${aligned:-?} not above plain $(total_r2)"; return 1; }
}
t_align_json() {
  run 0 "$mpos" solve --trace "$xyz" --json && grep -q '"applied": true' "$tmp/out" &&
    run 0 "$mpos" solve --trace "$xyz" --json --no-align && ! grep -q '"alignment"' "$tmp/out" &&
    grep -q '"align": false' "$tmp/out"
}
t_align_bad_times() {
  # Two rows with the same time: the alignment cannot interpolate, the plain solve does not care.
  local row=$(($(grep -n '^t,' "$xyz" | cut -d: -f1) + 3))
  sed "${row}s/^[^,]*,/0.012,/" "$xyz" >"$tmp/times.csv"
  run 2 "$mpos" solve --trace "$tmp/times.csv" && err_has "sample times must increase strictly" &&
    run 0 "$mpos" solve --trace "$tmp/times.csv" --no-align
}
t_help() { run 0 "$mpos" solve --help && out_has "Exit codes" && out_has "--drop"; }
# s3 of xyz.trace.csv clipped 2.5 mm above its nominal (75.16), as a saturating sensor reads:
# the samples beyond X = +2.5 mm are left out unless --all-samples, and the model says where.
t_linear_range() {
  awk -F, 'BEGIN{OFS=","} /^#/ || /^t,/ {print; next} {if ($7 > 77.66) $7 = 77.66; print}' \
    "$xyz" >"$tmp/clipped.csv"
  run 0 "$mpos" solve --trace "$tmp/clipped.csv" --out "$tmp/clipped.json" &&
    out_has "beyond a linear range" && out_has "s3:  X -4.9" && out_has "..+2." &&
    out_has "s1:  X full  Y full  Z full" &&
    grep -q '"max_cut": true' "$tmp/clipped.json" && r2_above 0.995 3 &&
    run 0 "$mpos" solve --trace "$tmp/clipped.csv" --all-samples && ! grep -qF "Linear range" "$tmp/out" &&
    ! r2_above 0.995 3 >/dev/null
}
t_linear_range_clean() {
  # The shipped traces are linear: nothing is left out.
  run 0 "$mpos" solve --trace "$xyz" && out_has "samples: 2750 used, 0 excluded (invalid signal values)"$'\n' &&
    out_has "s3:  X full  Y full  Z full"
}

for t in t_xyz t_xyzb t_strict t_drop t_dof t_out t_json t_malformed t_truncated t_cut_warns \
  t_cut_in_field_warns t_cut_json_warns_once t_end_line_disagrees t_bom t_nul t_out_is_trace \
  t_unknown_dof t_unknown_signal t_drop_all t_missing_file t_no_solution t_unwritable \
  t_bad_option t_help t_align t_align_json t_align_bad_times t_linear_range \
  t_linear_range_clean; do
  check "$t" "$t"
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
