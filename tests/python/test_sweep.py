"""`oqtools sweep` without oqbench: grid parsing, expansion and naming, --dry-run, the presets, and
whole sweeps against a stand-in oqbench (conftest.py's fake_oqbench) covering resume after
interrupted, corrupt and missing points, grid extension, refused settings changes, failed points
and sweep.csv's contents and bounce column."""
import csv
import json

import pytest

from conftest import oqtools
from oqtools import sweep


def test_grid_expansion_and_names():
    grid = sweep.parse_grid(["oq.max_leaf_triangles=4,8", "oq.split=relative_area,first_sph",
                             'run.methods=["oq","truth"],["oq"]'])
    assert grid[2] == ("run.methods", ['["oq","truth"]', '["oq"]'])
    points = sweep.expand(grid)
    assert len(points) == 8
    assert points[0]["name"] == "max_leaf_triangles-4__split-relative_area__methods-oq_truth"
    assert points[1]["values"] == {"oq.max_leaf_triangles": "4", "oq.split": "relative_area",
                                   "run.methods": '["oq"]'}
    assert points[-1]["name"] == "max_leaf_triangles-8__split-first_sph__methods-oq"
    assert len({p["name"] for p in points}) == 8
    # Keys ending alike keep their section in the name.
    names = sweep.expand(sweep.parse_grid(["oq.seed=1", "camera.seed=2"]))[0]["name"]
    assert names == "oq-seed-1__camera-seed-2"


@pytest.mark.parametrize("spec, message", [
    (["oq.sph_depth=3,3"], "listed twice"),
    (["oq.sph_depth=3", "oq.sph_depth=4"], "given twice"),
    (["sph_depth=3"], "section.key=value"),
    (["oq.sph_depth=3,"], "empty value"),
])
def test_grid_errors(spec, message):
    with pytest.raises(sweep.SweepError, match=message):
        sweep.parse_grid(spec)


def test_grid_names_must_stay_distinct():
    with pytest.raises(sweep.SweepError, match="same folder name"):
        sweep.expand(sweep.parse_grid(["scene.name=a b,a_b"]))


def test_sweep_dry_run_lists_points_and_writes_nothing(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[render]\nwidth = 8\n")
    out = tmp_path / "sw"
    p = oqtools("sweep", cfg, "--grid", "oq.max_leaf_triangles=4,8,16", "--grid", "oq.sph_depth=3,4",
                   "--set", "camera.frames=2", "--out", out, "--oqbench", "/nonexistent/oqbench", "--dry-run")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].startswith("6 points")
    assert "[1/6] max_leaf_triangles-4__sph_depth-3 (would run)" in lines
    assert "[6/6] max_leaf_triangles-16__sph_depth-4 (would run)" in lines
    cmd = next(x for x in lines if "max_leaf_triangles-8__sph_depth-4 --no-progress" in x)
    assert "--set camera.frames=2 --set oq.max_leaf_triangles=8 --set oq.sph_depth=4" in cmd
    assert not out.exists()


