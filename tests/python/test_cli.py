"""End-to-end checks of the oqbench command line: output shape, metadata, errors, interruption."""
import csv
import json
import os
import pathlib
import signal
import subprocess
import time

import pytest

from conftest import OQTOOLS

ROOT = pathlib.Path(__file__).resolve().parents[2]

SMALL = ["--set", "render.width=64", "--set", "render.height=48", "--set", "scene.object_triangles=2000",
         "--set", "camera.frames=3", "--no-progress"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_default_run_writes_rows_and_metadata(run, tmp_path):
    out = tmp_path / "out"
    p = run(*SMALL, "--out", out, "--set", 'run.methods=["embree-single","embree-packet16","truth"]',
            "--set", 'run.ray_types=["primary","shadow"]')
    assert p.returncode == 0, p.stderr
    rows = read_csv(out / "frames.csv")
    assert len(rows) == 3 * 3 * 2  # frames x methods x ray types (one bounce each: max_depth has no effect)
    assert {r["bounce"] for r in rows} == {"0"}
    assert {r["method"] for r in rows} == {"embree-single", "embree-packet16", "truth"}
    assert {r["ray_type"] for r in rows} == {"primary", "shadow"}
    for r in rows:
        assert r["scene"] == "default-room"
        assert int(r["width"]) == 64 and int(r["height"]) == 48
        assert float(r["cast_ms"]) > 0 and float(r["mrays_s"]) > 0
        assert r["clock"] == "cpu_wall"
        if r["ray_type"] == "primary":
            assert int(r["rays"]) == 64 * 48
            assert float(r["hit_agreement"]) >= 0.9996  # measured 1.0: one ray of 3,072 allowed
        else:
            assert 0 < int(r["rays"]) <= 64 * 48
            assert float(r["shadow_agreement"]) >= 0.9996
        assert float(r["psnr_db"]) >= 130  # measured 143 dB (float rounding)
    truth = [r for r in rows if r["method"] == "truth"]
    assert all(int(r["box_tests"]) > 0 and int(r["tri_tests"]) > 0 for r in truth)
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == 3
    for key in ("oqbench", "machine", "libraries", "config", "scene", "methods", "summary", "csv_columns"):
        assert key in meta
    assert meta["oqbench"]["git_revision"]
    assert meta["machine"]["hardware_threads"] >= 1 and meta["machine"]["cpu_model"]
    assert meta["libraries"]["embree"].startswith("3.")
    assert meta["scene"]["triangles"] > 2000
    assert meta["config"]["render"]["width"] == 64
    assert set(meta["methods"]) == {"embree-single", "embree-packet16", "truth"}
    assert meta["csv_columns"] == list(rows[0].keys())
    # Every column is documented in docs/output.md's table, and the error columns say what went
    # wrong: the Embree tracers and truth agree here, so nothing is wrong.
    doc = (ROOT / "docs" / "output.md").read_text()
    for column in rows[0].keys():
        assert f"`{column}`" in doc, column
    for r in rows:
        if r["ray_type"] == "primary":
            assert int(r["wrong_hits"]) == 0
            assert float(r["t_rel_err_max"]) <= 1e-6  # measured 8.4e-7 (Embree float t vs truth double t)
            assert r["false_occlusion"] == "" and r["false_light"] == ""
        else:
            assert float(r["false_occlusion"]) <= 4e-4 and float(r["false_light"]) <= 4e-4  # measured 0
            assert r["wrong_hits"] == ""


def test_images_are_written_on_request(run, tmp_path):
    out = tmp_path / "img"
    p = run(*SMALL, "--out", out, "--set", "run.images=true", "--set", 'run.methods=["embree-packet8"]',
            "--set", 'run.ray_types=["primary","shadow"]')
    assert p.returncode == 0, p.stderr
    names = sorted(x.name for x in (out / "images").iterdir())
    assert "default-room-embree-packet8-f0000.png" in names
    assert "default-room-embree-packet8-f0002.exr" in names
    assert "default-room-groundtruth-f0000.png" in names
    # The error heat map: the Embree tracer agrees with truth, so it is truth's image in grey (no
    # red, orange or yellow pixel).
    assert "default-room-embree-packet8-errors-f0000.png" in names
    from PIL import Image  # the pinned requirements' Pillow
    heat = Image.open(out / "images" / "default-room-embree-packet8-errors-f0000.png").convert("RGB")
    assert all(r == g == b for r, g, b in heat.get_flattened_data())


def test_bad_config_is_one_line_error(run, tmp_path):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("[render]\nwidth = 64\nheigth = 48\n")
    p = run("run", cfg)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert "bad.toml:3:" in lines[0] and "render.heigth" in lines[0]


def test_unknown_method_and_missing_scene(run, tmp_path):
    p = run(*SMALL, "--set", 'run.methods=["embree-packet32"]')
    assert p.returncode == 2 and "embree-packet32" in p.stderr and "known:" in p.stderr
    p = run(*SMALL, "--set", "scene.path=/nonexistent/scene.obj")
    assert p.returncode == 2 and "/nonexistent/scene.obj" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("args,says", [
    (["--bogus"], "--bogus"),                                   # CLI11's own code: 109
    (["--out", "a", "--out", "b"], "--out"),                    # CLI11's own code: 114
    (["run", "x.toml", "y.toml"], "y.toml"),                    # an extra positional
    (["embree-loop", "--frames", "-3"], "--frames"),            # a check that fails
    (["nosuchcommand"], "nosuchcommand"),
], ids=["unknown-option", "repeated-option", "extra-argument", "negative-frames", "unknown-command"])
def test_every_command_line_error_exits_2_with_one_line(run, args, says):
    p = run(*args)
    assert p.returncode == 2, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("oqbench: error: ") and says in lines[0], p.stderr


def test_help_still_exits_0(run):
    p = run("--help")
    assert p.returncode == 0 and "embree-loop" in p.stdout


@pytest.mark.parametrize("obj,says", [("", "no faces"),
                                      ("v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n", "no triangle of non-zero area")],
                         ids=["empty", "all-degenerate"])
def test_a_scene_without_area_is_a_scene_error(run, tmp_path, obj, says):
    path = tmp_path / "flat.obj"
    path.write_text(obj)
    p = run("--set", f'scene.path="{path}"', "--no-progress")
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and says in lines[0], p.stderr
    assert "camera" not in lines[0]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_interrupt_keeps_completed_frames(oqbench, tmp_path, sig):
    """Ctrl-C and SIGTERM alike: the run stops after its frame, exits 130 (documented), keeps every
    completed frame whole and says so in run.json."""
    out = tmp_path / "int"
    args = [str(oqbench), "--out", str(out), "--no-progress", "--set", "render.width=160", "--set",
            "render.height=120", "--set", "scene.object_triangles=2000", "--set", "camera.frames=100000",
            "--set", 'run.methods=["truth"]', "--set", 'run.ray_types=["primary","shadow"]']
    proc = subprocess.Popen(args, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv_path = out / "frames.csv"
    deadline = time.time() + 120
    while time.time() < deadline:
        if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 5:
            break
        time.sleep(0.1)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "interrupted after" in err
    rows = read_csv(csv_path)
    assert len(rows) >= 4 and len(rows) % 2 == 0  # whole frames only
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "interrupted"
    assert meta["frames_done"] == len(rows) // 2


def test_whitted_rows_per_ray_type_and_bounce(run, tmp_path):
    out = tmp_path / "whitted"
    p = run(*SMALL, "--out", out, "--set", 'run.methods=["embree-packet16","truth"]', "--set", "render.max_depth=2")
    assert p.returncode == 0, p.stderr
    rows = read_csv(out / "frames.csv")
    kinds = {(r["ray_type"], int(r["bounce"])) for r in rows}
    # the default room has a mirror and a glass sphere: every type, bounces up to max_depth
    assert kinds == {("primary", 0), ("shadow", 0), ("shadow", 1), ("shadow", 2), ("reflection", 0),
                     ("reflection", 1), ("refraction", 0), ("refraction", 1)}
    for r in rows:
        assert float(r["psnr_db"]) >= 130  # measured 143 dB
        if r["ray_type"] == "shadow":
            assert float(r["shadow_agreement"]) >= 0.9996  # measured 1.0
        else:
            assert float(r["hit_agreement"]) >= 0.9996
    meta = json.loads((out / "run.json").read_text())
    assert meta["ray_plan"]["ray_types"]["refraction"]["run"] is True
    assert meta["config"]["render"]["max_depth"] == 2


def test_scene_without_glass_casts_no_refraction_rays(run, tmp_path):
    obj = tmp_path / "quads.obj"
    obj.write_text("v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nv -1 0 -3\nv 1 0 -3\nv 1 2 -3\nv -1 2 -3\n"
                   "f 1 2 3 4\nf 5 6 7 8\n")
    cfg = tmp_path / "quads.toml"
    cfg.write_text(f'[scene]\npath = "{obj}"\nlight = [0, 1.5, 0]\n[camera]\nposition = [0, 1, 3]\n'
                   'look_at = [0, 0.5, -1]\nframes = 2\n[render]\nwidth = 32\nheight = 24\n'
                   '[run]\nmethods = ["embree-packet4", "truth"]\nray_types = ["primary", "shadow", "refraction"]\n')
    out = tmp_path / "noglass"
    p = run("run", cfg, "--out", out, "--no-progress")
    assert p.returncode == 0, p.stderr
    assert "refraction" in p.stderr and "warning" in p.stderr
    rows = read_csv(out / "frames.csv")
    refr = [r for r in rows if r["ray_type"] == "refraction"]
    assert len(refr) == 2 * 2 and all(int(r["rays"]) == 0 for r in refr)  # frames x methods, zero rays
    assert not [r for r in rows if r["ray_type"] == "reflection"]  # not asked for, not produced
    plan = json.loads((out / "run.json").read_text())["ray_plan"]["ray_types"]
    assert plan["refraction"]["run"] is False and plan["refraction"]["reason"]
    assert plan["reflection"]["run"] is False


def test_gpu_memory_only_for_what_the_scene_needs(run, tmp_path):
    """A scene without glass or mirrors: no optical channel, no reflection targets or rays; the
    same scene with a mirror gets exactly those (run.json's memory, the CSV's gpu_peak_bytes)."""
    w, h = 32, 24
    runs = {}
    for name, illum in (("plain", 2), ("mirror", 3)):
        d = tmp_path / name
        d.mkdir()
        (d / "m.mtl").write_text(f"newmtl wall\nKd 0.7 0.7 0.7\nKs 0.8 0.8 0.8\nillum {illum}\n")
        (d / "q.obj").write_text("mtllib m.mtl\nusemtl wall\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\n"
                                 "v -1 0 -3\nv 1 0 -3\nv 1 2 -3\nv -1 2 -3\nf 1 2 3 4\nf 5 6 7 8\n")
        cfg = d / "q.toml"
        cfg.write_text(f'[scene]\npath = "{d / "q.obj"}"\nlight = [0, 1.5, 0]\n[camera]\nposition = [0, 1, 3]\n'
                       f'look_at = [0, 0.5, -1]\nframes = 2\n[render]\nwidth = {w}\nheight = {h}\n'
                       '[run]\nmethods = ["oq", "embree-packet16"]\n'
                       'ray_types = ["primary", "shadow", "reflection"]\nframe_path = true\n[oq]\nframe_reflections = 1\n')
        p = run("run", cfg, "--out", d / "out", "--no-progress")
        assert p.returncode == 0, p.stderr
        meta = json.loads((d / "out" / "run.json").read_text())
        runs[name] = (meta, read_csv(d / "out" / "frames.csv"))
    (plain, plain_rows), (mirror, mirror_rows) = runs["plain"], runs["mirror"]
    assert not {"mirror", "transparency", "ior"} & set(plain["ray_plan"]["gbuffer_channels"])
    assert "mirror" in mirror["ray_plan"]["gbuffer_channels"]
    pm, mm = plain["methods"]["oq"]["memory"], mirror["methods"]["oq"]["memory"]
    assert pm["gpu_total_bytes"] == sum(v for k, v in pm.items() if k not in ("gpu_total_bytes", "gpu_peak_bytes"))
    assert pm["gpu_peak_bytes"] >= pm["gpu_total_bytes"] > 0 and pm["gpu_scene_bytes"] > 0
    # Exact surface: depth, normal, diffuse, specular, two triangle-id targets at 4 bytes a pixel;
    # with the mirror the optical channel (RGB16F, or RGBA16F where RGB16F is not renderable).
    assert pm["gpu_gbuffer_bytes"] == w * h * 24
    assert mm["gpu_gbuffer_bytes"] - pm["gpu_gbuffer_bytes"] in (w * h * 6, w * h * 8)
    assert mm["gpu_frame_bytes"] - pm["gpu_frame_bytes"] == w * h * 16  # reflected light, weights
    assert mm["gpu_rays_bytes"] > pm["gpu_rays_bytes"]  # reflection rays (frame and CPU-built)
    assert plain["peak_rss_bytes"] > 0
    for rows in (plain_rows, mirror_rows):
        assert all(int(r["gpu_peak_bytes"]) > 0 for r in rows if r["method"] == "oq" and r["rays"] != "0")
        assert all(r["gpu_peak_bytes"] == "" for r in rows if r["method"] != "oq")
    assert all(r["rays"] == "0" for r in plain_rows if r["ray_type"] == "reflection")


def test_zero_rows_say_why(run, tmp_path):
    obj = tmp_path / "tri.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    out = tmp_path / "why"
    p = run("--out", out, "--no-progress", "--set", f'scene.path="{obj}"', "--set", "render.width=8",
            "--set", "render.height=6", "--set", "camera.frames=1", "--set", 'run.methods=["truth"]',
            "--set", 'run.ray_types=["primary","reflection"]')
    assert p.returncode == 0, p.stderr
    refl = [r for r in read_csv(out / "frames.csv") if r["ray_type"] == "reflection"]
    assert len(refl) == 1 and refl[0]["rays"] == "0" and refl[0]["clock"] == "none"
    assert "mirror" in refl[0]["note"]


def test_oq_frame_rows_have_every_pass_and_match_truth(run, tmp_path):
    out = tmp_path / "frame"
    p = run(*SMALL, "--out", out, "--set", 'run.methods=["oq"]', "--set", 'run.ray_types=[]', "--set", "run.frame_path=true")
    assert p.returncode == 0, p.stderr
    rows = read_csv(out / "frames.csv")
    assert len(rows) == 3 and all(r["ray_type"] == "frame" for r in rows)
    for r in rows:
        assert r["clock"] == "cpu_finish"  # llvmpipe: CPU clock after glFinish
        for p_ in ("gbuffer", "shading", "ray_init", "render_visible", "query", "composite"):
            assert r[f"pass_{p_}_ms"] != "", p_
        # The rasterized frame against truth's direct light with shadows. Measured: 57.9 dB (8-bit
        # frame), 1.0 of its own shadow rays confirmed, 0.99967 of the lit decisions (1 edge pixel).
        assert float(r["psnr_db"]) >= 55
        assert float(r["frame_shadow_agreement"]) >= 0.9996
        assert float(r["frame_shadow_agreement_exact"]) >= 0.999
    assert int(rows[-1]["queries"]) < int(rows[0]["queries"])  # the QPH is kept across frames


def test_oq_and_reference_keys_reach_the_methods(run, tmp_path):
    """Every [oq] / [reference] key that changes the work must reach the method: run.json records
    it, and the work counters move. A dropped key would make every sweep point identical."""
    base = [*SMALL, "--set", 'run.methods=["oq","embree-packet16","truth"]', "--set", 'run.ray_types=["primary"]']
    p = run(*base, "--out", tmp_path / "default")
    assert p.returncode == 0, p.stderr
    changed = {"oq.max_leaf_triangles": "3", "oq.bvh_bins": "8", "oq.sph_depth": "2", "oq.min_patch_pixels": "9",
               "oq.split": '"first_sph"', "oq.temporal_coherence": "false", "oq.requery_probability": "0.5",
               "oq.query_batch": "7", "oq.seed": "42", "oq.frame_surface": '"gbuffer"',
               "reference.embree_robust": "false", "reference.truth_max_leaf_triangles": "2"}
    sets = [a for k, v in changed.items() for a in ("--set", f"{k}={v}")]
    p = run(*base, *sets, "--out", tmp_path / "changed")
    assert p.returncode == 0, p.stderr
    meta = json.loads((tmp_path / "changed" / "run.json").read_text())
    oq = meta["methods"]["oq"]
    info, desc = oq["build_info"], oq["description"]
    assert info["bvh_max_leaf_triangles"] == 3 and info["bvh_bins"] == 8
    assert info["oq_sph_depth"] == 2 and info["oq_min_patch_pixels"] == 9
    assert info["oq_requery_probability"] == 0.5 and info["oq_query_batch"] == 7 and info["oq_seed"] == 42
    assert desc["oq_split"] == "first_sph" and desc["oq_temporal_coherence"] == "false"
    assert desc["oq_frame_surface"] == "gbuffer"
    assert meta["methods"]["embree-packet16"]["build_info"]["embree_robust"] == 0
    assert meta["methods"]["truth"]["build_info"]["bvh_max_leaf_triangles"] == 2
    for k, v in changed.items():  # and the resolved config says so
        section, key = k.split(".")
        assert str(meta["config"][section][key]).lower().strip('"') == v.strip('"'), k

    def work(folder, method, col):
        return [int(r[col]) for r in read_csv(tmp_path / folder / "frames.csv") if r["method"] == method]
    # The work moved: smaller leaves, a shallower SPH, no coherence.
    assert work("changed", "oq", "queries") != work("default", "oq", "queries")
    assert work("changed", "oq", "tri_tests") != work("default", "oq", "tri_tests")
    assert work("changed", "truth", "tri_tests") != work("default", "truth", "tri_tests")


# Every moving path type, on the default room. The signatures are three views inside the room,
# written by encode_aila_laine_signature (renderer/camera/aila_laine_signature.hpp).
CAMERA_PATHS = {
    "keyframes": '[camera]\ntype = "keyframes"\nframes = 4\n'
                 '[[camera.keyframes]]\nposition = [0, 1.7, 4.2]\nlook_at = [0, 1.3, -1.5]\n'
                 '[[camera.keyframes]]\nposition = [1.0, 1.5, 3.0]\n'
                 '[[camera.keyframes]]\nposition = [-1.0, 1.9, 2.5]\nlook_at = [0.5, 1.0, -1.5]\n',
    "orbit": '[camera]\ntype = "orbit"\nframes = 4\ncenter = [0, 1.3, 0]\nradius = 2.5\nheight = 0.3\n'
             'start_angle = 10\nend_angle = 100\n',
    "signature": '[camera]\ntype = "signature"\nframes = 3\nsignatures = [\n'
                 '  "//////OaNqz/aNaV/05//////bUvXx18/////////Q10BnAHx////G10/",\n'
                 '  "///kz////kz////E/05tsssy1tsssx18/////////Q10BnAHx////G10/",\n'
                 '  "OaNaz1/////0///7/05ZYY3z/tfsfy18/////////Q10BnAHx////G10/",\n]\n',
}


@pytest.mark.parametrize("kind", sorted(CAMERA_PATHS))
def test_moving_camera_paths_run_end_to_end(run, tmp_path, kind):
    """Each moving camera path runs through oqbench: every frame sees something else (the primary
    hits' work differs frame to frame), and every method still agrees with truth on every frame."""
    cfg = tmp_path / f"{kind}.toml"
    cfg.write_text('[scene]\npath = "builtin:default-room"\nobject_triangles = 2000\n'
                   '[render]\nwidth = 64\nheight = 48\n' + CAMERA_PATHS[kind])
    frames = 3 if kind == "signature" else 4
    out = tmp_path / kind
    p = run("run", cfg, "--out", out, "--no-progress", "--set", 'run.methods=["oq","embree-packet16","truth"]',
            "--set", 'run.ray_types=["primary","shadow"]')
    assert p.returncode == 0, p.stderr
    rows = read_csv(out / "frames.csv")
    assert sorted({int(r["frame"]) for r in rows}) == list(range(frames))
    truth = [r for r in rows if r["method"] == "truth" and r["ray_type"] == "primary"]
    assert len({int(r["box_tests"]) for r in truth}) == frames  # a different view every frame
    assert all(int(r["hits"]) == 64 * 48 for r in truth)  # inside the closed room: every ray hits
    for r in rows:
        ag = r["hit_agreement"] if r["ray_type"] == "primary" else r["shadow_agreement"]
        assert float(ag) >= 0.9996, r  # measured 1.0
    assert json.loads((out / "run.json").read_text())["config"]["camera"]["type"] == kind


def test_a_failed_run_says_failed_with_its_error(run, tmp_path):
    """A run that throws after it started (here: a GL device that does not exist) leaves run.json
    saying "failed" with the error, not "running"; the exit status is 1 and the message one line."""
    out = tmp_path / "fail"
    p = run(*SMALL, "--out", out, "--set", 'gl.backend="egl-device"', "--set", "gl.device=99")
    assert p.returncode == 1, p.stderr
    assert p.stderr.strip().splitlines()[-1].startswith("oqbench: error: ")
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "failed" and meta["frames_done"] == 0
    assert "device index 99" in meta["error"] and meta["error"] in p.stderr
    assert (out / "frames.csv").read_text().startswith("scene,method,")  # the header, no torn row


# ------------------------------------------------------------------------ approximate render settings
# A floor and, 5 cm above it, a plate that shades the floor below it from a light high above; the
# camera looks into the gap under the plate with a narrow field of view.
GAP_OBJ = """\
v -2 0 -2
v 2 0 -2
v 2 0 2
v -2 0 2
v -1 0.05 -1
v 1 0.05 -1
v 1 0.05 1
v -1 0.05 1
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
"""
GAP_TOML = """\
[scene]
path = "gap.obj"
light = [0.0, 3.0, 0.0]
[render]
width = 64
height = 48
[camera]
type = "static"
frames = 1
position = [0.0, 0.025, 4.0]
look_at = [0.0, 0.02, 0.0]
fov = 5.0
[run]
methods = ["embree-packet16"]
ray_types = ["primary", "shadow"]
"""


def shadow_row(out):
    return next(r for r in read_csv(out / "frames.csv") if r["ray_type"] == "shadow" and r["bounce"] == "0")


def test_ray_offset_scale_leaks_light_through_thin_gaps(run, tmp_path):
    (tmp_path / "gap.obj").write_text(GAP_OBJ)
    (tmp_path / "gap.toml").write_text(GAP_TOML)
    rows = {}
    for scale in (1, 0, 2000):  # 2000 x the rule: about 11 cm, above the 5 cm plate
        out = tmp_path / f"s{scale}"
        p = run("run", "gap.toml", "--out", out, "--no-progress", "--set", f"render.ray_offset_scale={scale}")
        assert p.returncode == 0, p.stderr
        rows[scale] = shadow_row(out)
    # The exact rule: the run is its own reference, nothing is wrong.
    assert float(rows[1]["ref_false_light"]) == 0 and float(rows[1]["ref_false_occlusion"]) == 0
    assert float(rows[1]["psnr_ref_db"]) > 150  # measured 163 dB (float rounding of the Embree hits)
    # 2000 x: the floor under the plate is lit. The same-ray columns cannot see it (truth casts the
    # same leaking rays), the reference's can.
    assert float(rows[2000]["shadow_agreement"]) >= 0.9995
    assert float(rows[2000]["ref_false_light"]) > 0.25, rows[2000]["ref_false_light"]  # measured 0.333
    assert float(rows[2000]["psnr_ref_db"]) < 25  # measured 17.1 dB (163 dB with the exact rule)
    # No offset: the origins lie on their surfaces and the lit floor shadows itself (acne).
    assert float(rows[0]["ref_false_occlusion"]) > 0.25, rows[0]["ref_false_occlusion"]  # measured 0.333


def test_resolution_scale_and_deep_reference(run, tmp_path):
    def go(name, *sets):
        out = tmp_path / name
        args = []
        for s in sets:
            args += ["--set", s]
        p = run(*SMALL, "--out", out, "--set", 'run.methods=["embree-packet16"]', "--set", "camera.frames=1", *args)
        assert p.returncode == 0, p.stderr
        return {(r["ray_type"], r["bounce"]): r for r in read_csv(out / "frames.csv")}, json.loads(
            (out / "run.json").read_text())
    full, _ = go("full")
    half, meta = go("half", "render.resolution_scale=0.5")
    nearest, _ = go("nearest", "render.resolution_scale=0.5", 'render.reconstruction="nearest"')
    shallow, _ = go("shallow", "render.max_depth=1")
    flat, _ = go("flat", "render.max_depth=0")
    plain, _ = go("plain", "run.deep_reference=false")
    weak, _ = go("weak", "shading.min_throughput=0.3")
    faint, _ = go("faint", "shading.min_throughput=0.9")
    primary = ("primary", "0")
    assert (int(half[primary]["width"]), int(half[primary]["height"]), int(half[primary]["rays"])) == (32, 24, 32 * 24)
    assert meta["config"]["render"]["resolution_scale"] == 0.5
    # Against the deep full-resolution reference: fewer pixels and fewer bounces cost accuracy.
    ref = {k: float(v[primary]["psnr_ref_db"]) for k, v in
           {"full": full, "half": half, "nearest": nearest, "shallow": shallow}.items()}
    assert ref["half"] < ref["full"] - 3 and ref["nearest"] < ref["full"] - 3, ref
    assert ref["half"] != ref["nearest"]
    # max_depth 1 against depth 8: measured 21.6 dB, the default 3 53.7 dB.
    assert ref["full"] - 35 < ref["shallow"] < ref["full"] - 25, ref
    # max_depth 0 casts no reflection or refraction rays, but its reference still has the mirror
    # and the glass (the reference once had none, and the run was its own exact reference).
    ref["flat"] = float(flat[primary]["psnr_ref_db"])
    assert ref["flat"] < ref["shallow"] - 3, ref  # measured 17.8 dB at 0, 21.6 dB at 1, 53.7 dB at 3
    # min_throughput: rays whose weight is under it are not cast (reflection and refraction rays
    # of bounces 0-2, 304/160/161/160/168/160 at the default 0.001; 149/158/0/157/8/0 at 0.3;
    # 144/0/0/0/0/0 at 0.9), and the image loses what they brought: measured 36.0 and 20.9 dB
    # against the reference (53.7 at 0.001).
    def secondary_rays(rows):
        return sum(int(r["rays"]) for (t, _), r in rows.items() if t in ("reflection", "refraction"))
    assert secondary_rays(faint) < secondary_rays(weak) < secondary_rays(full)
    # (within 10%: the rays come from embree-packet16's hits, whose ties follow Embree's ISA)
    assert abs(secondary_rays(weak) - 472) < 47 and abs(secondary_rays(faint) - 144) < 14
    assert 33 < float(weak[primary]["psnr_ref_db"]) < 39 and 18 < float(faint[primary]["psnr_ref_db"]) < 23
    # Without the deep reference (and without approximations) the reference is truth itself.
    assert float(plain[primary]["psnr_ref_db"]) > 120 and float(full[primary]["psnr_ref_db"]) < 100
    assert float(half[primary]["hit_agreement"]) >= 0.9996  # the rays it casts are right


def test_approximate_settings_at_their_exact_values_change_nothing(run, tmp_path):
    """Every approximate setting given at its exact value reproduces the default run bit for bit:
    every column but the times."""
    exact = ["oq.visibility_threshold=0", "oq.query_stride=1", "oq.invisible_requery_interval=1",
             "oq.robust_numerics=true", 'oq.frame_depth="auto"', "render.ray_offset_scale=1",
             "render.resolution_scale=1", "reference.embree_robust=true"]
    outs = {}
    for name, sets in (("default", []), ("explicit", exact)):
        args = [*SMALL, "--out", tmp_path / name, "--set", 'run.methods=["oq","embree-packet16","truth"]',
                "--set", 'run.ray_types=["primary","shadow","reflection","refraction"]', "--set", "run.frame_path=true"]
        for s in sets:
            args += ["--set", s]
        p = run(*args)
        assert p.returncode == 0, p.stderr
        outs[name] = read_csv(tmp_path / name / "frames.csv")
    timed = {"cast_ms", "wall_ms", "mrays_s", "build_ms"}
    strip = [[{k: v for k, v in r.items() if k not in timed and not (k.startswith("pass_") and k.endswith("_ms"))}
              for r in rows] for rows in outs.values()]
    assert len(strip[0]) == len(strip[1]) > 20
    assert strip[0] == strip[1]


# ---------------------------------------------------------------------------------------- --resume
RESUME = ["--no-progress", "--set", "render.width=64", "--set", "render.height=48", "--set",
          "scene.object_triangles=2000", "--set", 'run.methods=["oq","embree-packet16"]',
          "--set", 'run.ray_types=["primary","shadow"]', "--set", "run.frame_path=true"]
TIMED = {"cast_ms", "wall_ms", "mrays_s", "build_ms"}


def untimed(rows):
    return [{k: v for k, v in r.items() if k not in TIMED and not (k.startswith("pass_") and k.endswith("_ms"))}
            for r in rows]


def start_and_stop(oqbench, tmp_path, out, frames, stop_after, sig, args=()):
    """Runs `frames` frames and stops the run with `sig` once exactly `stop_after` frames are done,
    at a failpoint (bench/failpoint.hpp) rather than by watching the clock: SIGKILL at the start of
    the next frame, or SIGINT (as Ctrl-C) at the start of the last kept one, which then completes."""
    point = f"frame:{stop_after + 1}" if sig == signal.SIGKILL else f"frame:{stop_after}:int"
    assert sig in (signal.SIGKILL, signal.SIGINT)
    p = subprocess.run([str(oqbench), *map(str, args), *RESUME, "--set", f"camera.frames={frames}",
                        "--out", str(out)], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                       env={**os.environ, "OQBENCH_FAILPOINT": point}, stdin=subprocess.DEVNULL)
    return p.returncode


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["kill-9", "SIGINT"])
def test_resume_continues_a_stopped_run_with_the_same_counters(oqbench, run, tmp_path, sig):
    """kill -9 (or Ctrl-C) in the middle, then --resume: the earlier frames are replayed untimed
    through the OQ method, so every row of every frame equals an uninterrupted run's, counters of
    its kept query-pair hierarchies included."""
    frames = 8
    full = tmp_path / "full"
    p = run(*RESUME, "--set", f"camera.frames={frames}", "--out", full)
    assert p.returncode == 0, p.stderr
    cut = tmp_path / "cut"
    rc = start_and_stop(oqbench, tmp_path, cut, frames, 2, sig)
    assert rc == (-9 if sig == signal.SIGKILL else 130)
    meta = json.loads((cut / "run.json").read_text())
    kept = meta["frames_done"]
    assert kept == 2, kept
    assert meta["status"] == ("running" if sig == signal.SIGKILL else "interrupted")
    assert meta["process"]["pid"] > 0 and meta["process"]["host"]
    said = subprocess.run([*OQTOOLS, "summarize", str(cut)], capture_output=True,
                          text=True, timeout=60)
    assert said.returncode == 0, said.stderr
    status = next(line for line in said.stdout.splitlines() if line.startswith("status"))
    if sig == signal.SIGKILL:  # a "running" run.json whose process is gone
        assert "killed" in status and "--resume" in status and f"{kept} of {frames}" in status, status
    else:
        assert "interrupted" in status, status
    p = run("run", "--resume", cut)
    assert p.returncode == 0, p.stderr
    assert f"{kept} frames kept, {frames - kept} cast now" in p.stdout
    meta = json.loads((cut / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == frames
    assert [r["frames_kept"] for r in meta["resumed"]] == [kept]
    full_rows, cut_rows = read_csv(full / "frames.csv"), read_csv(cut / "frames.csv")
    assert untimed(cut_rows) == untimed(full_rows)
    later = [r for r in cut_rows if r["method"] == "oq" and r["ray_type"] == "primary" and int(r["frame"]) >= kept]
    first = next(r for r in cut_rows if r["method"] == "oq" and r["ray_type"] == "primary" and r["frame"] == "0")
    assert all(int(r["queries"]) < int(first["queries"]) for r in later)  # the kept QPH, not the roots again
    # The summary covers every frame, the kept ones too.
    summary = {(s["method"], s["ray_type"]): s for s in meta["summary"]}
    assert summary[("oq", "primary")]["frames"] == frames


def test_resume_refuses_what_it_cannot_continue(oqbench, run, tmp_path):
    # A complete run: nothing to resume.
    done = tmp_path / "done"
    assert run(*RESUME, "--set", "camera.frames=2", "--out", done).returncode == 0
    p = run("run", "--resume", done)
    assert p.returncode == 2 and "nothing to resume" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    # The config file changed since the run started.
    cfg = tmp_path / "c.toml"
    cfg.write_text("[render]\nwidth = 64\nheight = 48\n[scene]\nobject_triangles = 2000\n")
    cut = tmp_path / "cut"
    start_and_stop(oqbench, tmp_path, cut, 50, 1, signal.SIGKILL, args=["run", cfg])
    cfg.write_text("[render]\nwidth = 64\nheight = 48\nmax_depth = 1\n[scene]\nobject_triangles = 2000\n")
    p = run("run", "--resume", cut)
    assert p.returncode == 2 and '"config" is not what the run started with' in p.stderr, p.stderr
    # Another build.
    meta = json.loads((cut / "run.json").read_text())
    meta["oqbench"]["git_revision"] = "0" * 40
    (cut / "run.json").write_text(json.dumps(meta))
    p = run("run", "--resume", cut)
    assert p.returncode == 2 and "resume it with that build" in p.stderr
    # Still running: the recorded oqbench process is alive on this host.
    live = tmp_path / "live"
    proc = subprocess.Popen([str(oqbench), *RESUME, "--set", "camera.frames=100000", "--out", str(live)],
                            cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 60
        while not (live / "run.json").exists() and time.time() < deadline:
            time.sleep(0.05)
        p = run("run", "--resume", live)
        assert p.returncode == 2 and "still going" in p.stderr and str(proc.pid) in p.stderr
    finally:
        proc.kill()
        proc.wait()
    # --resume takes nothing else.
    p = run("run", "--resume", live, "--set", "render.width=8")
    assert p.returncode == 2 and "give no CONFIG" in p.stderr
    p = run("run")
    assert p.returncode == 2 and "--resume DIR" in p.stderr
