#!/usr/bin/env bash
# output_test.sh CASE SAFETWIST_BINARY SOURCE_DIR: one end-to-end case of the CLI's output
# handling (apps/safetwist/output_directory.hpp): nothing safetwist did not write is ever
# removed, and what it writes is complete or absent.
source "$(dirname "$0")/common.sh" "$@"

# Every file below DIR with its checksum, hidden ones included: to show DIR did not change.
fingerprint() { (cd "$1" && find . -print0 | sort -z | xargs -0 -n1 sh -c \
  'if [ -f "$0" ]; then echo "$0 $(md5sum <"$0")"; else echo "$0 $(stat -c %F "$0")"; fi'); }

# Fails unless nothing but the names given is in $work (besides stdout and stderr).
only_in_work() {
  local extra
  extra=$(ls -A "$work" | grep -v -x -F -e stdout -e stderr $(printf -- '-e %s ' "$@"))
  [ -z "$extra" ] || fail "unexpected entries in the work directory: $extra"
}

# The options a command needs besides the scenario and --out (the fewest runs, no figures).
extra_options() {
  case $1 in
    run | compare) echo "--no-figures" ;;
    sweep) echo "--runs 1 --no-figures" ;;
    margin) echo "--runs 1 --steps 1" ;;
  esac
}

