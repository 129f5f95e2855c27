"""scripts/gpu_bench.sh, the prepared GPU benchmark, as far as this machine can run it: it refuses a
machine without NVIDIA's EGL unless --allow-software, and with it runs oq, embree-packet16 and
truth on primary and shadow rays and writes the runs, the summary and gpu.txt."""
import json
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "gpu_bench.sh"


def has_nvidia_egl():
    return "libEGL_nvidia" in subprocess.run(["ldconfig", "-p"], capture_output=True, text=True).stdout


def run(oqbench, out, *args):
    env = dict(os.environ, OUT=str(out), OQBENCH_BIN=str(oqbench))
    return subprocess.run(["bash", str(SCRIPT), *args], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=300)


def test_refuses_a_machine_without_nvidia_egl(oqbench, tmp_path):
    if has_nvidia_egl():
        pytest.skip("this machine has NVIDIA's EGL")
    done = run(oqbench, tmp_path / "out", "--frames", "1", "--config", "configs/default.toml")
    assert done.returncode == 2
    assert "no NVIDIA EGL library" in done.stderr and len(done.stderr.strip().splitlines()) == 1


def test_bad_options_exit_2(oqbench, tmp_path):
    for args, text in ((["--frames", "0"], "--frames 0"), (["--resolution", "big"], "--resolution big"),
                       (["--samples", "many"], "--samples many"), (["--fast"], "unknown option --fast")):
        done = run(oqbench, tmp_path / "out", *args)
        assert done.returncode == 2 and text in done.stderr, done.stderr


def test_runs_the_three_methods_and_summarizes(oqbench, tmp_path):
    out = tmp_path / "out"
    done = run(oqbench, out, "--allow-software", "--frames", "2", "--resolution", "64x48", "--samples", "2",
               "--config", "configs/default.toml")
    assert done.returncode == 0, done.stdout + done.stderr
    meta = json.loads((out / "default" / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == 2
    assert set(meta["methods"]) == {"oq", "embree-packet16", "truth"}
    summary = (out / "summary.md").read_text()
    # An Embree width the device emulates is labelled so (oqtools summarize): "embree-packet16 (emulated 2x8)".
    emulated = meta["methods"]["embree-packet16"]["build_info"]["embree_packet_native"] == 0
    for method in ("oq", "embree-packet16", "truth"):
        label = method
        if method == "embree-packet16" and emulated:
            kernel = int(meta["methods"][method]["build_info"]["embree_kernel_width"])
            label = f"{method} (emulated {16 // kernel}x{kernel})"
        assert f"| {label} | primary |" in summary and f"| {label} | shadow |" in summary, (label, summary)
        assert f"| {label} | ao |" in summary and f"| {label} | diffuse |" in summary, (label, summary)
    sampled = json.loads((out / "default-sampled" / "run.json").read_text())
    assert sampled["status"] == "complete" and sampled["frames_done"] == 2
    assert sampled["ray_plan"]["ray_types"]["ao"]["samples"] == 2 == sampled["ray_plan"]["ray_types"]["diffuse"]["samples"]
    gpu = (out / "gpu.txt").read_text()
    assert "git: " in gpu and "nvidia EGL: " in gpu
