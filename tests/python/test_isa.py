"""The main job under each Embree ISA ([reference] embree_isa), end to end, and the inputs Embree
cannot take. The default job (every method, every ray type and the OQ method's frame, 2 frames at
64x48) runs under SSE4.2, AVX2 and the CPU's own ISA, so that a machine with AVX-512 also proves
the paths of one without it (where Embree emulates 16-wide packets as two 8-wide halves, and where
uninitialised packet lanes once aborted every run); every row is checked against the ground truth.
The C++ side (every width and ray type under every ISA the CPU runs) is tests/bench/embree_isa_test.cpp."""
import csv
import json
import pathlib

import pytest

from conftest import oqtools
from oqtools import common
from oqtools.perf import gate

METHODS = ["oq", "embree-single", "embree-packet4", "embree-packet8", "embree-packet16", "truth"]
RAY_TYPES = ["primary", "shadow", "reflection", "refraction"]
JOB = ["--set", "render.width=64", "--set", "render.height=48", "--set", "camera.frames=2", "--no-progress",
       "--set", "run.methods=" + json.dumps(METHODS), "--set", "run.ray_types=" + json.dumps(RAY_TYPES),
       "--set", "run.frame_path=true"]


def cpu_flags():
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("flags"):
            return set(line.split(":", 1)[1].split())
    return set()


def has_avx512():
    return {"avx512f", "avx512dq", "avx512cd", "avx512bw", "avx512vl"} <= cpu_flags()


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("isa", ["sse4.2", "avx2", "auto"])
def test_default_job_under_each_isa(run, tmp_path, isa):
    out = tmp_path / "out"
    p = run(*JOB, "--set", f'reference.embree_isa="{isa}"', "--out", out)
    assert p.returncode == 0, p.stderr
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == 2
    lib = meta["libraries"]
    assert lib["embree_isa"] == isa and meta["config"]["reference"]["embree_isa"] == isa
    used = lib["embree_isa_used"]
    assert used == (lib["embree_cpu_isa"] if isa == "auto" else isa)
    native = lib["embree_native_packet_widths"]
    assert native == {"sse4.2": [1, 4], "avx2": [1, 4, 8], "avx512": [1, 4, 8, 16]}[used]
    for name, width in (("embree-single", 1), ("embree-packet4", 4), ("embree-packet8", 8), ("embree-packet16", 16)):
        m = meta["methods"][name]
        assert m["description"]["embree_isa"] == isa
        assert m["build_info"]["embree_packet_native"] == (1.0 if width in native else 0.0), name
        kernel = max(w for w in native if w <= width)
        assert m["build_info"]["embree_kernel_width"] == kernel, name
        if width > 1:
            want = f"{width}-wide packets, native" if kernel == width else \
                f"{width}-wide packets, emulated as {width // kernel} x {kernel}-wide"
            assert m["description"]["embree_packets"] == want
            # The end-of-run summary names an emulated width.
            assert (f"{name}: {want} (Embree's {used} kernels)" in p.stdout) == (kernel != width), p.stdout

    rows = read_csv(out / "frames.csv")
    # Every method and ray type, every bounce of the room's plan (reflection and refraction to
    # bounce 2, their shadow rays to 3), in both frames; the frame is the OQ method's alone.
    keys = {(r["method"], r["ray_type"], r["bounce"], r["frame"]) for r in rows}
    for frame in ("0", "1"):
        for m in METHODS:
            assert (m, "primary", "0", frame) in keys
            for b in ("0", "1", "2"):
                assert (m, "reflection", b, frame) in keys and (m, "refraction", b, frame) in keys, (m, b)
            for b in ("0", "1", "2", "3"):
                assert (m, "shadow", b, frame) in keys, (m, b)
        assert ("oq", "frame", "0", frame) in keys
    assert len(rows) == 2 * (6 * 11 + 1)
    for r in rows:
        what = (isa, r["method"], r["ray_type"], r["bounce"], r["frame"])
        assert int(r["rays"]) > 0, what
        if r["ray_type"] == "frame":
            # measured 1 and 1 at 64x48 (the frame path's lit decisions against truth's)
            assert float(r["frame_shadow_agreement"]) >= 0.9996, what
            assert float(r["frame_shadow_agreement_exact"]) >= 0.9996, what
            assert float(r["psnr_db"]) >= 55, what  # measured 58.7 dB (the GPU's float shading)
            continue
        if r["ray_type"] == "shadow":
            assert float(r["shadow_agreement"]) >= 0.9996, what  # measured 1.0: one ray of 3,072 allowed
        else:
            assert float(r["hit_agreement"]) >= 0.9996, what  # measured 1.0
        assert float(r["psnr_db"]) >= 130, what  # measured 136.6 dB (SSE4.2) to 138.7 dB (AVX2)


def test_unknown_isa_and_one_this_cpu_lacks(run, tmp_path):
    p = run("--set", 'reference.embree_isa="avx512skx"', "--out", tmp_path / "a")
    assert p.returncode == 2
    assert p.stderr.strip() == ("oqbench: error: <builtin>:1:5: reference.embree_isa: 'avx512skx' is not one of: "
                                "auto, sse2, sse4.2, avx, avx2, avx512")
    assert not (tmp_path / "a").exists()
    if has_avx512():
        pytest.skip("this CPU runs avx512: no ISA left that it lacks")
    cfg = tmp_path / "c.toml"
    cfg.write_text('[scene]\npath = "builtin:default-room"\n[reference]\nembree_isa = "avx512"\n')
    p = run("run", cfg, "--out", tmp_path / "b")
    assert p.returncode == 2
    line = p.stderr.strip()
    assert "\n" not in line
    assert line.startswith(f"oqbench: error: {cfg}:4:14: reference.embree_isa: this CPU does not run Embree's "
                           "'avx512' kernels (it runs up to '"), line


