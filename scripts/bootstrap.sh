#!/usr/bin/env bash
# Installs the Debian 12 packages oqbench needs (only those missing), makes .venv, a virtual
# environment with the oqtools package (python/oqtools, installed editable: .venv/bin/oqtools) and
# the pinned Python packages of python/requirements.txt, then configures and builds the release
# preset. Idempotent, and fast and quiet when nothing is missing. Run as root (or with sudo).
#   scripts/bootstrap.sh [--preset release|debug|asan] [--no-build] [--test-deps]
# --test-deps also installs what the whole test suite needs beyond the build: headless Chromium
# (the dashboard test), pdflatex with booktabs and pdftoppm (the thesis's tables), Slurm and munge
# (the single-node cluster of scripts/slurm_local.sh), clang-14 with libFuzzer (the asan preset),
# clang-format-14 (the format check), and into .venv the packages of python/requirements-test.txt
# (pytest, hypothesis).
set -euo pipefail
cd "$(dirname "$0")/.."

preset=release
build=1
test_deps=0
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset="$2"; shift 2 ;;
    --no-build) build=0; shift ;;
    --test-deps) test_deps=1; shift ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "bootstrap: unknown option $1" >&2; exit 2 ;;
  esac
done

packages=(
  g++ cmake ninja-build pkg-config git xz-utils ca-certificates
  libembree-dev libtbb-dev libglm-dev libfmt-dev libtomlplusplus-dev libcli11-dev
  libtinyobjloader-dev libopenimageio-dev liblzma-dev nlohmann-json3-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri libosmesa6-dev python3-glad
  libgtest-dev python3 python3-venv python3-pytest
)
# The thesis tables (pdflatex, booktabs; pdftoppm to look at the PDF), the local Slurm cluster,
# and clang with libFuzzer for the asan preset (sanitizers, fuzz targets).
[ "$test_deps" -eq 1 ] && packages+=(chromium texlive-latex-recommended poppler-utils
                                     slurmctld slurmd slurm-client munge)
{ [ "$test_deps" -eq 1 ] || [ "$preset" = asan ]; } && packages+=(clang-14 libclang-rt-14-dev)
[ "$test_deps" -eq 1 ] && packages+=(clang-format-14)  # scripts/test.sh checks the C++ format
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "bootstrap: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo=sudo
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# .venv/.requirements says what .venv holds: "<stamp> runtime" (python/requirements.txt and the
# package) or "<stamp> test" (python/requirements-test.txt too), the stamp a hash of the package's
# pyproject.toml and requirements files. It is made again when they change; a runtime .venv gets
# the test packages added on top.
kind=runtime requirements=python/requirements.txt
[ "$test_deps" -eq 1 ] && kind=test requirements=python/requirements-test.txt
stamp=$(cat python/pyproject.toml python/requirements.txt python/requirements-test.txt | sha256sum | cut -c1-16)
have=$(cat .venv/.requirements 2>/dev/null || true)
if [ "$have" != "$stamp test" ] && [ "$have" != "$stamp $kind" ]; then
  if [ "$have" = "$stamp runtime" ] && [ -x .venv/bin/python ]; then
    echo "bootstrap: adding $requirements to .venv"
  else
    echo "bootstrap: creating .venv ($requirements, the oqtools package)"
    rm -rf .venv
    python3 -m venv .venv
  fi
  pip=(.venv/bin/pip install -q --disable-pip-version-check)
  "${pip[@]}" -r "$requirements"
  # Editable: .venv/bin/oqtools runs python/oqtools of this checkout; setuptools comes pinned above.
  "${pip[@]}" --no-build-isolation --no-deps -e python/
  echo "$stamp $kind" > .venv/.requirements
fi

if [ "$build" -eq 1 ]; then
  [ -f "build/$preset/CMakeCache.txt" ] || cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
fi