case $case_name in
  force_refuses_foreign_entries)
    short_scenario 0.5
    # The example of a directory that looks like an output but is the user's.
    mkdir "$work/u" "$work/u/sub"
    echo x >"$work/u/precious.txt"
    echo '{}' >"$work/u/summary.json"
    before=$(fingerprint "$work/u")
    run run "$work/short.yaml" --out "$work/u" --force --no-figures
    [ $rc -eq 2 ] || fail "foreign entries with --force: exit $rc, expected 2"
    grep -q "not a safetwist output" <<<"$err" || fail "message: $err"
    grep -q "precious.txt" <<<"$err" || fail "message does not name precious.txt: $err"
    grep -q "sub/" <<<"$err" || fail "message does not name sub/: $err"
    [ "$(fingerprint "$work/u")" = "$before" ] || fail "the user's directory changed"
    only_in_work short.yaml u
    # A real output to which the user added a file: refused, naming that file only.
    run run "$work/short.yaml" --out "$work/o" --no-figures
    [ $rc -eq 0 ] || fail "first run: exit $rc: $err"
    echo "my notes" >"$work/o/notes.txt"
    before=$(fingerprint "$work/o")
    run run "$work/short.yaml" --out "$work/o" --force --no-figures
    [ $rc -eq 2 ] || fail "output with a user's file, --force: exit $rc, expected 2"
    grep -q "did not write: notes.txt" <<<"$err" || fail "message: $err"
    [ "$(fingerprint "$work/o")" = "$before" ] || fail "the output with the user's file changed"
    # Every command checks the same way, before it runs.
    for cmd in compare sweep margin; do
      run $cmd "$work/short.yaml" --out "$work/u" --force $(extra_options $cmd)
      [ $rc -eq 2 ] || fail "$cmd over the user's directory: exit $rc, expected 2: $err"
      grep -q "not a safetwist output" <<<"$err" || fail "$cmd: message: $err"
    done
    [ "$(fingerprint "$work/o")" = "$before" ] || fail "the output with the user's file changed"
    ;;
  working_directory_is_never_an_output)
    short_scenario 0.5
    # A directory that looks like an earlier output, and is where the user stands.
    mkdir "$work/here" && cd "$work/here" || fail "cd"
    echo '{}' >summary.json
    echo x >notes.txt
    before=$(fingerprint "$work/here")
    run run "$work/short.yaml" --out "$PWD" --force --no-figures
    [ $rc -eq 2 ] || fail "--out \$PWD: exit $rc, expected 2"
    grep -q "working directory" <<<"$err" || fail "--out \$PWD: message: $err"
    run run "$work/short.yaml" --out "$PWD/" --force --no-figures
    [ $rc -eq 2 ] || fail "--out \$PWD/: exit $rc, expected 2"
    # Even an earlier safetwist output is not replaced while it is the working directory,
    # nor is any directory that holds it.
    run run "$work/short.yaml" --out "$work/o" --no-figures
    [ $rc -eq 0 ] || fail "first run: exit $rc: $err"
    mkdir -p "$work/o2/inner"
    cd "$work/o" || fail "cd"
    run run "$work/short.yaml" --out "$work/o" --force --no-figures
    [ $rc -eq 2 ] || fail "--out the working directory (an output): exit $rc, expected 2"
    ln -s "$work/o" "$work/link-to-o"
    cd "$work/link-to-o" || fail "cd"
    run run "$work/short.yaml" --out "$work/o" --force --no-figures
    [ $rc -eq 2 ] || fail "--out the working directory reached by a link: exit $rc, expected 2"
    cd "$work/o2/inner" || fail "cd"
    run run "$work/short.yaml" --out .. --force --no-figures
    [ $rc -eq 2 ] || fail "--out a parent of the working directory: exit $rc, expected 2"
    cd "$work" || fail "cd"
    [ "$(fingerprint "$work/here")" = "$before" ] || fail "the working directory changed"
    [ -f "$work/o/log.csv" ] || fail "the output that was the working directory changed"
    ;;
  scenario_ancestor_is_never_an_output)
    # A project directory holding the scenario, which also looks like an earlier output.
    mkdir "$work/proj"
    sed -e 's/^duration: 70.0 .*/duration: 0.5/' "$src/scenarios/paper.yaml" >"$work/proj/s.yaml"
    echo '{}' >"$work/proj/summary.json"
    before=$(fingerprint "$work/proj")
    for cmd in run compare sweep margin; do
      run $cmd "$work/proj/s.yaml" --out "$work/proj" --force $(extra_options $cmd)
      [ $rc -eq 2 ] || fail "$cmd --out the scenario's directory: exit $rc, expected 2"
      grep -q "which this command reads" <<<"$err" || fail "$cmd: message: $err"
    done
    # Compared as resolved paths: the scenario named through a link, --out by a relative path.
    ln -s "$work/proj" "$work/alias"
    mkdir "$work/elsewhere" && cd "$work/elsewhere" || fail "cd"
    run run ../alias/s.yaml --out ../proj --force --no-figures
    [ $rc -eq 2 ] || fail "through a link: exit $rc, expected 2"
    grep -q "which this command reads" <<<"$err" || fail "through a link: message: $err"
    cd "$work" || fail "cd"
    [ "$(fingerprint "$work/proj")" = "$before" ] || fail "the scenario's directory changed"
    if mujoco_built; then
      # The files the scenario reads: a MuJoCo model in a directory of its own.
      mkdir "$work/scen" "$work/models"
      sed -e 's/^duration: .*/duration: 0.2/' "$src/scenarios/paper-mujoco.yaml" \
        >"$work/scen/m.yaml"
      cp "$src/models/planar3r_paper.xml" "$work/models/"
      echo '{}' >"$work/models/summary.json"
      before=$(fingerprint "$work/models")
      run run "$work/scen/m.yaml" --out "$work/models" --force --no-figures
      [ $rc -eq 2 ] || fail "--out the model's directory: exit $rc, expected 2: $err"
      grep -q "planar3r_paper.xml" <<<"$err" || fail "model: message does not name it: $err"
      [ "$(fingerprint "$work/models")" = "$before" ] || fail "the model's directory changed"
    fi
    # merge: its shard directories (earlier outputs) are inputs too.
    sed -e 's/^duration: 70.0 .*/duration: 0.2/' "$src/scenarios/paper.yaml" >"$work/t.yaml"
    for k in 1 2; do
      run sweep "$work/t.yaml" --runs 2 --shard $k/2 --out "$work/shard$k" -q --no-figures
      [ $rc -eq 0 ] || fail "shard $k: exit $rc: $err"
    done
    before=$(fingerprint "$work/shard1")
    run merge "$work/shard1" "$work/shard2" --out "$work/shard1" --force -q --no-figures
    [ $rc -eq 2 ] || fail "merge --out a shard: exit $rc, expected 2"
    [ "$(fingerprint "$work/shard1")" = "$before" ] || fail "the shard changed"
    run merge "$work/shard1" "$work/shard2" --out "$work/merged" -q --no-figures
    [ $rc -eq 0 ] || fail "merge: exit $rc: $err"
    ;;
  home_is_never_an_output)
    short_scenario 0.5
    export HOME="$work/home"
    mkdir "$HOME"
    echo '{}' >"$HOME/summary.json"
    echo "my letters" >"$HOME/letters.txt"
    before=$(fingerprint "$HOME")
    run run "$work/short.yaml" --out "$HOME" --force --no-figures
    [ $rc -eq 2 ] || fail "--out \$HOME: exit $rc, expected 2"
    grep -q '\$HOME' <<<"$err" || fail "--out \$HOME: message: $err"
    run run "$work/short.yaml" --out "$HOME/../home" --force --no-figures
    [ $rc -eq 2 ] || fail "--out \$HOME/../home: exit $rc, expected 2"
    [ "$(fingerprint "$HOME")" = "$before" ] || fail "\$HOME changed"
    # The root, never.
    run run "$work/short.yaml" --out / --force --no-figures
    [ $rc -eq 2 ] || fail "--out /: exit $rc, expected 2"
    ;;
  users_failed_directory_is_kept)
    short_scenario 0.5
    # DIR.failed of the user's own (their notes on an earlier failure): a failing run keeps it
    # and puts the partial output under another name, which it names.
    mkdir "$work/out.failed"
    echo "my analysis" >"$work/out.failed/FAILED.txt"
    echo '{}' >"$work/out.failed/summary.json"
    before=$(fingerprint "$work/out.failed")
    run run "$work/short.yaml" --out "$work/out" --no-figures --set controller.alpha=1e9
    [ $rc -eq 1 ] || fail "diverging run: exit $rc, expected 1"
    [ "$(fingerprint "$work/out.failed")" = "$before" ] || fail "the user's DIR.failed changed"
    kept=$(sed -n 's|^safetwist: the partial output is in \(.*\)/ (reason.*|\1|p' <<<"$err")
    [ -n "$kept" ] || fail "the message does not say where the partial output is: $err"
    [ "$kept" != "$work/out.failed" ] || fail "claims the user's DIR.failed: $err"
    grep -q "reason: the simulation stopped" "$kept/FAILED.txt" || fail "no reason in $kept"
    grep -q "out.failed is not an earlier safetwist output" <<<"$err" || fail "message: $err"
    [ ! -e "$work/out" ] || fail "DIR was written"
    # An earlier failure of safetwist's own is replaced by the next one.
    run run "$work/short.yaml" --out "$work/b" --no-figures --set controller.alpha=1e9
    [ $rc -eq 1 ] || fail "first failure: exit $rc"
    run run "$work/short.yaml" --out "$work/b" --no-figures --set controller.alpha=2e9
    [ $rc -eq 1 ] || fail "second failure: exit $rc"
    grep -q "the partial output is in $work/b.failed/" <<<"$err" || fail "second failure: $err"
    [ -z "$(ls -A "$work" | grep -E 'partial|replaced|^b\.failed-')" ] ||
      fail "leftovers: $(ls -A "$work")"
    ;;
  empty_directory_replaced_with_force)
    short_scenario 0.5
    mkdir "$work/empty"
    run run "$work/short.yaml" --out "$work/empty" --no-figures
    [ $rc -eq 2 ] || fail "empty DIR without --force: exit $rc, expected 2"
    run run "$work/short.yaml" --out "$work/empty" --no-figures --force
    [ $rc -eq 0 ] || fail "empty DIR with --force: exit $rc: $err"
    [ -s "$work/empty/log.csv" ] && [ -s "$work/empty/summary.json" ] || fail "no outputs"
    only_in_work short.yaml empty
    ;;
  failed_write_leaves_earlier_output)
    short_scenario 0.5
    run run "$work/short.yaml" --out "$work/out" --no-figures
    [ $rc -eq 0 ] || fail "first run: exit $rc: $err"
    before=$(fingerprint "$work/out")
    # A write that fails half way (as root too): files may not grow beyond 64 KiB, and
    # SIGXFSZ is ignored so that write() reports EFBIG. log.csv is larger.
    (trap '' XFSZ; ulimit -f 64; "$bin" run "$work/short.yaml" --out "$work/out" --no-figures \
       --force --set safety.method=none >"$work/stdout" 2>"$work/stderr")
    rc=$?
    err=$(cat "$work/stderr")
    [ $rc -eq 1 ] || fail "failed write: exit $rc, expected 1: $err"
    grep -q "failed writing" <<<"$err" || fail "failed write: message: $err"
    [ "$(fingerprint "$work/out")" = "$before" ] || fail "a failed write changed the earlier DIR"
    grep -q "reason: failed writing" "$work/out.failed/FAILED.txt" || fail "no DIR.failed reason"
    only_in_work short.yaml out out.failed
    ;;
  names_too_long_refused)
    short_scenario 0.5
    name_max=$(getconf NAME_MAX "$work")
    long=$(printf "%$((name_max + 1))s" | tr ' ' a)     # a name longer than the file system takes
    fits=$(printf "%$((name_max - 3))s" | tr ' ' b)     # fits, but not with ".failed"
    deep=$(printf 'd/%.0s' $(seq 2100))                 # 4200 bytes of short names
    for name in "$long" "$fits" "$deep/out"; do
      run run "$work/short.yaml" --out "$work/$name" --no-figures
      [ $rc -eq 2 ] || fail "--out of ${#name} bytes: exit $rc, expected 2: $err"
      grep -q "too long" <<<"$err" || fail "--out of ${#name} bytes: message: $err"
    done
    run sweep "$work/short.yaml" --runs 1 --out "$work/$long" --no-figures
    [ $rc -eq 2 ] || fail "sweep, long --out: exit $rc, expected 2"
    only_in_work short.yaml
    ;;
  manifest_in_every_output)
    # Each command's output carries the manifest, which lists every entry in it; --force
    # then replaces it, and python3 -m safetwist.plot still reads it.
    short_scenario 0.5
    run run "$work/short.yaml" --out "$work/run"
    [ $rc -eq 0 ] || fail "run: exit $rc: $err"
    run compare "$work/short.yaml" --out "$work/compare" --methods pd,adaptive_super_twisting \
      --no-figures -q
    [ $rc -eq 0 ] || fail "compare: exit $rc: $err"
    run sweep "$work/short.yaml" --runs 2 --out "$work/sweep" --no-figures -q
    [ $rc -eq 0 ] || fail "sweep: exit $rc: $err"
    run margin "$work/short.yaml" --runs 1 --steps 1 --out "$work/margin" -q
    [ $rc -eq 0 ] || fail "margin: exit $rc: $err"
    for dir in run compare sweep margin; do
      manifest="$work/$dir/.safetwist-manifest"
      [ "$(head -1 "$manifest")" = "safetwist-manifest 1" ] || fail "$dir: no manifest"
      (cd "$work/$dir" && find . -mindepth 1 ! -name .safetwist-manifest | sed 's|^\./||' |
         sort) >"$work/found"
      sed -n 's/^[df] \([0-9]* \)\{0,1\}//p' "$manifest" | sort >"$work/listed"
      cmp -s "$work/found" "$work/listed" ||
        fail "$dir: the manifest does not list its entries: $(diff "$work/found" "$work/listed")"
    done
    grep -q "^f [0-9]* figures/fig1_reference.png$" "$work/run/.safetwist-manifest" ||
      fail "the figures are not in the manifest"
    grep -q "^f $(stat -c %s "$work/run/log.csv") log.csv$" "$work/run/.safetwist-manifest" ||
      fail "log.csv's size is not in the manifest"
    /usr/bin/python3 -P -m safetwist.plot "$work/run" "$work/redrawn" >/dev/null 2>&1 ||
      PYTHONPATH="$src/python" /usr/bin/python3 -P -m safetwist.plot "$work/run" "$work/redrawn" ||
      fail "python3 -m safetwist.plot failed on an output with a manifest"
    [ -s "$work/redrawn/fig1_reference.png" ] || fail "plot drew nothing"
    run run "$work/short.yaml" --out "$work/run" --force --no-figures
    [ $rc -eq 0 ] || fail "run --force over a run: exit $rc: $err"
    [ ! -e "$work/run/figures" ] || fail "the earlier figures were not removed"
    run compare "$work/short.yaml" --out "$work/compare" --methods pd --force --no-figures -q
    [ $rc -eq 0 ] || fail "compare --force: exit $rc: $err"
    [ ! -e "$work/compare/methods/adaptive_super_twisting" ] || fail "an earlier method remains"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "ok: $case_name"
