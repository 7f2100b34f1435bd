#!/usr/bin/env bash
# promises_test.sh CASE SAFETWIST_BINARY SOURCE_DIR: one promise of the README about the
# command-line program that cli_test.sh does not check, end to end. Exit 0: kept; 1: broken;
# 77: cannot be checked in this build (ctest reports it as skipped).
set -u
case_name=$1
bin=$(realpath "$2")
src=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }
ulimit -c 0  # a broken build that aborts leaves no core file

case $case_name in
  unexpected_exception_exits_1)
    # README, Reliability/Output: "An exception that no command expected is reported, with
    # exit status 1, and does not abort the program." The exception here is std::bad_alloc
    # from running out of memory while the run's log is allocated (after the scenario
    # loaded, before anything is written): `run` expects only bad input (ConfigError) there,
    # so it escapes the command. Memory is made scarce with `ulimit -v` (address space):
    # 32 MB more than `check` needs for the paper's 70 s scenario (which builds its
    # simulator, with a log of 17 MB), not enough for the log of the same scenario run for
    # 400 s (400001 rows of 30 doubles, 96 MB).
    if grep -q -a __asan_init "$bin"; then
      skip "an AddressSanitizer build reserves terabytes of address space: ulimit -v stops it"
    fi
    cp "$src/scenarios/paper.yaml" "$work/short.yaml"
    sed -e 's/^duration: 70.0 .*/duration: 400.0/' "$src/scenarios/paper.yaml" >"$work/long.yaml"
    grep -q '^duration: 400.0$' "$work/long.yaml" || fail "could not set the duration"
    cd "$work" || fail "cd $work"
    # The smallest limit (in steps of 4 MB) under which `check` of the 70 s scenario
    # succeeds: the program starts, parses the scenario and builds its simulator there.
    limit=""
    for kb in $(seq 8192 4096 262144); do
      if (ulimit -v "$kb" && "$bin" check short.yaml) >/dev/null 2>&1; then limit=$kb; break; fi
    done
    [ -n "$limit" ] || fail "check does not succeed under any limit up to 256 MB"
    limit=$((limit + 32768))
    (ulimit -v "$limit" && exec "$bin" run long.yaml --out out --no-figures) \
      >"$work/stdout" 2>"$work/stderr"
    rc=$?
    err=$(cat "$work/stderr")
    [ $rc -ne 134 ] || fail "aborted (exit 134) under ulimit -v $limit: $err"
    [ $rc -lt 128 ] || fail "killed by signal $((rc - 128)) under ulimit -v $limit: $err"
    [ $rc -eq 1 ] || fail "exit $rc under ulimit -v $limit, expected 1: $err"
    grep -q "^safetwist: error: ." <<<"$err" || fail "no report of the exception: $err"
    ! grep -q "terminate called" <<<"$err" || fail "std::terminate ran: $err"
    [ ! -e out ] && [ ! -e out.failed ] || fail "output written: $(ls -A)"
    [ -z "$(ls -A | grep -v -E '^(short\.yaml|long\.yaml|stdout|stderr)$')" ] ||
      fail "stray files: $(ls -A)"
    # With 256 MB more the same scenario builds its simulator, log included (check): the
    # failure above was the limit, not the scenario.
    (ulimit -v $((limit + 262144)) && exec "$bin" check long.yaml) >/dev/null 2>"$work/stderr"
    rc=$?
    [ $rc -eq 0 ] || fail "check with 256 MB more: exit $rc: $(cat "$work/stderr")"
    ;;
  mujoco_scenario_without_mujoco_exits_2)
    # README, Build: without MuJoCo (SAFETWIST_WITH_MUJOCO=OFF) a scenario naming a MuJoCo
    # robot or controller model is bad input: exit 2, the message at the type's line and
    # column says the build has no MuJoCo, nothing is written. (Registered by ctest only in
    # such a build.)
    cd "$work" || fail "cd $work"
    "$bin" run "$src/scenarios/paper-mujoco.yaml" --out out --no-figures >stdout 2>stderr
    rc=$?
    err=$(cat stderr)
    [ $rc -eq 2 ] || fail "run: exit $rc, expected 2: $err"
    grep -q "paper-mujoco.yaml:12:9: robot.type: .mujoco. needs MuJoCo, and this safetwist was built without it" <<<"$err" ||
      fail "run: message: $err"
    [ ! -e out ] && [ ! -e out.failed ] || fail "output written: $(ls -A)"
    "$bin" check "$src/scenarios/paper.yaml" \
      --set "controller_model={type: mujoco, file: $src/models/planar3r_paper.xml}" \
      >stdout 2>stderr
    rc=$?
    err=$(cat stderr)
    [ $rc -eq 2 ] || fail "check: exit $rc, expected 2: $err"
    grep -q "controller_model.type: .mujoco. needs MuJoCo" <<<"$err" ||
      fail "check: message: $err"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
