#!/usr/bin/env bash
# engine_cli_test.sh CASE SAFETWIST_BINARY SOURCE_DIR: MuJoCo's errors and warnings, and the
# model file checks, as a user of the CLI meets them. Every run happens in an empty working
# directory, which must stay free of MuJoCo's MUJOCO_LOG.TXT.
set -u
case_name=$1
bin=$2
src=$3
data=$src/tests/mujoco/data
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$work" || exit 1

# Runs the binary with a stdin that stays open for 60 s (MuJoCo's own handler would wait
# there for Enter), at most 30 s; sets rc, out (stdout) and err (stderr).
run() {
  exec 3< <(exec sleep 60 2>/dev/null)
  local sleeper=$!
  timeout 30 "$bin" "$@" <&3 >"$work/stdout" 2>"$work/stderr"
  rc=$?
  exec 3<&-
  kill "$sleeper" 2>/dev/null
  out=$(cat "$work/stdout")
  err=$(cat "$work/stderr")
}
no_mujoco_log() {
  [ ! -e "$work/MUJOCO_LOG.TXT" ] || fail "MUJOCO_LOG.TXT written: $(cat "$work/MUJOCO_LOG.TXT")"
}

case $case_name in
  engine_error_is_a_failed_run)
    # MuJoCo's stack overflows on the contacts of the first step: exit 1, DIR.failed with
    # MuJoCo's message, no "Press Enter", no waiting, no log file.
    run run "$data/stack_overflow.yaml" --out "$work/o" --no-figures
    [ $rc -eq 1 ] || fail "exit $rc, expected 1 (124: timed out waiting); stderr: $err"
    [ ! -e "$work/o" ] || fail "o/ was written for a failed run"
    [ -f "$work/o.failed/FAILED.txt" ] || fail "no o.failed/FAILED.txt"
    grep -q "returned engine_error: the physics engine reported an error (MuJoCo: mj_stackAlloc: out of memory, stack overflow at PrimalAllocate" \
      "$work/o.failed/FAILED.txt" || fail "FAILED.txt: $(cat "$work/o.failed/FAILED.txt")"
    grep -q '"status": "engine_error"' "$work/o.failed/summary.json" ||
      fail "summary.json status: $(grep status "$work/o.failed/summary.json")"
    ! grep -q "Press Enter" <<<"$out$err" || fail "MuJoCo's own handler ran: $out $err"
    no_mujoco_log
    ;;
  warnings_in_summary)
    # 30 spheres in the wall, room for 5 contacts: MuJoCo warns on every step in contact; a
    # warning is not a failure. The count is in summary.json for MuJoCo plants only.
    run run "$data/contact_full.yaml" --out "$work/w" --no-figures
    [ $rc -eq 0 ] || fail "exit $rc, expected 0; stderr: $err"
    n=$(sed -n 's/.*"mujoco_warnings": \([0-9]*\).*/\1/p' "$work/w/summary.json")
    [ -n "$n" ] && [ "$n" -gt 0 ] || fail "mujoco_warnings: '$n'"
    ! grep -q "WARNING" <<<"$out$err" || fail "MuJoCo printed its warning: $out $err"
    no_mujoco_log
    sed -e 's/^duration: 70.0.*/duration: 0.2/' \
        -e "s|file: ../models/|file: $src/models/|" \
        "$src/scenarios/paper-mujoco.yaml" >"$work/pm.yaml"
    run run "$work/pm.yaml" --out "$work/m" --no-figures
    [ $rc -eq 0 ] || fail "paper-mujoco: exit $rc; $err"
    grep -q '"mujoco_warnings": 0,' "$work/m/summary.json" ||
      fail "paper-mujoco: no mujoco_warnings 0"
    sed -e 's/^duration: 70.0.*/duration: 0.2/' "$src/scenarios/paper.yaml" >"$work/p.yaml"
    run run "$work/p.yaml" --out "$work/p" --no-figures
    [ $rc -eq 0 ] || fail "paper: exit $rc; $err"
    ! grep -q mujoco_warnings "$work/p/summary.json" ||
      fail "paper: mujoco_warnings in summary.json"
    ;;
  model_limits_exit_2)
    # Sizes that would allocate gigabytes, and paths that are not regular files: exit 2 at
    # once, naming the file (and the line and column of the attribute), nothing written.
    for model in "$data/huge_user_values.xml" "$data/includes_huge_stack.xml"; do
      start=$(date +%s)
      run run "$data/contact_full.yaml" --set "robot.file=$model" --out "$work/x" --no-figures
      [ $rc -eq 2 ] || fail "$model: exit $rc, expected 2; $err"
      [ $(( $(date +%s) - start )) -le 5 ] || fail "$model: took more than 5 s"
      grep -q 'huge_.*\.xml:[0-9]*:[0-9]*: n[a-z_]*="[0-9]*": expected at most' <<<"$err" ||
        fail "$model: message: $err"
    done
    mkfifo "$work/fifo.xml"
    run run "$data/contact_full.yaml" --set "robot.file=$work/fifo.xml" --out "$work/x" --no-figures
    [ $rc -eq 2 ] || fail "FIFO: exit $rc, expected 2 (124: it hung); $err"
    grep -q "fifo.xml is a FIFO, expected a regular file" <<<"$err" || fail "FIFO: message: $err"
    # a geom of negative size: MuJoCo's compiler refuses it
    printf '%s\n' '<mujoco><worldbody><body><joint type="hinge"/><geom size="-1"/>' \
      '</body></worldbody></mujoco>' >"$work/rejected.xml"
    run run "$data/contact_full.yaml" --set "robot.file=$work/rejected.xml" --out "$work/x" --no-figures
    [ $rc -eq 2 ] || fail "rejected model: exit $rc, expected 2; $err"
    grep -q "rejected.xml: cannot load: " <<<"$err" || fail "rejected model: message: $err"
    [ ! -e "$work/x" ] && [ ! -e "$work/x.failed" ] || fail "output written for bad input"
    no_mujoco_log
    ;;
  file_actuators_named)
    # The paper's arm with three position servos: the MuJoCo plant disables them by default
    # and says so once per command (stderr), naming them; summary.json has them under
    # "plant". `file_actuators: keep` keeps them, and says that; --quiet says nothing; a
    # file without actuators prints nothing extra.
    servos=$data/paper_servos.yaml
    note="safetwist: note: the robot file's 3 actuators (shoulder, elbow, wrist) are"
    run run "$servos" --set duration=0.2 --out "$work/d" --no-figures
    [ $rc -eq 0 ] || fail "run: exit $rc; $err"
    only="disabled: the controller's torque is the only actuation"
    [ "$(grep -c "^$note $only" <<<"$err")" = 1 ] || fail "run: notice: $err"
    tr -d ' \n' <"$work/d/summary.json" |
      grep -q '"plant":{"file_actuators":"disabled","actuators":\["shoulder","elbow","wrist"\]}' ||
      fail "run: summary.json: $(grep -A7 '"plant"' "$work/d/summary.json")"
    run run "$servos" --set duration=0.2 --set integrator.file_actuators=keep --out "$work/k" \
      --no-figures
    [ $rc -eq 0 ] || fail "keep: exit $rc; $err"
    grep -q "^$note kept (integrator.file_actuators: keep), with ctrl = 0" <<<"$err" ||
      fail "keep: notice: $err"
    grep -q '"file_actuators": "kept"' "$work/k/summary.json" || fail "keep: summary.json"
    run run "$servos" --set duration=0.2 --out "$work/q" --no-figures --quiet
    [ $rc -eq 0 ] && [ -z "$err$out" ] || fail "--quiet: exit $rc, printed: $out $err"
    run compare "$servos" --set duration=0.2 --methods pd+none,pd+reference_shaping \
      --out "$work/c" --no-figures
    [ $rc -eq 0 ] || fail "compare: exit $rc; $err"
    [ "$(grep -c "^$note disabled" <<<"$err")" = 1 ] || fail "compare: notice: $err"
    grep -q '"file_actuators": "disabled"' "$work/c/methods/pd+none/summary.json" ||
      fail "compare: summary.json"
    run sweep "$servos" --set duration=0.2 --runs 3 --out "$work/s" --no-figures
    [ $rc -eq 0 ] || fail "sweep: exit $rc; $err"
    [ "$(grep -c "^$note disabled" <<<"$err")" = 1 ] || fail "sweep: notice: $err"
    run check "$servos"
    [ $rc -eq 0 ] && grep -q "^$note disabled" <<<"$err" || fail "check: exit $rc; $err"
    # contact_full.xml has no actuators: no notice, an empty list
    run run "$data/contact_full.yaml" --out "$work/n" --no-figures
    [ $rc -eq 0 ] || fail "no actuators: exit $rc; $err"
    [ -z "$err" ] || fail "no actuators: printed: $err"
    tr -d ' \n' <"$work/n/summary.json" |
      grep -q '"plant":{"file_actuators":"disabled","actuators":\[\]}' ||
      fail "no actuators: summary.json: $(grep -A3 '"plant"' "$work/n/summary.json")"
    # bad input: exit 2, nothing written
    run run "$servos" --set integrator.file_actuators=off --out "$work/x" --no-figures
    [ $rc -eq 2 ] || fail "file_actuators=off: exit $rc, expected 2"
    grep -q "integrator.file_actuators: expected one of disable, keep, got 'off'" <<<"$err" ||
      fail "file_actuators=off: message: $err"
    [ ! -e "$work/x" ] && [ ! -e "$work/x.failed" ] || fail "output written for bad input"
    no_mujoco_log
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "ok: $case_name"
