#!/usr/bin/env bash
# merge_test.sh CASE SAFETWIST_BINARY SOURCE_DIR: one end-to-end case of sweep, merge and
# compare --runs under bad input and limits, as a user runs them.
source "$(dirname "$0")/common.sh" "$@"

case $case_name in
  merge_malformed_shards_exit_2)
    short_scenario
    run sweep "$work/short.yaml" --runs 3 --out "$work/good" -q --no-figures
    [ $rc -eq 0 ] || fail "sweep: exit $rc: $err"
    shard() {  # a copy of the good shard in $work/$1
      rm -rf "$work/$1"
      cp -r "$work/good" "$work/$1"
    }
    # Without the status column (today: std::bad_alloc), without max_constraint_value
    # (today: a segfault).
    shard nostatus
    cut -d, -f1,2,4- "$work/good/runs.csv" >"$work/nostatus/runs.csv"
    run merge "$work/nostatus" --out "$work/o1" --no-figures
    refused "no status" "nostatus/runs.csv:1:10: expected the column 'status'" "$work/o1"
    shard nomax
    cut -d, -f1-5,7- "$work/good/runs.csv" >"$work/nomax/runs.csv"
    run merge "$work/nomax" --out "$work/o2" --no-figures
    refused "no max_constraint_value" \
      "nomax/runs.csv:1:[0-9]+: expected the column 'max_constraint_value'" "$work/o2"
    # Cells that are not what their column holds (today: "stod", "stol", or merged).
    shard badseed
    sed -i '2s/^0,[0-9]*,/0,abc,/' "$work/badseed/runs.csv"
    run merge "$work/badseed" --out "$work/o3" --no-figures
    refused "seed abc" "badseed/runs.csv:2:3: seed: expected a seed" "$work/o3"
    shard badnumber
    sed -i '3s/,ok,2,/,ok,two,/' "$work/badnumber/runs.csv"
    run merge "$work/badnumber" --out "$work/o4" --no-figures
    refused "stopped_at two" "badnumber/runs.csv:3:[0-9]+: stopped_at: expected a number, got 'two'" \
      "$work/o4"
    shard badrun
    sed -i '3s/^1,/1.5x,/' "$work/badrun/runs.csv"
    run merge "$work/badrun" --out "$work/o5" --no-figures
    refused "run 1.5x" "badrun/runs.csv:3:1: run: expected a run index" "$work/o5"
    shard badstatus
    sed -i '2s/,ok,/,fine,/' "$work/badstatus/runs.csv"
    run merge "$work/badstatus" --out "$work/o6" --no-figures
    refused "status fine" "badstatus/runs.csv:2:[0-9]+: status: expected a status \(ok, " "$work/o6"
    shard crlf
    sed -i 's/$/\r/' "$work/crlf/runs.csv"
    run merge "$work/crlf" --out "$work/o7" --no-figures
    refused "CRLF" "crlf/runs.csv:1:[0-9]+: expected LF line ends, got a carriage return" "$work/o7"
    shard cut
    head -c -7 "$work/good/runs.csv" >"$work/cut/runs.csv"
    run merge "$work/cut" --out "$work/o8" --no-figures
    refused "cut short" "cut/runs.csv:4:[0-9]+: expected a line end at the end of the file" \
      "$work/o8"
    # sweep.txt.
    shard badruns
    sed -i 's/^runs=3$/runs=3x/' "$work/badruns/sweep.txt"
    run merge "$work/badruns" --out "$work/o9" --no-figures
    refused "runs=3x" "badruns/sweep.txt:2:6: runs: expected a whole number" "$work/o9"
    shard nodigest
    sed -i '/^scenario_sha256=/d' "$work/nodigest/sweep.txt"
    run merge "$work/nodigest" --out "$work/o10" --no-figures
    refused "no digest" "nodigest/sweep.txt: 'scenario_sha256' is missing" "$work/o10"
    # A FIFO where runs.csv should be (it would wait for a writer).
    shard fifo
    rm "$work/fifo/runs.csv"
    mkfifo "$work/fifo/runs.csv"
    timeout 10 "$bin" merge "$work/fifo" --out "$work/o11" --no-figures 2>"$work/stderr"
    rc=$?
    err=$(cat "$work/stderr")
    refused "FIFO" "fifo/runs.csv: expected a regular file" "$work/o11"
    # The good shard still merges into itself.
    run merge "$work/good" --out "$work/o12" --no-figures -q
    [ $rc -eq 0 ] || fail "good shard: exit $rc: $err"
    cmp -s "$work/good/runs.csv" "$work/o12/runs.csv" || fail "good shard: runs.csv differs"
    ;;
  merge_refuses_shards_of_another_sweep)
    short_scenario
    run sweep "$work/short.yaml" --runs 2 --shard 1/2 --out "$work/s1" -q --no-figures
    [ $rc -eq 0 ] || fail "shard 1: exit $rc: $err"
    # Shard 2 with another --set: same name, runs and seed.
    run sweep "$work/short.yaml" --runs 2 --shard 2/2 --out "$work/s2set" -q --no-figures \
      --set controller.alpha=0.5
    [ $rc -eq 0 ] || fail "shard 2 --set: exit $rc: $err"
    run merge "$work/s1" "$work/s2set" --out "$work/m1" --no-figures
    refused "another --set" "s2set is from another sweep than .*s1: the scenario as run \(its text after every --set\) differs" "$work/m1"
    # Shard 2 from another scenario file of the same name (another omega).
    mkdir "$work/other"
    sed -e 's/^  omega: 0.39269908169872414 /  omega: 0.7 /' "$work/short.yaml" >"$work/other/short.yaml"
    cmp -s "$work/short.yaml" "$work/other/short.yaml" && fail "the other scenario is the same"
    run sweep "$work/other/short.yaml" --runs 2 --shard 2/2 --out "$work/s2file" -q --no-figures
    [ $rc -eq 0 ] || fail "shard 2 other file: exit $rc: $err"
    run merge "$work/s1" "$work/s2file" --out "$work/m2" --no-figures
    refused "another scenario file" "s2file is from another sweep than .*s1: the scenario as run" "$work/m2"
    if mujoco_built; then  # the Panda scenario
      # Shard 2 with another CSV trajectory of the same path and the same scenario text.
      mkdir "$work/panda"
      sed -e "s|file: ../models/panda.xml|file: $src/models/panda.xml|" \
        -e 's/^duration: 20.0/duration: 0.02/' "$src/scenarios/panda-limits.yaml" >"$work/panda/p.yaml"
      mkdir "$work/panda/data"
      cp "$src/scenarios/data/panda_trajectory.csv" "$work/panda/data/"
      run sweep "$work/panda/p.yaml" --runs 2 --shard 1/2 --out "$work/p1" -q --no-figures
      [ $rc -eq 0 ] || fail "panda shard 1: exit $rc: $err"
      grep -q "^input=[0-9a-f]\{64\} .*panda_trajectory.csv$" "$work/p1/sweep.txt" ||
        fail "sweep.txt does not list the trajectory file: $(cat "$work/p1/sweep.txt")"
      echo >>"$work/panda/data/panda_trajectory.csv"  # the same trajectory, another file
      run sweep "$work/panda/p.yaml" --runs 2 --shard 2/2 --out "$work/p2" -q --no-figures
      [ $rc -eq 0 ] || fail "panda shard 2: exit $rc: $err"
      run merge "$work/p1" "$work/p2" --out "$work/m3" --no-figures
      refused "another input file" "p2 is from another sweep than .*p1: input file [0-9]+, .*panda_trajectory.csv, differs" "$work/m3"
    fi
    # The shards of one sweep still merge.
    run sweep "$work/short.yaml" --runs 2 --shard 2/2 --out "$work/s2" -q --no-figures
    run merge "$work/s2" "$work/s1" --out "$work/m4" --no-figures -q
    [ $rc -eq 0 ] || fail "same sweep: exit $rc: $err"
    ;;
  sweep_limits_exit_2)
    short_scenario
    # --jobs 40000 (today: "terminate called without an active exception" with 40000 runs).
    run sweep "$work/short.yaml" --runs 2 --jobs 40000 --out "$work/j1" --no-figures
    refused "--jobs 40000" "--jobs: expected a whole number from 1 to [0-9]+ \(4 x the [0-9]+ hardware threads\), got '40000'" "$work/j1"
    limit=$(sed -n 's/.*from 1 to \([0-9]*\) (4 x the \([0-9]*\) hardware.*/\1 \2/p' <<<"$err")
    set -- $limit
    [ "$1" -eq $((4 * $2)) ] || fail "--jobs: the limit $1 is not 4 x $2"
    limit=$1
    run compare "$work/short.yaml" --runs 2 --jobs 40000 --out "$work/j2" --no-figures
    refused "compare --jobs 40000" "--jobs: expected a whole number from 1 to" "$work/j2"
    run margin "$work/short.yaml" --runs 2 --jobs 40000 --out "$work/j3"
    refused "margin --jobs 40000" "--jobs: expected a whole number from 1 to" "$work/j3"
    # --runs 2^63 and 1e26 (today: allocation until killed, or "Could not convert").
    for n in 9223372036854775808 1e26 1000001; do
      run sweep "$work/short.yaml" --runs $n --out "$work/r1" --no-figures
      refused "sweep --runs $n" "--runs: expected a whole number from 1 to 1000000 .*got '$n'" "$work/r1"
      run compare "$work/short.yaml" --runs $n --out "$work/r2" --no-figures
      refused "compare --runs $n" "--runs: expected a whole number from 1 to 1000000" "$work/r2"
      run margin "$work/short.yaml" --runs $n --out "$work/r3"
      refused "margin --runs $n" "--runs: expected a whole number from 1 to 1000000" "$work/r3"
    done
    # runs x ticks: 1e6 runs of 2001 ticks, 2e9, is within; 1e6 runs of 20001 ticks is not.
    run sweep "$work/short.yaml" --runs 1000000 --set duration=20 --out "$work/t1" --no-figures
    refused "runs x ticks" "--runs: 1000000 runs x 20001 ticks .* more than the 1e\+10" "$work/t1"
    run compare "$work/short.yaml" --runs 1000000 --set duration=20 --out "$work/t2" --no-figures
    refused "compare runs x ticks" "--runs: 1000000 runs x 20001 ticks" "$work/t2"
    # The limit itself is allowed.
    run sweep "$work/short.yaml" --runs 2 --jobs $limit --out "$work/ok" -q --no-figures
    [ $rc -eq 0 ] || fail "--jobs $limit (the limit): exit $rc: $err"
    ;;
  sweep_stopped_runs_are_results)
    short_scenario
    # alpha = 1e9: the adaptive gain overflows and every run of the paper's law stops.
    run sweep "$work/short.yaml" --runs 3 --jobs 2 --set controller.alpha=1e9 --out "$work/s" -q \
      --no-figures
    [ $rc -eq 0 ] || fail "sweep of stopping runs: exit $rc, expected 0: $err"
    [ "$(tail -n +2 "$work/s/runs.csv" | cut -d, -f3 | sort -u)" = non_finite_output ] ||
      fail "status column: $(cut -d, -f1-4 "$work/s/runs.csv")"
    grep -q '"non_finite_output": 3' "$work/s/summary.json" || fail "summary: $(cat "$work/s/summary.json")"
    # compare --runs: the stopping method's runs are its rows; the other method runs.
    run compare "$work/short.yaml" --runs 2 --set controller.alpha=1e9 -q --no-figures \
      --methods adaptive_super_twisting+reference_shaping,pd+reference_shaping --out "$work/c"
    [ $rc -eq 0 ] || fail "compare --runs: exit $rc: $err"
    ast="$work/c/methods/adaptive_super_twisting+reference_shaping/runs.csv"
    pd="$work/c/methods/pd+reference_shaping/runs.csv"
    [ "$(tail -n +2 "$ast" | cut -d, -f3 | sort -u)" = non_finite_output ] || fail "ast: $(cat "$ast")"
    [ "$(tail -n +2 "$pd" | cut -d, -f3 | sort -u)" = ok ] || fail "pd: $(cat "$pd")"
    ;;
  sweep_seeds_depend_on_seed_and_index)
    short_scenario
    # runSeed(5, 2) = splitMix64(splitMix64(5) ^ splitMix64(3)) = 1051328968802242488,
    # worked out from seeds.hpp's definition with Python's integers, not with safetwist.
    seed_of_run_2() { awk -F, '$1 == 2 { print $2 }' "$1/runs.csv"; }
    run sweep "$work/short.yaml" --runs 3 --seed 5 --jobs 1 --out "$work/a" -q --no-figures
    [ "$(seed_of_run_2 "$work/a")" = 1051328968802242488 ] || fail "jobs 1: $(cat "$work/a/runs.csv")"
    run sweep "$work/short.yaml" --runs 3 --seed 5 --jobs 2 --out "$work/b" -q --no-figures
    [ "$(seed_of_run_2 "$work/b")" = 1051328968802242488 ] || fail "jobs 2: $(cat "$work/b/runs.csv")"
    run sweep "$work/short.yaml" --runs 3 --seed 5 --shard 3/3 --out "$work/c" -q --no-figures
    [ "$(seed_of_run_2 "$work/c")" = 1051328968802242488 ] || fail "shard 3/3: $(cat "$work/c/runs.csv")"
    cmp -s "$work/a/runs.csv" "$work/b/runs.csv" || fail "--jobs changed runs.csv"
    [ "$(tail -1 "$work/a/runs.csv")" = "$(tail -1 "$work/c/runs.csv")" ] || fail "shard row differs"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
