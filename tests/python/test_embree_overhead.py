"""The bare Embree loop (oqbench embree-loop) and `oqtools embree-overhead`, which holds the
harness's embree-packet16 against it on the same rays."""
import csv
import io
import json
import os

from conftest import oqtools

SMALL = ["--set", "render.width=96", "--set", "render.height=64"]


def test_embree_loop_casts_every_pixel_of_every_frame(run):
    r = run("embree-loop", "--frames", "2", "--repeat", "3", *SMALL)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    assert [(int(x["frame"]), int(x["repeat"])) for x in rows] == [(f, k) for f in range(2) for k in range(3)]
    hits = {int(x["hits"]) for x in rows}
    assert len(hits) == 1 and 0 < hits.pop() <= 96 * 64  # the same rays each time; some hit
    assert all(float(x["cast_ms"]) > 0 and float(x["mrays_per_s"]) > 0 for x in rows)


def test_embree_loop_hits_what_the_harness_hits(run, tmp_path):
    loop = run("embree-loop", "--frames", "3", *SMALL)
    assert loop.returncode == 0, loop.stderr
    h = run("--out", tmp_path / "h", "--quiet", *SMALL, "--set", "camera.frames=3", "--set",
            'run.methods=["embree-packet16"]', "--set", 'run.ray_types=["primary"]')
    assert h.returncode == 0, h.stderr
    with open(tmp_path / "h" / "frames.csv", newline="") as f:
        harness = [int(x["hits"]) for x in csv.DictReader(f) if x["method"] == "embree-packet16"]
    assert [int(x["hits"]) for x in csv.DictReader(io.StringIO(loop.stdout))] == harness


def test_embree_loop_bad_config_is_exit_2(run, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[render]\nwidht = 3\n")
    r = run("embree-loop", bad)
    assert r.returncode == 2
    assert "widht" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_overhead_script_reports_both_and_their_ratio(oqbench, tmp_path):
    out = tmp_path / "o.json"
    r = oqtools("embree-overhead", "--frames", "3", "--pairs", "2", *SMALL, "--work", tmp_path / "w", "--json", out,
                env={**os.environ, "OQBENCH_BIN": str(oqbench)}, timeout=300)
    assert r.returncode == 0, r.stderr
    res = json.loads(out.read_text())
    assert len(res["pairs"]) == 2 and res["rays_per_frame"] == 96 * 64
    assert res["ratio_best"] == res["harness_best"] / res["bare_best"] > 0
    assert "harness / bare: best" in r.stdout and "median of the pairs' ratios" in r.stdout
    assert all(p["ratio_best"] == p["harness_best"] / p["bare_best"] for p in res["pairs"])
    assert min(p["ratio_median"] for p in res["pairs"]) <= res["pair_ratio_median"] <= max(
        p["ratio_median"] for p in res["pairs"])
