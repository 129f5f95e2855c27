#!/usr/bin/env bash
# The one prepared benchmark for a machine with an NVIDIA GPU: the Sibenik and Conference primary
# and shadow benchmarks (thesis protocol: 1024x768, 50 frames of one view) for oq, Aila and Laine's
# while-while and speculative while-while kernels as GLSL compute shaders (gl-while-while,
# gl-speculative-while-while: on the OQ method's GL device and clock, so their ratio to it is the
# thesis's kind), embree-packet16 and truth, through NVIDIA's EGL (gl.backend = "egl-device", the
# first hardware device); then Aila and Laine's AO and diffuse rays of the same views (--samples a
# pixel each, default 8; 0 leaves them out; at most 10 frames) for the same methods, as <scene>-sampled.
#
#   scripts/gpu_bench.sh --bundle          here: build, then copy the shared libraries oqbench needs
#                                          (what ldd lists, but the C library and the GL vendor-neutral
#                                          dispatch libraries) into build/release/bundle-lib
#   scripts/gpu_bench.sh [--frames N] [--resolution WxH] [--scenes DIR] [--config CONFIG ...]
#                        [--samples N] [--allow-software]
#                                          on the GPU machine: run, write into $OUT (default results/gpu)
#
# The GPU machine reaches no package registry and may have other libraries: carry build/release
# (the binary and bundle-lib) and run it there; the script finds NVIDIA's libEGL_nvidia (through
# libglvnd's vendor file, or one it writes when the driver is there without it) and refuses to
# run on a software renderer unless --allow-software (the tests use that, here, on llvmpipe).
# Writes $OUT/<scene>/{frames.csv,run.json}, $OUT/<scene>-sampled/..., $OUT/summary.md (oqtools summarize) and $OUT/gpu.txt
# (nvidia-smi, the EGL vendor, the GL renderer). Each scene's primary and shadow run is limited to
# $OQBENCH_SCENE_TIMEOUT seconds (default 200), its AO and diffuse run to $OQBENCH_SAMPLED_TIMEOUT
# (default 60), so the whole script fits in 9 minutes (one device call is at most 10); a run stopped
# there keeps its frames. On a GPU the two GL kernels should take a few ms a frame, little of those
# limits (Aila and Laine's CUDA kernels took 3-9 ms at 1024x768 on a GTX 470); on llvmpipe
# (--allow-software) each takes about as long as the OQ method.
set -euo pipefail
cd "$(dirname "$0")/.."
die() { echo "gpu_bench.sh: error: $*" >&2; exit 2; }

bin="${OQBENCH_BIN:-build/release/oqbench}"
libdir="$(dirname "$bin")/bundle-lib"
out="${OUT:-results/gpu}"
frames=50
samples=8
resolution=""
scenes=""
software=0
configs=()
bundle=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bundle) bundle=1; shift ;;
    --frames) frames="${2:?}"; shift 2 ;;
    --resolution) resolution="${2:?}"; shift 2 ;;
    --scenes) scenes="${2:?}"; shift 2 ;;
    --config) configs+=("${2:?}"); shift 2 ;;
    --samples) samples="${2:?}"; shift 2 ;;
    --allow-software) software=1; shift ;;
    *) die "unknown option $1 (see the top of scripts/gpu_bench.sh)" ;;
  esac