def test_coordinates_beyond_what_embree_takes(run, tmp_path):
    """A scene vertex, the light or a camera position beyond 1e17 is refused before anything is
    cast (Embree's assertion on a ray's origin or direction beyond 1.8e18 would abort)."""
    obj = tmp_path / "far.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 3e20\nf 1 2 3\nf 1 2 4\n")
    cfg = tmp_path / "far.toml"
    cfg.write_text(f'[scene]\npath = "{obj}"\n')
    p = run("run", cfg, "--out", tmp_path / "a")
    assert p.returncode == 2, p.stderr
    assert p.stderr.strip().startswith(f"oqbench: error: {obj}: the scene's coordinates reach 3e+20, beyond +-1e+17")
    assert not (tmp_path / "a").exists()

    p = run("--set", "scene.light=[0.0, -2e17, 0.0]", "--out", tmp_path / "b")
    assert p.returncode == 2
    assert p.stderr.strip() == ("oqbench: error: <builtin>:1:5: scene.light (0, -2e+17, 0) is beyond +-1e+17, the "
                                "range within which every ray stays valid for Embree")

    cam = tmp_path / "cam.toml"
    cam.write_text('[scene]\npath = "builtin:default-room"\n[camera]\ntype = "keyframes"\nframes = 3\n'
                   '[[camera.keyframes]]\ntime = 0\nposition = [0.0, 1.0, 3.0]\nlook_at = [0.0, 1.0, 0.0]\n'
                   '[[camera.keyframes]]\ntime = 1\nposition = [0.0, 1.0, 4e17]\nlook_at = [0.0, 1.0, 0.0]\n')
    p = run("run", cam, "--out", tmp_path / "c")
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip()
    assert line.startswith(f"oqbench: error: {cam}:3:1: camera: the position in frame 1 "), line
    assert line.endswith("is beyond +-1e+17, the range within which every ray stays valid for Embree"), line


def test_gate_compares_embree_ties_within_tolerance_and_everything_else_exactly():
    def row(method, **values):
        r = {c: "" for c in gate.COLUMNS}
        r.update(case="c", method=method, ray_type="primary", bounce="0", frame="0", rays="100",
                 hit_agreement="1", triangle_agreement="0.997396")
        r.update(values)
        return r
    base = [row("embree-packet16"), row("oq", queries="50"), row("truth", box_tests="1000")]
    # Embree's tie choices (AVX-512 Xeon 0.997396, AVX2 EPYC 0.997477, SSE4.2 0.995524): within 0.005.
    assert gate.diff_rows(base, [row("embree-packet16", triangle_agreement="0.995524"), *base[1:]]) == []
    moved = gate.diff_rows(base, [row("embree-packet16", triangle_agreement="0.991"), *base[1:]])
    assert [(m["key"][1], m["column"]) for m in moved] == [("embree-packet16", "triangle_agreement")]
    # Every other method's agreements and every counter are exact: a +1 or a last-digit change fails.
    moved = gate.diff_rows(base, [base[0], row("oq", queries="51", triangle_agreement="0.997397"),
                                        row("truth", box_tests="1001")])
    assert {(m["key"][1], m["column"]) for m in moved} == {("oq", "queries"), ("oq", "triangle_agreement"),
                                                          ("truth", "box_tests")}


@pytest.mark.parametrize("isa", ["sse4.2", "avx2"])
def test_gate_passes_under_a_narrower_isa(oqbench, isa):
    """The committed baseline holds under Embree's SSE4.2 and AVX2 kernels as under the CPU's own,
    so a machine with AVX-512 proves what one without it would see."""
    if not (common.scenes_dir(None) / "sibenik" / "sibenik.obj").is_file():
        pytest.skip("the real scenes are not here: the gate would skip its Sibenik cases")
    p = oqtools("perf", "gate", "--oqbench", oqbench, "--embree-isa", isa)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.startswith("ok: ") and " rows equal " in p.stdout, p.stdout


def test_perf_check_warns_when_the_embree_isa_differs(run, tmp_path):
    """A baseline records the ISA of Embree's kernels; a run under another ISA (other packet widths
    emulated) is compared with a warning, like a run on another CPU."""
    outs = {}
    for isa in ("sse4.2", "avx2"):
        outs[isa] = tmp_path / isa
        p = run("--set", "render.width=32", "--set", "render.height=24", "--set", "camera.frames=2",
                "--set", "scene.object_triangles=2000", "--set", 'run.methods=["embree-packet16"]',
                "--set", 'run.ray_types=["primary"]', "--set", f'reference.embree_isa="{isa}"',
                "--out", outs[isa], "--no-progress")
        assert p.returncode == 0, p.stderr
    base = tmp_path / "base.csv"
    p = oqtools("perf", "check", outs["avx2"], "--baseline", base, "--write-baseline")
    assert p.returncode == 0, p.stdout + p.stderr
    rows = read_csv(base)
    assert {r["embree_isa"] for r in rows} == {"avx2"}
    p = oqtools("perf", "check", outs["sse4.2"], "--baseline", base, "--tolerance", "0.99")
    assert "warning: Embree ISA differs: baseline avx2, run sse4.2" in p.stdout, p.stdout
    p = oqtools("perf", "check", outs["avx2"], "--baseline", base, "--tolerance", "0.99")
    assert "Embree ISA differs" not in p.stdout, p.stdout