def test_sweep_preset_and_conflicts(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text("")
    p = oqtools("sweep", cfg, "--preset", "thesis-figures", "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("72 points")
    assert "max_leaf_triangles-20__sph_depth-4__split-relative_area" in p.stdout
    # A preset of listed points (the speed/accuracy trade): the exact point first, each setting alone,
    # combinations; sweep.csv's columns are every key the points set.
    p = oqtools("sweep", cfg, "--preset", "tradeoff", "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith(f"{len(sweep.TRADEOFF_POINTS)} points")
    assert "[1/" in p.stdout and "] exact (would run)" in p.stdout and "] query_stride-2__invisible_requery_interval-4 (" in p.stdout
    assert "--set oq.visibility_threshold=16" in p.stdout and "--set 'run.methods=[\"oq\",\"embree-packet16\"]'" in p.stdout
    grid, points = sweep.expand_points([{}, {"oq.a": "1"}, {"oq.a": "2", "oq.b": "x"}])
    assert grid == [("oq.a", ["1", "2"]), ("oq.b", ["x"])]
    assert [q["name"] for q in points] == ["exact", "a-1", "a-2__b-x"]
    p = oqtools("sweep", cfg, "--preset", "tradeoff", "--grid", "oq.sph_depth=3", "--out", tmp_path / "sw",
                   "--dry-run")
    assert p.returncode == 2 and "lists its own points" in p.stderr
    p = oqtools("sweep", cfg, "--grid", "oq.sph_depth=3,4", "--set", "oq.sph_depth=5",
                   "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 2 and "also swept" in p.stderr
    p = oqtools("sweep", cfg, "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 2 and "nothing to sweep" in p.stderr
    p = oqtools("sweep", cfg, "--grid", "oq.sph_depth=3", "--out", tmp_path / "sw",
                   "--oqbench", tmp_path / "nope")
    assert p.returncode == 2 and "not found" in p.stderr


def test_sweep_runs_resumes_and_collects(tmp_path, fake_oqbench):
    exe, cfg, invocations = fake_oqbench
    out = tmp_path / "sw"
    args = [cfg, "--grid", "oq.max_leaf_triangles=4,8", "--grid", "oq.split=relative_area,first_sph",
            "--set", "render.width=8", "--out", out, "--oqbench", exe]
    p = oqtools("sweep", *args)
    assert p.returncode == 0, p.stderr
    assert len(invocations()) == 4
    index = json.loads((out / "sweep.json").read_text())
    assert [pt["status"] for pt in index["points"]] == ["complete"] * 4
    assert index["grid"][0] == {"key": "oq.max_leaf_triangles", "values": ["4", "8"]}
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert len(rows) == 4 * 2 * 4  # points x methods x (ray type, bounce)
    assert list(rows[0])[:7] == ["point", "oq.max_leaf_triangles", "oq.split", "scene", "method", "ray_type",
                                 "bounce"]
    point8 = [r for r in rows if r["point"] == "max_leaf_triangles-8__split-first_sph" and r["method"] == "oq"]
    assert [(r["ray_type"], r["bounce"]) for r in point8] == [("primary", "0"), ("shadow", "0"), ("shadow", "1"),
                                                              ("refraction", "0")]
    oq8 = point8[1]
    assert oq8["oq.max_leaf_triangles"] == "8" and oq8["oq.split"] == "first_sph"
    assert float(oq8["cast_ms_mean"]) == 80.0 and float(point8[2]["cast_ms_mean"]) == 40.0
    assert float(oq8["mrays_s"]) == pytest.approx(3000 / (240.0 * 1e3))
    assert float(oq8["vs_embree-packet16"]) == pytest.approx(0.1)
    assert float(point8[2]["vs_embree-packet16"]) == pytest.approx(0.1)
    assert (point8[3]["rays_per_frame"], point8[3]["mrays_s"], point8[3]["note"]) == ("0", "", "0 rays: no glass")
    assert p.stdout.count("running ...") == 4

    # Resume: complete points are skipped; interrupted, half-written or missing ones run again.
    p = oqtools("sweep", *args)
    assert p.returncode == 0 and invocations() == []
    assert p.stdout.count("complete, skipped") == 4
    done = out / "max_leaf_triangles-4__split-first_sph"
    meta = json.loads((done / "run.json").read_text())
    (done / "run.json").write_text(json.dumps(dict(meta, status="interrupted")))
    (out / "max_leaf_triangles-8__split-relative_area" / "run.json").write_text("{not json")
    p = oqtools("sweep", *args)
    assert p.returncode == 0, p.stderr
    assert sorted(invocations()) == ["max_leaf_triangles-4__split-first_sph",
                                     "max_leaf_triangles-8__split-relative_area"]

    # A grid extended by a value runs only the new points; sweep.csv covers the new grid.
    p = oqtools("sweep", *[a if a != "oq.max_leaf_triangles=4,8" else "oq.max_leaf_triangles=4,8,16"
                                 for a in args])
    assert p.returncode == 0, p.stderr
    assert sorted(invocations()) == ["max_leaf_triangles-16__split-first_sph",
                                     "max_leaf_triangles-16__split-relative_area"]
    assert len(list(csv.DictReader(open(out / "sweep.csv")))) == 6 * 8

    # Other fixed settings in the same folder are refused.
    p = oqtools("sweep", *args, "--set", "camera.frames=9")
    assert p.returncode == 2 and "other settings" in p.stderr and invocations() == []


def test_sweep_reports_failed_points_and_continues(tmp_path, fake_oqbench):
    exe, cfg, invocations = fake_oqbench
    out = tmp_path / "sw"
    p = oqtools("sweep", cfg, "--grid", "oq.sph_depth=3,99,4", "--out", out, "--oqbench", exe)
    assert p.returncode == 1
    assert "sph_depth-99: failed (exit 2): oqbench: error: c.toml: oq.sph_depth: 99 is out of range" in p.stderr
    assert invocations() == ["sph_depth-3", "sph_depth-99", "sph_depth-4"]
    index = json.loads((out / "sweep.json").read_text())
    assert [pt["status"] for pt in index["points"]] == ["complete", "failed", "complete"]
    assert index["points"][1]["exit_code"] == 2
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert {r["oq.sph_depth"] for r in rows} == {"3", "4"}
    assert "1 incomplete left out" in p.stdout


def test_sweep_refuses_a_foreign_folder(tmp_path, fake_oqbench):
    exe, cfg, invocations = fake_oqbench
    out = tmp_path / "busy"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    p = oqtools("sweep", cfg, "--grid", "oq.sph_depth=3", "--out", out, "--oqbench", exe)
    assert p.returncode == 2 and "not a sweep folder" in p.stderr and invocations() == []