done
[[ "$frames" =~ ^[0-9]+$ && "$frames" -ge 1 ]] || die "--frames $frames: expected a number >= 1"
[[ -z "$resolution" || "$resolution" =~ ^[0-9]+x[0-9]+$ ]] || die "--resolution $resolution: expected WxH"
[[ "$samples" =~ ^[0-9]+$ ]] || die "--samples $samples: expected a number >= 0"
[[ ${#configs[@]} -gt 0 ]] || configs=(configs/sibenik.toml configs/conference.toml)

if [[ "$bundle" -eq 1 ]]; then
  bash scripts/bootstrap.sh
  rm -rf "$libdir" && mkdir -p "$libdir"
  # Not bundled: the C library and loader (the GPU machine's own must be used) and libglvnd's
  # dispatch libraries, which must be the machine's so that they find its NVIDIA vendor library.
  ldd "$bin" | awk '/=> \// {print $3}' | grep -vE '/(libc|libm|libdl|librt|libpthread|ld-linux[^/]*)\.so|/lib(EGL|GL|GLX|GLdispatch|OpenGL)\.so' |
    while read -r lib; do cp -L "$lib" "$libdir/"; done
  echo "bundled $(ls "$libdir" | wc -l) libraries into $libdir; carry $(dirname "$bin") to the GPU machine"
  exit 0
fi

[[ -x "$bin" ]] || die "$bin not found (build it here and carry it: scripts/gpu_bench.sh --bundle)"
[[ -d "$libdir" ]] && export LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
missing="$(ldd "$bin" | awk '/not found/ {print $1}' | tr '\n' ' ')"
[[ -z "$missing" ]] || die "$bin needs libraries this machine lacks: $missing(run --bundle where it was built)"

# NVIDIA's EGL: libglvnd finds vendors through egl_vendor.d JSON files; write one when the
# driver's library is there but its file is not.
nvidia_egl="$(ldconfig -p 2> /dev/null | awk '/libEGL_nvidia\.so\.0/ {print $NF; exit}')"
[[ -n "$nvidia_egl" ]] || nvidia_egl="$(ls /usr/lib*/libEGL_nvidia.so.0 /usr/lib/*/libEGL_nvidia.so.0 2> /dev/null | head -1 || true)"
gl_sets=()
if [[ -n "$nvidia_egl" ]]; then
  if ! ls /usr/share/glvnd/egl_vendor.d/*nvidia*.json /etc/glvnd/egl_vendor.d/*nvidia*.json > /dev/null 2>&1; then
    vendor="$(mktemp -d)/10_nvidia.json"
    printf '{"file_format_version": "1.0.0", "ICD": {"library_path": "%s"}}\n' "$nvidia_egl" > "$vendor"
    export __EGL_VENDOR_LIBRARY_FILENAMES="$vendor"
  fi
  gl_sets=(--set 'gl.backend="egl-device"' --set gl.device=-1)
elif [[ "$software" -eq 0 ]]; then
  die "no NVIDIA EGL library (libEGL_nvidia.so.0) on this machine; --allow-software runs on whatever GL there is"
fi

# One run casts every method on the same rays: the GL kernels beside the OQ method on its device.
methods='["oq","gl-while-while","gl-speculative-while-while","embree-packet16","truth"]'
scene_args=()
if [[ -n "$scenes" ]]; then scene_args=(--scenes "$scenes")
elif [[ -z "${OQBENCH_SCENES:-}" && -d shared/scenes ]]; then scene_args=(--scenes shared/scenes)
fi
protocol=(--set "camera.frames=$frames")
[[ -n "$resolution" ]] && protocol+=(--set "render.width=${resolution%x*}" --set "render.height=${resolution#*x}")

mkdir -p "$out"
{
  echo "date: $(date -u +%FT%TZ)"
  echo "git: $(git rev-parse HEAD 2> /dev/null || echo unknown)"
  echo "nvidia EGL: ${nvidia_egl:-none}"
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2> /dev/null || echo "nvidia-smi: none"
} > "$out/gpu.txt"
runs=()
for config in "${configs[@]}"; do
  name="$(basename "$config" .toml)"
  rm -rf "${out:?}/$name"
  echo "gpu_bench.sh: $name ..."
  timeout "${OQBENCH_SCENE_TIMEOUT:-200}" "$bin" run "$config" --out "$out/$name" --no-progress "${scene_args[@]}" \
    --set "run.methods=$methods" --set 'run.ray_types=["primary","shadow"]' \
    "${gl_sets[@]}" "${protocol[@]}" || echo "gpu_bench.sh: $name stopped with exit $? (frames done are kept)" >&2
  [[ -f "$out/$name/frames.csv" ]] && runs+=("$out/$name")
  [[ "$samples" -gt 0 ]] || continue
  echo "gpu_bench.sh: $name AO and diffuse rays, $samples samples ..."
  rm -rf "${out:?}/$name-sampled"
  timeout "${OQBENCH_SAMPLED_TIMEOUT:-60}" "$bin" run "$config" --out "$out/$name-sampled" --no-progress \
    "${scene_args[@]}" --set "run.methods=$methods" --set 'run.ray_types=["ao","diffuse"]' \
    --set "render.ao_samples=$samples" --set "render.diffuse_samples=$samples" "${gl_sets[@]}" "${protocol[@]}" \
    --set "camera.frames=$((frames < 10 ? frames : 10))" \
    || echo "gpu_bench.sh: $name-sampled stopped with exit $? (frames done are kept)" >&2
  [[ -f "$out/$name-sampled/frames.csv" ]] && runs+=("$out/$name-sampled")
done
[[ ${#runs[@]} -gt 0 ]] || die "no scene ran (see above)"
# .venv/bin/oqtools where bootstrap.sh made it; else the package straight from python/ (summarize
# needs the standard library only, and the GPU machine may have no .venv).
oqtools=(.venv/bin/oqtools)
[[ -x .venv/bin/oqtools ]] || oqtools=(env "PYTHONPATH=python${PYTHONPATH:+:$PYTHONPATH}" python3 -m oqtools)
"${oqtools[@]}" summarize "${runs[@]}" --format markdown > "$out/summary.md"
grep -m1 -i "gl renderer\|renderer" "$out/summary.md" >> "$out/gpu.txt" || true
echo "gpu_bench.sh: wrote $out/summary.md"
