"""scripts/gpu_bench.sh, the prepared GPU benchmark, as far as this machine can run it: it refuses a
machine without NVIDIA's EGL unless --allow-software, and with it runs oq, the two GL kernels
(gl-while-while, gl-speculative-while-while), embree-packet16 and truth on primary and shadow rays,
then on AO and diffuse rays, and writes the runs, the summary and gpu.txt."""
import csv
import json
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "gpu_bench.sh"
GL_KERNELS = ("gl-while-while", "gl-speculative-while-while")
METHODS = ("oq", *GL_KERNELS, "embree-packet16", "truth")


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


def test_runs_the_methods_and_summarizes(oqbench, tmp_path):
    out = tmp_path / "out"
    done = run(oqbench, out, "--allow-software", "--frames", "2", "--resolution", "64x48", "--samples", "2",
               "--config", "configs/default.toml")
    assert done.returncode == 0, done.stdout + done.stderr
    meta = json.loads((out / "default" / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == 2
    assert set(meta["methods"]) == set(METHODS)
    summary = (out / "summary.md").read_text()
    # An Embree width the device emulates is labelled so (oqtools summarize): "embree-packet16 (emulated 2x8)".
    emulated = meta["methods"]["embree-packet16"]["build_info"]["embree_packet_native"] == 0
    for method in METHODS:
        label = method
        if method == "embree-packet16" and emulated:
            kernel = int(meta["methods"][method]["build_info"]["embree_kernel_width"])
            label = f"{method} (emulated {16 // kernel}x{kernel})"
        assert f"| {label} | primary |" in summary and f"| {label} | shadow |" in summary, (label, summary)
        assert f"| {label} | ao |" in summary and f"| {label} | diffuse |" in summary, (label, summary)
    sampled = json.loads((out / "default-sampled" / "run.json").read_text())
    assert sampled["status"] == "complete" and sampled["frames_done"] == 2
    assert set(sampled["methods"]) == set(METHODS)
    # The GL kernels on the OQ method's GL context: one renderer, one clock, rays cast in every row.
    renderer = meta["methods"]["oq"]["description"]["gl_renderer"]
    for name in ("default", "default-sampled"):
        with open(out / name / "frames.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        oq_clocks = {r["clock"] for r in rows if r["method"] == "oq"}
        for method in GL_KERNELS:
            desc = json.loads((out / name / "run.json").read_text())["methods"][method]["description"]
            assert desc["gl_renderer"] == renderer, desc
            mine = [r for r in rows if r["method"] == method]
            types = {"primary", "shadow"} if name == "default" else {"ao", "diffuse"}
            assert {r["ray_type"] for r in mine} == types, mine
            assert all(float(r["mrays_s"]) > 0 and r["clock"] in oq_clocks for r in mine), mine
    assert sampled["ray_plan"]["ray_types"]["ao"]["samples"] == 2 == sampled["ray_plan"]["ray_types"]["diffuse"]["samples"]
    gpu = (out / "gpu.txt").read_text()
    assert "git: " in gpu and "nvidia EGL: " in gpu
