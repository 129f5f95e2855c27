#!/usr/bin/env bash
# Runs every test (used by .ci/run), in five parts, each timed:
#  1. installs what is missing (the build's packages and the tests': Chromium, clang, the oqtools
#     package and the pinned Python packages in .venv) and builds the release preset;
#  2. the C++ sources' format (.clang-format, clang-format-14: any difference fails), the C++ tests (GoogleTest through CTest, the fuzz corpora replayed) and the Python tests
#     (pytest: the CLI, the bad-input table, the kill and full-disk tests, the oqtools package);
#  3. the exact work-counters gate (.venv/bin/oqtools perf gate against results/ci/counters.csv);
#  4. the asan preset (clang, Debug: KHR_debug aborts on a GL error; ASan + UBSan, LeakSanitizer
#     with tests/lsan.supp): built, then the whole C++ suite, GL tests included;
#  5. a fuzz smoke: scripts/fuzz.sh all for OQ_FUZZ_SMOKE_SECONDS (default 10) a target, with fixed
#     seeds (OQ_FUZZ_SEED, default 1): the same inputs on every run.
# OQ_TEST_SKIP_ASAN=1 leaves out parts 4 and 5 (a quick local run).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
declare -a report=()
part() {  # part NAME COMMAND...: runs it and records its wall time
  local name=$1 t0
  shift
  t0=$(date +%s)
  "$@"
  report+=("$(printf '%-28s %5d s' "$name" $(( $(date +%s) - t0 )))")
}
python_tests() { if compgen -G "tests/python/test_*.py" >/dev/null; then .venv/bin/python -m pytest -q tests/python; fi; }
asan_build() { [ -f build/asan/CMakeCache.txt ] || cmake --preset asan >/dev/null; cmake --build --preset asan; }

part "bootstrap + release build" bash scripts/bootstrap.sh --test-deps
format_check() { git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format-14 --dry-run -Werror; }
part "format (clang-format-14)" format_check
part "C++ tests (release)" ctest --preset release -j "$jobs" --timeout 600
part "Python tests" python_tests
part "counters gate" .venv/bin/oqtools perf gate
if [ "${OQ_TEST_SKIP_ASAN:-0}" != 1 ]; then
  part "asan build" asan_build
  part "C++ tests (asan, Debug GL)" ctest --preset asan -j "$jobs" --timeout 900
  part "fuzz smoke" env OQ_FUZZ_SEED="${OQ_FUZZ_SEED:-1}" bash scripts/fuzz.sh all "${OQ_FUZZ_SMOKE_SECONDS:-10}"
fi
echo "test.sh: every part passed:"
printf '  %s\n' "${report[@]}"
