#!/usr/bin/env bash
# Runs every test: installs what is missing (the build's packages and the tests': Chromium and the
# pinned Python packages in .venv), builds the release preset, runs the C++ tests (GoogleTest
# through CTest), the Python tests (pytest) and the exact work-counters gate
# (scripts/perf_track.py gate against results/ci/counters.csv). Used by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh --test-deps
jobs=$(nproc 2>/dev/null || echo 2)
ctest --preset release -j "$jobs" --timeout 600
if compgen -G "tests/python/test_*.py" >/dev/null; then
  .venv/bin/python -m pytest -q tests/python
fi
t0=$(date +%s)
python3 scripts/perf_track.py gate
echo "perf_track.py gate: $(( $(date +%s) - t0 )) s"
