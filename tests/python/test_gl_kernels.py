"""The GL traversal kernels (docs/gl-kernels.md) in real oqbench runs beside the OQ method.

The default room (mirror, glass, a 2,000-triangle knot) at 96x72, every ray type it needs plus AO
and diffuse rays, oq, both kernels and truth: each kernel agrees with truth on every row of every
type at least as the OQ method does (measured: 1.0 everywhere, as for oq), its Whitted images are
at least as close to truth's as the OQ method's, its rows carry the passes and counters the docs
name, and run.json says it ran on the OQ method's GL renderer with the OQ method's clock.
"""
import csv
import json
import math
import subprocess

import pytest

KERNELS = ("gl-while-while", "gl-speculative-while-while")


@pytest.fixture(scope="module")
def room(oqbench, tmp_path_factory):
    out = tmp_path_factory.mktemp("gl-kernels") / "room"
    p = subprocess.run([str(oqbench), "--out", str(out), "--quiet", "--set", "render.width=96",
                        "--set", "render.height=72", "--set", "camera.frames=2", "--set", "scene.object_triangles=2000",
                        "--set", f'run.methods=["oq","{KERNELS[0]}","{KERNELS[1]}","truth"]',
                        "--set", 'run.ray_types=["primary","shadow","reflection","refraction","ao","diffuse"]',
                        "--set", "render.ao_samples=2", "--set", "render.diffuse_samples=2"],
                       capture_output=True, text=True, timeout=900, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr
    with open(out / "frames.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return rows, json.loads((out / "run.json").read_text())


def rows_of(rows, method):
    return {(r["frame"], r["ray_type"], r["bounce"]): r for r in rows if r["method"] == method}


def agreement(r):
    return float(r["hit_agreement"] or r["shadow_agreement"])


def db(r):
    return math.inf if r["psnr_db"] == "inf" else float(r["psnr_db"])


@pytest.mark.parametrize("kernel", KERNELS)
def test_a_kernel_agrees_with_truth_on_every_ray_type(room, kernel):
    rows, _ = room
    mine, oq = rows_of(rows, kernel), rows_of(rows, "oq")
    assert mine.keys() == oq.keys() and {k[1] for k in mine} >= {"primary", "shadow", "reflection", "refraction",
                                                                   "ao", "diffuse"}
    for key, r in mine.items():
        assert int(r["rays"]) == int(oq[key]["rays"]), key  # the same rays
        assert agreement(r) >= 0.9999 and agreement(r) >= agreement(oq[key]), (key, agreement(r))
        assert db(r) >= db(oq[key]) - 1e-9, (key, r["psnr_db"], oq[key]["psnr_db"])
        assert float(r["cast_ms"]) > 0 and float(r["pass_traverse_ms"]) == pytest.approx(float(r["cast_ms"]))
        assert r["pass_upload_ms"] != "" and r["pass_readback_ms"] != ""
        if int(r["rays"]) > 0:  # counted as truth counts: at least the root's box a ray
            assert int(r["box_tests"]) >= int(r["rays"]) and r["tri_tests"] != ""


@pytest.mark.parametrize("kernel", KERNELS)
def test_a_kernel_runs_on_the_oq_methods_device_and_clock(room, kernel):
    rows, meta = room
    desc, oq = meta["methods"][kernel]["description"], meta["methods"]["oq"]["description"]
    assert desc["gl_renderer"] == oq["gl_renderer"] and desc["gl_backend"] == oq["gl_backend"]
    assert desc["gl_kernel_clock"] == oq["oq_clock"]
    assert {r["clock"] for r in rows if r["method"] == kernel} == {oq["oq_clock"]}
    info = meta["methods"][kernel]["build_info"]
    assert info["bvh_max_leaf_triangles"] == meta["methods"]["oq"]["build_info"]["bvh_max_leaf_triangles"]
    memory = meta["methods"][kernel]["memory"]
    assert memory["gpu_total_bytes"] == memory["gpu_scene_bytes"] + memory["gpu_rays_bytes"] > 0
