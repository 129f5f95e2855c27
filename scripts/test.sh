#!/usr/bin/env bash
# Runs every test: installs what is missing, builds the release preset, runs the C++ tests
# (GoogleTest through CTest) and the Python tests (pytest). Used by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --preset release -j "$jobs" --timeout 600
if compgen -G "tests/python/test_*.py" >/dev/null; then
  python3 -m pytest -q tests/python
fi
