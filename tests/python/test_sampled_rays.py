"""Aila and Laine's AO and diffuse rays in real oqbench runs (docs/sampled-rays.md).

The default room (closed, a 2,000-triangle knot) at 64x48, every method: each casts the same
rays, agrees with truth on them (measured 1.000000 on every row, and PSNR inf: the same images),
and writes one ao and one diffuse row per frame, summed over the samples. The AO image is read
back from its PNG and held to what the room must show: the open floor sees nothing within the
radius (exactly 1), the edges and the contact under the sphere are darker. The same run twice
gives the same rays and work; a sample count of 0 gives the documented zero rows; bad values of
the keys exit 2 naming them. (The analytic cases, the direction distribution and grazing or
degenerate hits are C++ tests: tests/core/hemisphere_samples_test.cpp,
tests/reference/ambient_occlusion_test.cpp; the OQ method's sets, tests/oq/oq_sampled_rays_test.cpp.)
"""
import csv
import json
import math
import pathlib
import re
import subprocess

import numpy as np
import pytest
from PIL import Image

W, H, FRAMES, AO, DIFFUSE = 64, 48, 2, 32, 3
METHODS = ["oq", "embree-single", "embree-packet4", "embree-packet16", "truth"]
BASE = ["--set", f"render.width={W}", "--set", f"render.height={H}", "--set", f"camera.frames={FRAMES}",
        "--set", "scene.object_triangles=2000", "--set", "run.methods=" + json.dumps(METHODS),
        "--set", 'run.ray_types=["primary","ao","diffuse"]', "--set", f"render.ao_samples={AO}",
        "--set", f"render.diffuse_samples={DIFFUSE}", "--quiet"]
TIMES = {"cast_ms", "wall_ms", "build_ms", "mrays_s"}


def untimed(row: dict) -> dict:
    return {k: v for k, v in row.items() if k not in TIMES and not (k.startswith("pass_") and k.endswith("_ms"))}


