#!/usr/bin/env bash
# `mpos advise` as an integrator runs it: the advice for the shipped X, Y, Z, B trace, the
# predicted R² for proposed sensors, JSON, and the errors for bad input.
# Usage: test_advise_cli.sh <mpos binary> <source dir>
set -u
mpos=$(realpath "$1")
src=$2
xyz=$src/training/examples/xyz.trace.csv
xyzb=$src/training/examples/xyzb.trace.csv
. "$(dirname "$0")/cli_harness.sh"
# json_r2 SENSOR_INDEX DOF: the predicted R² from the JSON in $tmp/out.
json_r2() { python3 -c "import json,sys; print(json.load(open('$tmp/out'))['predictions'][$1]['r2']['$2'])"; }

t_advice_for_b() {
  run 0 "$mpos" advise --trace "$xyzb" && out_has "B (R² 0.13140): no signal changes with B" &&
    out_has "Fix: a distance sensor with its beam along −X" &&
    out_has "try: --sensor s_new:0,0,-100:-1,0,0:0.006"
}
t_nothing_to_advise() {
  run 0 "$mpos" advise --trace "$xyz" && out_has "Every DOF is observable" &&
    ! grep -q "Fix:" "$tmp/out"
}
t_predicted() {
  run 0 "$mpos" advise --trace "$xyzb" --sensor s5:100,0,-100:-1,0,0:0.006 \
    --sensor s6:0,0,-100:0,0,-1 --json || return 1
  local with without
  with=$(json_r2 0 B) && without=$(json_r2 1 B) &&
    python3 -c "import sys; sys.exit(not ($with > 0.99 and $without < 0.2))" ||
    { echo "  B with s5 $with, with s6 $without"; return 1; }
}
t_table() {
  run 0 "$mpos" advise --trace "$xyzb" --sensor s5:100,0,-100:-1,0,0 &&
    out_has "Predicted with s5:100,0,-100:-1,0,0:0.006 (row X 1 Y 0 Z 0 B -1.75):" &&
    out_has "R² with s5"
}
t_bad_sensor() {
  run 2 "$mpos" advise --trace "$xyzb" --sensor s5:0,0:1,0,0 &&
    err_has "mpos advise: sensor 's5:0,0:1,0,0': the origin '0,0' is not three numbers"
}
t_zero_beam() {
  run 2 "$mpos" advise --trace "$xyzb" --sensor s5:0,0,0:0,0,0 && err_has "the beam direction is zero"
}
t_sensor_named_like_a_signal() {
  run 2 "$mpos" advise --trace "$xyzb" --sensor s3:0,0,0:1,0,0 &&
    err_has "already has a signal of that name"
}
t_unknown_dof() {
  run 2 "$mpos" advise --trace "$xyzb" --dof X,Q && err_has "no DOF 'Q'"
}
t_malformed_trace() {
  printf '# mpos-trace v1\nnot a trace\n' >"$tmp/bad.csv"
  run 2 "$mpos" advise --trace "$tmp/bad.csv" && err_has "bad.csv"
}

for t in t_advice_for_b t_nothing_to_advise t_predicted t_table t_bad_sensor t_zero_beam \
  t_sensor_named_like_a_signal t_unknown_dof t_malformed_trace; do
  check "$t" "$t"
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
