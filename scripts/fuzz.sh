#!/usr/bin/env bash
# Fuzzes one target for SECONDS and reports its executions (see docs/reliability.md).
#   scripts/fuzz.sh TARGET SECONDS [libFuzzer options...]
# TARGET:
#   obj, config, signature   libFuzzer targets (tests/fuzz/<target>_fuzzer.cpp), built in the
#                            asan preset (clang, ASan + UBSan); seeds: tests/fuzz/corpus/<target>
#   summarize, perf-track    oqtools' CSV/JSON readers (summarize, perf gate and the history)
#                            under hypothesis (tests/python/fuzz_readers.py)
#   all                      each of them for SECONDS
# New inputs go to build/fuzz/<target>/corpus (the committed seeds are only read); a crash, leak,
# UB report, hang (-timeout, 20 s) or out-of-memory (-rss_limit_mb, 2048) is written to
# build/fuzz/<target>/ and the script exits 1. Exit 0: SECONDS ran with nothing found.
# OQ_FUZZ_SEED=N fixes the random seeds (libFuzzer's -seed, hypothesis's seeds) and starts from the
# committed seeds alone, so that a run is the same sequence of inputs every time, cut off by
# SECONDS: what CI's smoke runs (scripts/test.sh), so that CI fails on a regression, not on a new
# finding of chance; finding new bugs is what unseeded runs are for.
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { echo "usage: scripts/fuzz.sh TARGET SECONDS [libFuzzer options...] (TARGET: obj config signature summarize perf-track all)" >&2; exit 2; }
[[ $# -ge 2 ]] || usage
target=$1 seconds=$2
shift 2
[[ $seconds =~ ^[0-9]+$ && $seconds -ge 1 ]] || { echo "scripts/fuzz.sh: SECONDS must be a whole number >= 1 (got '$seconds')" >&2; exit 2; }
cxx_targets=(obj config signature)
py_targets=(summarize perf-track)

fuzz_cxx() {
  local t=$1 dir=build/fuzz/$1
  shift
  if [[ ! -f build/asan/build.ninja ]]; then cmake --preset asan >/dev/null; fi
  cmake --build build/asan --target "fuzz_$t" >/dev/null
  mkdir -p "$dir/corpus" "$dir/artifacts"
  local dict=() seeded=() corpus=$dir/corpus
  [[ -f tests/fuzz/$t.dict ]] && dict=(-dict="tests/fuzz/$t.dict")
  if [[ -n ${OQ_FUZZ_SEED:-} ]]; then
    corpus=$dir/seeded-corpus
    rm -rf "$corpus" && mkdir -p "$corpus"
    seeded=(-seed="$OQ_FUZZ_SEED")
  fi
  local log=$dir/last.log
  set +e
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1} \
    UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    "build/asan/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "${dict[@]}" "${seeded[@]}" "$@" \
    "$corpus" "tests/fuzz/corpus/$t" >"$log" 2>&1
  local rc=$?
  set -e
  local execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [[ $rc -ne 0 ]]; then
    grep -E "ERROR|SUMMARY|invariant|Test unit written|timeout|out-of-memory" "$log" | head -20 >&2 || true
    echo "fuzz.sh: $t: FOUND a failure after ${execs:-?} executions (exit $rc); log: $log" >&2
    return 1
  fi
  echo "fuzz.sh: $t: ${execs:-0} executions in $seconds s, nothing found (corpus: $(ls "$corpus" | wc -l) new inputs in $corpus)"
}

fuzz_py() {
  local t=$1 py=python3
  [[ -x .venv/bin/python ]] && py=.venv/bin/python
  mkdir -p "build/fuzz/$t"
  "$py" tests/python/fuzz_readers.py "$t" "$seconds" --report "build/fuzz/$t/last.log" \
    ${OQ_FUZZ_SEED:+--seed "$OQ_FUZZ_SEED"}
}

run_one() {
  local t=$1
  shift
  if [[ " ${cxx_targets[*]} " == *" $t "* ]]; then fuzz_cxx "$t" "$@"
  elif [[ " ${py_targets[*]} " == *" $t "* ]]; then fuzz_py "$t"
  else echo "scripts/fuzz.sh: unknown target '$t' (known: ${cxx_targets[*]} ${py_targets[*]} all)" >&2; exit 2
  fi
}

if [[ $target == all ]]; then
  failed=0
  for t in "${cxx_targets[@]}" "${py_targets[@]}"; do run_one "$t" "$@" || failed=1; done
  exit $failed
fi
run_one "$target" "$@"