def oqbench_run(oqbench, out: pathlib.Path, *extra) -> list[dict]:
    p = subprocess.run([str(oqbench), *BASE, *extra, "--out", str(out)], capture_output=True, text=True,
                       timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr
    with open(out / "frames.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def sampled_run(oqbench, tmp_path_factory):
    out = tmp_path_factory.mktemp("sampled") / "run"
    rows = oqbench_run(oqbench, out, "--set", "run.images=true", "--set", "run.image_frames=[1]")
    return out, rows


def rows_of(rows, ray_type):
    return [r for r in rows if r["ray_type"] == ray_type]


def test_one_row_per_frame_method_and_type_summed_over_the_samples(sampled_run):
    out, rows = sampled_run
    meta = json.loads((out / "run.json").read_text())
    plan = meta["ray_plan"]["ray_types"]
    assert (plan["ao"]["samples"], plan["diffuse"]["samples"]) == (AO, DIFFUSE)
    assert plan["ao"]["radius"] == pytest.approx(1.5, rel=1e-6)  # a tenth of the room's diagonal
    assert meta["memory_estimate"]["sampled_sets"] == AO + DIFFUSE
    # run.json's summary (and the console's) judges an ao row by its occlusion agreement
    summary = {(e["method"], e["ray_type"]): e for e in meta["summary"]}
    for m in METHODS:
        assert summary[(m, "ao")]["min_agreement"] == 1.0 and summary[(m, "diffuse")]["min_agreement"] == 1.0, m
    for ray_type, samples in (("ao", AO), ("diffuse", DIFFUSE)):
        got = rows_of(rows, ray_type)
        assert sorted((int(r["frame"]), r["method"]) for r in got) == sorted(
            (f, m) for f in range(FRAMES) for m in METHODS)
        for r in got:
            assert r["bounce"] == "0"
            # the closed room: every primary ray hits, so every pixel has every sample's ray
            assert int(r["rays"]) == samples * W * H, r
            assert float(r["cast_ms"]) > 0


def test_every_method_casts_the_same_rays_and_agrees_with_truth(sampled_run):
    _, rows = sampled_run
    for f in range(FRAMES):
        truth = {r["ray_type"]: r for r in rows if r["method"] == "truth" and int(r["frame"]) == f}
        for r in rows_of(rows, "ao") + rows_of(rows, "diffuse"):
            if int(r["frame"]) != f:
                continue
            t = truth[r["ray_type"]]
            assert (r["rays"], r["hits"]) == (t["rays"], t["hits"]), r
            agreement = "shadow_agreement" if r["ray_type"] == "ao" else "hit_agreement"
            # measured 1.000000 on every row; the bar is 0.9999
            assert float(r[agreement]) >= 0.9999, r
            assert float(r["psnr_db"]) == math.inf, r  # its AO / diffuse-hit image is truth's
            for c, v in r.items():
                assert v.lower() != "nan", (c, r)
    ao, diffuse = truth_rows = [next(r for r in rows if r["method"] == "truth" and r["ray_type"] == t)
                                for t in ("ao", "diffuse")]
    # AO rays stop at the radius: most find nothing; diffuse rays are unbounded: in a closed room
    # every one hits
    assert 0 < int(ao["hits"]) < 0.3 * int(ao["rays"])
    assert int(diffuse["hits"]) == int(diffuse["rays"])
    for r in truth_rows:
        assert int(r["box_tests"]) > int(r["rays"]) and int(r["tri_tests"]) > 0
    for r in rows_of(rows, "ao") + rows_of(rows, "diffuse"):
        if r["method"] == "oq":
            assert int(r["queries"]) > 0 and int(r["box_tests"]) > 0 and int(r["tri_tests"]) > 0


def grey(path):
    return np.asarray(Image.open(path).convert("L"), dtype=float) / 255.0


def test_the_ao_image_shows_the_room(sampled_run):
    out, _ = sampled_run
    images = out / "images"
    truth = grey(images / "default-room-groundtruth-ao-f0001.png")
    for m in METHODS[:-1]:  # the same rays answered the same way: the same image, pixel for pixel
        assert np.array_equal(grey(images / f"default-room-{m}-ao-f0001.png"), truth), m
        assert np.array_equal(grey(images / f"default-room-{m}-diffuse-f0001.png"),
                              grey(images / "default-room-groundtruth-diffuse-f0001.png")), m
    assert truth.shape == (H, W)
    # The floor in front of the camera is farther than the radius from every wall: open, exactly 1.
    assert truth[-1].min() == 1.0
    # The concave edges (wall meets ceiling at the top, the back wall the side walls) and the contact
    # under the sphere are dark; a flat wall's middle is open. Measured at 32 samples: mean 0.924,
    # 30.9% of the pixels below 0.9, the darkest 0.29. Wrong normals (rays into the surface) would
    # make it black, an ignored radius black too (a closed room), no occlusion white.
    assert 0.90 < truth.mean() < 0.95
    assert 0.25 < (truth < 0.9).mean() < 0.37
    assert truth.min() < 0.4
    assert np.array_equal(grey(images / "default-room-groundtruth-diffuse-f0001.png"), np.ones((H, W)))


def test_the_same_rays_and_work_run_to_run(oqbench, sampled_run, tmp_path):
    _, rows = sampled_run
    again = oqbench_run(oqbench, tmp_path / "again")
    assert len(again) == len(rows)
    for a, b in zip(rows, again):
        assert untimed(a) == untimed(b)


def test_no_samples_gives_zero_rows_with_the_reason(oqbench, tmp_path):
    p = subprocess.run([str(oqbench), *BASE, "--set", "render.ao_samples=0", "--set", 'run.methods=["truth"]',
                        "--set", "camera.frames=1", "--out", str(tmp_path / "r")], capture_output=True, text=True,
                       timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr
    assert "run.ray_types asks for 'ao' rays" in p.stderr and "render.ao_samples = 0" in p.stderr
    with open(tmp_path / "r" / "frames.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    ao = rows_of(rows, "ao")
    assert len(ao) == 1 and ao[0]["rays"] == "0" and ao[0]["note"] == "render.ao_samples = 0"
    assert int(rows_of(rows, "diffuse")[0]["rays"]) == DIFFUSE * W * H


@pytest.mark.parametrize("assignment,message", [
    ("render.ao_radius=0", "render.ao_radius: must be a positive number of scene units"),
    ("render.ao_radius=-2", "render.ao_radius: must be a positive number of scene units"),
    ("render.ao_samples=5000", "render.ao_samples"),
    ("render.diffuse_samples=-1", "render.diffuse_samples"),
    ("render.sample_seed=-1", "render.sample_seed"),
    ('render.sample_rotation="yes"', "render.sample_rotation"),
])
def test_bad_sampling_values_exit_2_naming_the_key(oqbench, tmp_path, assignment, message):
    p = subprocess.run([str(oqbench), "--set", assignment, "--out", str(tmp_path / "r"), "--quiet"],
                       capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert p.returncode == 2, p.stderr
    assert message in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_the_sample_count_costs_what_a_converged_reference_shows(oqbench, tmp_path):
    """run.reference_samples = 128: the reference's AO image converges, and the ao row's psnr_ref_db
    measures the run's sample count (measured 18.44 dB at 4 samples, 27.43 at 16, 38.32 at 64);
    psnr_db, against truth on the run's own rays, stays inf. The reference is drawn rotated whatever
    the run says: 128 samples without the rotation are 38.45 dB from it, not the same image."""
    def ao_row(tag, *sets):
        rows = oqbench_run(oqbench, tmp_path / tag, "--set", 'run.methods=["truth"]', "--set", "camera.frames=1",
                           "--set", "run.reference_samples=128", *sets)
        return next(r for r in rows if r["ray_type"] == "ao")
    psnr = {}
    for n in (4, 16, 64):
        ao = ao_row(f"n{n}", "--set", f"render.ao_samples={n}")
        assert float(ao["psnr_db"]) == math.inf and int(ao["rays"]) == n * W * H
        psnr[n] = float(ao["psnr_ref_db"])
    assert psnr[4] == pytest.approx(18.44, abs=0.3) and psnr[16] == pytest.approx(27.43, abs=0.3), psnr
    assert psnr[64] == pytest.approx(38.32, abs=0.3), psnr
    fixed = ao_row("fixed", "--set", "render.ao_samples=128", "--set", "render.sample_rotation=false")
    assert float(fixed["psnr_ref_db"]) == pytest.approx(38.45, abs=0.3)
    same = ao_row("same", "--set", "render.ao_samples=128")
    assert float(same["psnr_ref_db"]) == math.inf  # the same rays as the reference's


def test_a_run_too_large_for_its_sample_sets_is_refused_naming_them(oqbench, tmp_path):
    # 4096x4096: without sample sets about 5 GiB (310 bytes a pixel); with 32 + 32 about 99 GiB
    p = subprocess.run([str(oqbench), "--set", "render.width=4096", "--set", "render.height=4096",
                        "--set", 'run.ray_types=["ao","diffuse"]', "--out", str(tmp_path / "r"), "--quiet"],
                       capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert p.returncode == 2, p.stderr
    assert "and 64 AO/diffuse sample sets" in p.stderr and "render.ao_samples, render.diffuse_samples" in p.stderr
    pixels = float(re.search(r"([0-9.]+) GiB for 4096x4096 pixels", p.stderr).group(1))
    assert pixels > 60, p.stderr  # the sets' rays and answers, not the camera rays alone
    assert not (tmp_path / "r" / "frames.csv").exists()
