"""Tests of scripts/summarize.py, sweep.py and perf_check.py on synthetic run folders (standard
library only; no oqbench, no plotting, no timing assertions)."""
import csv
import json
import math
import pathlib
import stat
import statistics
import subprocess
import sys
import textwrap

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "scripts"
sys.path.insert(0, str(SCRIPTS))

import perf_check  # noqa: E402
import summarize  # noqa: E402
import sweep  # noqa: E402

# frames.csv columns as bench/csv_schema.cpp writes them.
PASSES = ["gbuffer", "shading", "ray_init", "upload", "merge", "render_visible", "query", "render_new",
          "composite", "query_wait", "readback"]
COUNTERS = ["queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered", "box_tests", "tri_tests",
            "nodes_visited"]
COLUMNS = (["scene", "method", "ray_type", "bounce", "frame", "width", "height", "rays", "hits", "cast_ms",
            "wall_ms", "mrays_s", "clock", "build_ms", "hit_agreement", "triangle_agreement", "shadow_agreement",
            "rmse", "psnr_db"]
           + [f"pass_{p}_ms" for p in PASSES] + COUNTERS + ["box_tests_per_ray", "tri_tests_per_ray"])
# frames.csv before the Whitted ray tree: no bounce, no triangle agreement.
OLD_COLUMNS = [c for c in COLUMNS if c not in ("bounce", "triangle_agreement")]

META = {
    "status": "complete", "frames_done": 4, "frames_planned": 4, "started_utc": "2026-01-01T00:00:00Z",
    "oqbench": {"git_revision": "0123456789abcdef0123", "git_dirty": False, "build_type": "Release",
                "compiler": "GNU-12.2.0"},
    "machine": {"cpu_model": "Test CPU", "hardware_threads": 2, "memory_gib": 8.0, "os": "Linux", "hostname": "h"},
    "libraries": {"embree": "3.13.5"},
    "scene": {"name": "room", "triangles": 1234, "source": "builtin:default-room"},
    "config": {"render": {"width": 8, "height": 4}, "oq": {"sph_depth": 4}},
    "methods": {"embree-packet16": {"build_ms": 1.0, "description": {}},
                "oq": {"build_ms": 2.0, "description": {"gl_renderer": "Test GPU/PCIe", "gl_vendor": "V",
                                                       "gl_version": "4.6", "gl_software": "false"}}},
}


def row(method, ray_type, frame, rays, cast_ms, bounce=0, **extra):
    r = {c: "" for c in COLUMNS}
    r.update(scene="room", method=method, ray_type=ray_type, bounce=bounce, frame=frame, width=8, height=4,
             rays=rays, hits=rays, cast_ms=cast_ms, wall_ms=cast_ms, mrays_s=rays / (cast_ms * 1e3) if cast_ms else 0.0,
             clock="cpu_wall", build_ms=1.5, psnr_db=40.0)
    r["hit_agreement" if ray_type != "shadow" else "shadow_agreement"] = 1.0
    r.update(extra)
    return r


def not_cast_row(method, ray_type, frame):
    """A ray type the scene cannot produce, as oqbench writes it: 0 rays, clock "none"."""
    return row(method, ray_type, frame, 0, 0.0, mrays_s=0.0, clock="none", hit_agreement="", psnr_db=40.0)


def write_run(path, rows, meta=META, columns=COLUMNS):
    path.mkdir(parents=True, exist_ok=True)
    with open(path / "frames.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in columns})
    if meta is not None:
        (path / "run.json").write_text(json.dumps(meta))
    return path


# Cast times chosen so that sum(rays)/sum(time) differs from the mean of the per-frame rates.
P16_MS = [1.0, 2.0, 4.0, 1.0]
OQ_MS = [10.0, 5.0, 4.0, 3.0]
OQ_QUERIES = [900, 100, 60, 40]


def standard_rows():
    rows = []
    for f in range(4):
        rows.append(row("embree-packet16", "primary", f, 32, P16_MS[f]))
        rows.append(row("embree-packet16", "shadow", f, 20 + f, P16_MS[f] / 2))
        rows.append(row("oq", "primary", f, 32, OQ_MS[f], queries=OQ_QUERIES[f], pairs_rendered=10 + f,
                        pass_query_ms=OQ_MS[f] / 2, pass_gbuffer_ms=0.5, box_tests_per_ray=7.0 + f,
                        clock="timer_query", hit_agreement=1.0 - 0.25 * (f == 2),
                        psnr_db="inf" if f else 30.0))
        rows.append(row("oq", "shadow", f, 20 + f, OQ_MS[f], queries=OQ_QUERIES[f] // 2, clock="timer_query"))
    return rows


def records_by_key(records):
    return {(r["method"], r["ray_type"]): r for r in records}


def run_script(name, *args, cwd=None):
    return subprocess.run([sys.executable, str(SCRIPTS / name), *map(str, args)], capture_output=True,
                          text=True, timeout=120, stdin=subprocess.DEVNULL, cwd=cwd)


# ------------------------------------------------------------------------------------------ summarize


def test_summarize_figures(tmp_path):
    run = summarize.load_run(write_run(tmp_path / "r", standard_rows()))
    recs = records_by_key(summarize.summarize_run(run))
    p16 = recs[("embree-packet16", "primary")]
    assert p16["frames"] == 4 and p16["rays_per_frame"] == 32
    assert p16["mrays_s"] == pytest.approx(4 * 32 / (sum(P16_MS) * 1e3))
    assert p16["mrays_s"] != pytest.approx(statistics.mean(32 / (t * 1e3) for t in P16_MS))
    assert p16["cast_ms_mean"] == pytest.approx(2.0)
    assert p16["cast_ms_median"] == pytest.approx(1.5)
    assert (p16["cast_ms_min"], p16["cast_ms_max"]) == (1.0, 4.0)
    assert p16["cast_ms_stdev"] == pytest.approx(statistics.stdev(P16_MS))
    assert p16["vs_embree-packet16"] == pytest.approx(1.0)
    assert p16["min_hit_agreement"] == 1.0 and p16["min_shadow_agreement"] is None
    shadow = recs[("embree-packet16", "shadow")]
    assert shadow["rays_per_frame"] == pytest.approx(21.5)
    assert shadow["mrays_s"] == pytest.approx((20 + 21 + 22 + 23) / (sum(P16_MS) / 2 * 1e3))
    assert shadow["min_shadow_agreement"] == 1.0 and shadow["min_hit_agreement"] is None

    oq = recs[("oq", "primary")]
    assert oq["clock"] == "timer_query"
    assert oq["vs_embree-packet16"] == pytest.approx(sum(P16_MS) / sum(OQ_MS))
    assert oq["min_hit_agreement"] == 0.75
    assert oq["min_psnr_db"] == 30.0
    assert oq["queries"] == pytest.approx(statistics.mean(OQ_QUERIES))
    assert oq["pass_query_ms"] == pytest.approx(statistics.mean(OQ_MS) / 2)
    assert oq["pass_gbuffer_ms"] == pytest.approx(0.5)
    assert oq["pass_merge_ms"] is None and oq["tri_tests"] is None
    assert oq["box_tests_per_ray"] == pytest.approx(8.5)
    assert oq["pairs_rendered"] == pytest.approx(11.5)
    # Temporal coherence: the first frame against the mean of the others.
    assert oq["first_frame_queries"] == 900 and oq["later_queries_mean"] == pytest.approx(200 / 3)
    assert oq["first_frame_cast_ms"] == 10.0 and oq["later_cast_ms_mean"] == pytest.approx(4.0)
    assert p16["first_frame_queries"] is None and p16["queries"] is None


def test_summarize_skip_frames_keeps_temporal_figures(tmp_path):
    run = summarize.load_run(write_run(tmp_path / "r", standard_rows()))
    recs = records_by_key(summarize.summarize_run(run, skip_frames=1))
    p16 = recs[("embree-packet16", "primary")]
    assert p16["frames"] == 3
    assert p16["mrays_s"] == pytest.approx(3 * 32 / (sum(P16_MS[1:]) * 1e3))
    oq = recs[("oq", "primary")]
    assert oq["min_hit_agreement"] == 0.75 and oq["min_psnr_db"] == math.inf
    assert oq["queries"] == pytest.approx(statistics.mean(OQ_QUERIES[1:]))
    assert oq["first_frame_queries"] == 900  # temporal coherence always compares with frame 0
    with pytest.raises(summarize.InputError, match="leaves no frames"):
        summarize.summarize_run(run, skip_frames=4)


def test_summarize_rows_out_of_order_and_no_reference(tmp_path):
    rows = [row("truth", "primary", f, 10, t) for f, t in [(2, 3.0), (0, 9.0), (1, 3.0)]]
    rows[0]["queries"], rows[1]["queries"], rows[2]["queries"] = 5, 50, 5
    recs = summarize.summarize_run(summarize.load_run(write_run(tmp_path / "r", rows, meta=None)))
    assert len(recs) == 1
    assert recs[0]["vs_embree-packet16"] is None  # no embree-packet16 in this run
    assert recs[0]["first_frame_queries"] == 50 and recs[0]["first_frame_cast_ms"] == 9.0


def test_summarize_cli_text_markdown_csv(tmp_path):
    run_dir = write_run(tmp_path / "r", standard_rows())
    p = run_script("summarize.py", run_dir)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "0123456789ab" in out and "Test CPU" in out and "Test GPU/PCIe" in out
    assert "embree-packet16" in out and "Temporal coherence" in out and "Passes" in out
    assert "0.750000" in out  # min agreement of oq primary
    p = run_script("summarize.py", run_dir, "--format", "markdown")
    assert p.returncode == 0 and "| scene | method |" in p.stdout and "|---:|" in p.stdout.replace(":---|", "")
    p = run_script("summarize.py", run_dir, run_dir, "--format", "csv")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(p.stdout.splitlines()))
    assert len(rows) == 8  # 2 runs x 2 methods x 2 ray types
    oq = next(r for r in rows if r["method"] == "oq" and r["ray_type"] == "primary")
    assert float(oq["mrays_s"]) == pytest.approx(4 * 32 / (sum(OQ_MS) * 1e3))
    assert oq["pass_merge_ms"] == "" and float(oq["queries"]) == statistics.mean(OQ_QUERIES)


def test_agreement_is_rounded_down():
    assert summarize.fmt_value(0.9999996, "agree") == "0.999999"
    assert summarize.fmt_value(1.0, "agree") == "1.000000"


def test_summarize_errors_are_one_line(tmp_path):
    p = run_script("summarize.py", tmp_path / "missing")
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "missing" in p.stderr
    bad = write_run(tmp_path / "bad", [row("truth", "primary", 0, 10, 1.0)])
    text = (bad / "frames.csv").read_text().replace(",1.0,1.0,", ",fast,1.0,", 1)
    (bad / "frames.csv").write_text(text)
    p = run_script("summarize.py", bad)
    assert p.returncode == 2 and "frames.csv:2: cast_ms: 'fast'" in p.stderr
    empty = write_run(tmp_path / "empty", [])
    p = run_script("summarize.py", empty)
    assert p.returncode == 2 and "no frames" in p.stderr
    p = run_script("summarize.py", write_run(tmp_path / "ok", standard_rows()), "--skip-frames", "9")
    assert p.returncode == 2 and "leaves no frames" in p.stderr


def test_summarize_warns_about_incomplete_runs(tmp_path):
    meta = dict(META, status="interrupted", frames_done=2)
    p = run_script("summarize.py", write_run(tmp_path / "r", standard_rows(), meta=meta))
    assert p.returncode == 0 and "run is interrupted" in p.stdout


# A Whitted run as oqbench writes it: shadow rays at bounces 0 and 1, reflection rays at bounce 0,
# refraction asked for but not producible (0 rays, clock "none"), the ray plan in run.json.
NO_GLASS = "no transparent material (MTL illum 4/6/7/9 or d < 1, or a [shading.materials] transmission)"
WHITTED_META = dict(META, frames_done=3, frames_planned=3, ray_plan={
    "max_depth": 1, "warnings": ["run.ray_types asks for 'refraction' rays, but scene 'room' cannot produce any"],
    "ray_types": {  # sorted by name, as oqbench writes them
        "primary": {"run": True, "requested": True, "producible": True, "bounces": [0, 0], "reason": ""},
        "reflection": {"run": True, "requested": True, "producible": True, "bounces": [0, 0], "reason": ""},
        "refraction": {"run": False, "requested": True, "producible": False, "bounces": [0, 0],
                       "reason": NO_GLASS},
        "shadow": {"run": True, "requested": True, "producible": True, "bounces": [0, 1], "reason": ""}}})
P16_SHADOW1_MS = [0.5, 0.25, 0.25]
OQ_SHADOW1_MS = [4.0, 2.0, 2.0]


def whitted_rows(shadow1_factor=1.0, refraction_rays=0, oq_triangle=0.5):
    rows = []
    for f in range(3):
        for method, scale in (("embree-packet16", 1.0), ("oq", 4.0)):
            shadow1 = (P16_SHADOW1_MS if method == "embree-packet16" else OQ_SHADOW1_MS)[f]
            tri = oq_triangle if (method == "oq" and f == 1) else 1.0
            rows.append(row(method, "primary", f, 32, 1.0 * scale, triangle_agreement=tri))
            rows.append(row(method, "shadow", f, 30, 0.5 * scale))
            rows.append(row(method, "reflection", f, 8, 0.1 * scale, triangle_agreement=1.0))
            rows.append(row(method, "shadow", f, 10 + f, shadow1 / shadow1_factor, bounce=1))
            rows.append(row(method, "refraction", f, refraction_rays, 0.1, hit_agreement=1.0)
                        if refraction_rays else not_cast_row(method, "refraction", f))
    return rows


def test_summarize_groups_by_ray_type_and_bounce(tmp_path):
    run = summarize.load_run(write_run(tmp_path / "r", whitted_rows(), meta=WHITTED_META))
    records = summarize.summarize_run(run)
    keys = [(r["method"], r["ray_type"], r["bounce"]) for r in records]
    # Ray types in order of first appearance, bounces by number (frames.csv interleaves them).
    assert keys == [(m, t, b) for m in ("embree-packet16", "oq")
                    for t, b in (("primary", 0), ("shadow", 0), ("shadow", 1), ("reflection", 0), ("refraction", 0))]
    recs = {k: r for k, r in zip(keys, records)}
    s1 = recs[("embree-packet16", "shadow", 1)]
    assert s1["frames"] == 3 and s1["rays_per_frame"] == pytest.approx(11)
    assert s1["mrays_s"] == pytest.approx(33 / (sum(P16_SHADOW1_MS) * 1e3))
    assert recs[("embree-packet16", "shadow", 0)]["mrays_s"] == pytest.approx(90 / (1.5 * 1e3))
    # vs p16 compares the same rays: shadow bounce 1 with embree-packet16's shadow bounce 1.
    assert recs[("oq", "shadow", 1)]["vs_embree-packet16"] == pytest.approx(sum(P16_SHADOW1_MS) / sum(OQ_SHADOW1_MS))
    assert recs[("oq", "shadow", 0)]["vs_embree-packet16"] == pytest.approx(0.25)
    oq = recs[("oq", "primary", 0)]
    assert oq["min_hit_agreement"] == 1.0 and oq["min_triangle_agreement"] == 0.5
    assert recs[("oq", "reflection", 0)]["min_hit_agreement"] == 1.0
    assert summarize.agreement(recs[("oq", "shadow", 1)]) == 1.0
    # Not cast: 0 rays with the plan's reason, and no figure that would need a time.
    nc = recs[("oq", "refraction", 0)]
    assert nc["frames"] == 3 and nc["rays_per_frame"] == 0 and nc["clock"] == "none"
    assert nc["note"] == "0 rays: " + NO_GLASS
    for field in ("cast_ms_mean", "cast_ms_median", "cast_ms_min", "mrays_s", "vs_embree-packet16",
                  "min_hit_agreement", "min_psnr_db", "first_frame_queries"):
        assert nc[field] is None, field
    assert all(r["note"] is None for r in records if r["ray_type"] != "refraction")


def test_summarize_prints_the_ray_plan_and_not_cast_rows(tmp_path):
    run_dir = write_run(tmp_path / "r", whitted_rows(), meta=WHITTED_META)
    p = run_script("summarize.py", run_dir)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert any(x.startswith("ray plan") and x.endswith(
        "max depth 1; cast: primary (bounce 0), shadow (bounces 0-1), reflection (bounce 0)") for x in lines)
    assert any(x.startswith("not cast") and x.endswith("refraction: " + NO_GLASS) for x in lines)
    assert any(x.startswith("warning") and "cannot produce any" in x for x in lines)
    table = [x.split() for x in lines if x.startswith("room ")]
    assert ["room", "oq", "shadow", "1", "3"] == table[7][:5]
    not_cast = [x for x in lines if x.startswith("room ") and " refraction " in x]
    assert len(not_cast) == 2 and all(x.split()[3:6] == ["0", "3", "0"] and x.endswith("0 rays: " + NO_GLASS)
                                      for x in not_cast)
    assert "tri agree" in p.stdout
    p = run_script("summarize.py", run_dir, "--format", "csv")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(p.stdout.splitlines()))
    assert list(rows[0])[:6] == ["run", "scene", "method", "ray_type", "bounce", "clock"]
    assert len(rows) == 10
    nc = next(r for r in rows if r["method"] == "oq" and r["ray_type"] == "refraction")
    assert (nc["bounce"], nc["rays_per_frame"], nc["mrays_s"], nc["clock"]) == ("0", "0", "", "none")
    assert nc["note"] == "0 rays: " + NO_GLASS
    oq1 = next(r for r in rows if (r["method"], r["ray_type"], r["bounce"]) == ("oq", "shadow", "1"))
    assert float(oq1["vs_embree-packet16"]) == pytest.approx(0.125)


def test_summarize_reads_frames_csv_without_bounce_as_bounce_0(tmp_path):
    new = summarize.summarize_run(summarize.load_run(write_run(tmp_path / "new", standard_rows())))
    old_run = summarize.load_run(write_run(tmp_path / "old", standard_rows(), columns=OLD_COLUMNS))
    old = summarize.summarize_run(old_run)
    assert [r["bounce"] for r in old] == [0] * 4
    assert old == new  # the same figures, bounce 0 throughout
    p = run_script("summarize.py", tmp_path / "old")
    assert p.returncode == 0, p.stderr
    assert "tri agree" not in p.stdout and "ray plan" not in p.stdout  # no such figures in old runs


def test_summarize_rejects_an_empty_bounce(tmp_path):
    run_dir = write_run(tmp_path / "r", [row("truth", "primary", 0, 10, 1.0, bounce="")])
    p = run_script("summarize.py", run_dir)
    assert p.returncode == 2 and "frames.csv:2: bounce must not be empty" in p.stderr


# ------------------------------------------------------------------------------------------ sweep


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
    p = run_script("sweep.py", cfg, "--grid", "oq.max_leaf_triangles=4,8,16", "--grid", "oq.sph_depth=3,4",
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
    p = run_script("sweep.py", cfg, "--preset", "thesis-figures", "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("72 points")
    assert "max_leaf_triangles-20__sph_depth-4__split-relative_area" in p.stdout
    # A preset of listed points (the speed/accuracy trade): the exact point first, each setting alone,
    # combinations; sweep.csv's columns are every key the points set.
    p = run_script("sweep.py", cfg, "--preset", "tradeoff", "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith(f"{len(sweep.TRADEOFF_POINTS)} points")
    assert "[1/" in p.stdout and "] exact (would run)" in p.stdout and "] query_stride-2__invisible_requery_interval-4 (" in p.stdout
    assert "--set oq.visibility_threshold=16" in p.stdout and "--set 'run.methods=[\"oq\",\"embree-packet16\"]'" in p.stdout
    grid, points = sweep.expand_points([{}, {"oq.a": "1"}, {"oq.a": "2", "oq.b": "x"}])
    assert grid == [("oq.a", ["1", "2"]), ("oq.b", ["x"])]
    assert [q["name"] for q in points] == ["exact", "a-1", "a-2__b-x"]
    p = run_script("sweep.py", cfg, "--preset", "tradeoff", "--grid", "oq.sph_depth=3", "--out", tmp_path / "sw",
                   "--dry-run")
    assert p.returncode == 2 and "lists its own points" in p.stderr
    p = run_script("sweep.py", cfg, "--grid", "oq.sph_depth=3,4", "--set", "oq.sph_depth=5",
                   "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 2 and "also swept" in p.stderr
    p = run_script("sweep.py", cfg, "--out", tmp_path / "sw", "--dry-run")
    assert p.returncode == 2 and "nothing to sweep" in p.stderr
    p = run_script("sweep.py", cfg, "--grid", "oq.sph_depth=3", "--out", tmp_path / "sw",
                   "--oqbench", tmp_path / "nope")
    assert p.returncode == 2 and "not found" in p.stderr


FAKE_OQBENCH = textwrap.dedent("""\
    #!{python}
    # Stands in for oqbench: writes frames.csv and run.json like it (shadow rays at bounces 0 and
    # 1, refraction not producible: 0 rays), logs its --out folder, fails with exit 2 for
    # oq.sph_depth=99.
    import csv, json, pathlib, sys
    args = sys.argv[1:]
    out = pathlib.Path(args[args.index("--out") + 1])
    sets = dict(args[i + 1].split("=", 1) for i, a in enumerate(args) if a == "--set")
    with open({log!r}, "a") as f:
        f.write(out.name + "\\n")
    if sets.get("oq.sph_depth") == "99":
        print("oqbench: error: c.toml: oq.sph_depth: 99 is out of range", file=sys.stderr)
        sys.exit(2)
    out.mkdir(parents=True, exist_ok=True)
    leaf = int(sets.get("oq.max_leaf_triangles", "8"))
    with open(out / "frames.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scene", "method", "ray_type", "bounce", "frame", "rays", "cast_ms", "clock", "hit_agreement",
                    "queries"])
        for frame in range(3):
            for method in ("embree-packet16", "oq"):
                for ray_type, bounce in (("primary", 0), ("shadow", 0), ("shadow", 1)):
                    ms = leaf * (10.0 if method == "oq" else 1.0) / (bounce + 1)
                    w.writerow(["room", method, ray_type, bounce, frame, 1000, ms, "cpu_wall", 1,
                                7 if method == "oq" else ""])
                w.writerow(["room", method, "refraction", 0, frame, 0, 0, "none", "", ""])
    plan = {{"refraction": {{"run": False, "reason": "no glass"}}}}
    (out / "run.json").write_text(json.dumps({{"status": "complete", "frames_done": 3, "frames_planned": 3,
                                              "ray_plan": {{"max_depth": 1, "ray_types": plan}}}}))
""")


@pytest.fixture
def fake_oqbench(tmp_path):
    log = tmp_path / "invocations.log"
    exe = tmp_path / "fake-oqbench"
    exe.write_text(FAKE_OQBENCH.format(python=sys.executable, log=str(log)))
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    cfg = tmp_path / "c.toml"
    cfg.write_text("")

    def invocations():
        names = log.read_text().split() if log.exists() else []
        log.unlink(missing_ok=True)
        return names
    return exe, cfg, invocations


def test_sweep_runs_resumes_and_collects(tmp_path, fake_oqbench):
    exe, cfg, invocations = fake_oqbench
    out = tmp_path / "sw"
    args = [cfg, "--grid", "oq.max_leaf_triangles=4,8", "--grid", "oq.split=relative_area,first_sph",
            "--set", "render.width=8", "--out", out, "--oqbench", exe]
    p = run_script("sweep.py", *args)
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
    p = run_script("sweep.py", *args)
    assert p.returncode == 0 and invocations() == []
    assert p.stdout.count("complete, skipped") == 4
    done = out / "max_leaf_triangles-4__split-first_sph"
    meta = json.loads((done / "run.json").read_text())
    (done / "run.json").write_text(json.dumps(dict(meta, status="interrupted")))
    (out / "max_leaf_triangles-8__split-relative_area" / "run.json").write_text("{not json")
    p = run_script("sweep.py", *args)
    assert p.returncode == 0, p.stderr
    assert sorted(invocations()) == ["max_leaf_triangles-4__split-first_sph",
                                     "max_leaf_triangles-8__split-relative_area"]

    # A grid extended by a value runs only the new points; sweep.csv covers the new grid.
    p = run_script("sweep.py", *[a if a != "oq.max_leaf_triangles=4,8" else "oq.max_leaf_triangles=4,8,16"
                                 for a in args])
    assert p.returncode == 0, p.stderr
    assert sorted(invocations()) == ["max_leaf_triangles-16__split-first_sph",
                                     "max_leaf_triangles-16__split-relative_area"]
    assert len(list(csv.DictReader(open(out / "sweep.csv")))) == 6 * 8

    # Other fixed settings in the same folder are refused.
    p = run_script("sweep.py", *args, "--set", "camera.frames=9")
    assert p.returncode == 2 and "other settings" in p.stderr and invocations() == []


def test_sweep_reports_failed_points_and_continues(tmp_path, fake_oqbench):
    exe, cfg, invocations = fake_oqbench
    out = tmp_path / "sw"
    p = run_script("sweep.py", cfg, "--grid", "oq.sph_depth=3,99,4", "--out", out, "--oqbench", exe)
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
    p = run_script("sweep.py", cfg, "--grid", "oq.sph_depth=3", "--out", out, "--oqbench", exe)
    assert p.returncode == 2 and "not a sweep folder" in p.stderr and invocations() == []


def test_point_is_complete(tmp_path):
    d = tmp_path / "p"
    assert not sweep.point_is_complete(d)
    write_run(d, [row("truth", "primary", 0, 1, 1.0)], meta={"status": "complete"})
    assert sweep.point_is_complete(d)
    (d / "run.json").write_text(json.dumps({"status": "running"}))
    assert not sweep.point_is_complete(d)
    (d / "run.json").write_text(json.dumps({"status": "complete"}))
    (d / "frames.csv").unlink()
    assert not sweep.point_is_complete(d)


# ------------------------------------------------------------------------------------------ perf_check


def scaled_rows(factor=1.0, agreement=1.0, drop=None):
    rows = []
    for r in standard_rows():
        if drop and (r["method"], r["ray_type"]) == drop:
            continue
        r = dict(r, cast_ms=r["cast_ms"] / factor)
        if r["method"] == "embree-packet16" and r["ray_type"] == "primary":
            r["hit_agreement"] = agreement
        rows.append(r)
    return rows


def test_perf_check_pass_and_fail(tmp_path):
    baseline = tmp_path / "results" / "baseline-room.csv"
    base_run = write_run(tmp_path / "base", scaled_rows())
    p = run_script("perf_check.py", base_run, "--baseline", baseline, "--write-baseline")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(open(baseline)))
    assert len(rows) == 4 and rows[0]["git_revision"] == META["oqbench"]["git_revision"]

    p = run_script("perf_check.py", base_run, "--baseline", baseline)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "ok: 4 rows" in p.stdout

    slower = write_run(tmp_path / "slower", scaled_rows(factor=0.8))  # MRays/s -20%
    p = run_script("perf_check.py", slower, "--baseline", baseline)
    assert p.returncode == 1 and "FAIL" in p.stdout and "20.0% lower" in p.stdout
    p = run_script("perf_check.py", slower, "--baseline", baseline, "--tolerance", "0.25")
    assert p.returncode == 0, p.stdout

    faster = write_run(tmp_path / "faster", scaled_rows(factor=1.5))
    p = run_script("perf_check.py", faster, "--baseline", baseline)
    assert p.returncode == 0 and "consider --write-baseline" in p.stdout

    worse = write_run(tmp_path / "worse", scaled_rows(agreement=0.999))
    p = run_script("perf_check.py", worse, "--baseline", baseline)
    assert p.returncode == 1 and "hit agreement 0.999000 below the baseline's 1.000000" in p.stdout

    missing = write_run(tmp_path / "missing", scaled_rows(drop=("oq", "shadow")))
    p = run_script("perf_check.py", missing, "--baseline", baseline)
    assert p.returncode == 1 and "missing from the run" in p.stdout


def test_perf_check_compare_details(tmp_path):
    base = summarize.summarize_run(summarize.load_run(write_run(tmp_path / "b", scaled_rows())))
    baseline = tmp_path / "b.csv"
    perf_check.write_baseline(baseline, summarize.load_run(tmp_path / "b"), base)
    rows = perf_check.read_baseline(baseline)
    # 10% slower passes at 15%; a method the baseline lacks is listed, not failed.
    extra = scaled_rows(factor=1 / 1.1) + [row("truth", "primary", f, 32, 1.0) for f in range(4)]
    run = summarize.summarize_run(summarize.load_run(write_run(tmp_path / "r", extra)))
    results = perf_check.compare(rows, run, 0.15)
    assert all(r["ok"] for r in results)
    assert results[0]["change"] == pytest.approx(1 / 1.1 - 1)
    assert results[-1]["method"] == "truth" and results[-1]["why"] == "not in the baseline"
    # Another resolution is another workload.
    other = [dict(r, width=16) for r in scaled_rows()]
    results = perf_check.compare(rows, summarize.summarize_run(summarize.load_run(write_run(tmp_path / "o", other))),
                                 0.15)
    assert not any(r["ok"] for r in results) and "resolution 16x4, baseline 8x4" in results[0]["why"]


def test_perf_check_compares_psnr(tmp_path):
    flat = [dict(r, psnr_db=40.0) for r in scaled_rows()]
    base = summarize.summarize_run(summarize.load_run(write_run(tmp_path / "b", flat)))
    baseline = tmp_path / "b.csv"
    perf_check.write_baseline(baseline, summarize.load_run(tmp_path / "b"), base)
    rows = perf_check.read_baseline(baseline)

    def verdicts(psnr, tolerance=perf_check.DEFAULT_PSNR_TOLERANCE):
        run = [dict(r, psnr_db=psnr) for r in scaled_rows()]
        name = f"p{psnr}-{tolerance}".replace(".", "_")
        return perf_check.compare(rows, summarize.summarize_run(summarize.load_run(write_run(tmp_path / name, run))),
                                  0.15, tolerance)
    assert all(r["ok"] for r in verdicts(39.6))  # within 0.5 dB
    assert all(r["ok"] for r in verdicts("inf"))  # identical images are no regression
    worse = verdicts(39.4)
    assert not any(r["ok"] for r in worse)
    assert "PSNR 39.40 dB below the baseline's 40.00 dB (tolerance 0.5 dB)" in worse[0]["why"]
    assert all(r["ok"] for r in verdicts(39.4, tolerance=1.0))
    missing = verdicts("")
    assert not any(r["ok"] for r in missing) and "PSNR not measured" in missing[0]["why"]


def test_perf_check_bad_input(tmp_path):
    run_dir = write_run(tmp_path / "r", scaled_rows())
    p = run_script("perf_check.py", run_dir, "--baseline", tmp_path / "none.csv")
    assert p.returncode == 2 and "no such baseline" in p.stderr
    bad = tmp_path / "bad.csv"
    bad.write_text("scene,method\nroom,oq\n")
    p = run_script("perf_check.py", run_dir, "--baseline", bad)
    assert p.returncode == 2 and "missing column" in p.stderr
    interrupted = write_run(tmp_path / "i", scaled_rows(), meta=dict(META, status="interrupted"))
    p = run_script("perf_check.py", interrupted, "--baseline", tmp_path / "x.csv", "--write-baseline")
    assert p.returncode == 2 and "complete run" in p.stderr


def test_perf_check_keys_by_ray_type_and_bounce(tmp_path):
    base_dir = write_run(tmp_path / "base", whitted_rows(), meta=WHITTED_META)
    baseline = tmp_path / "baseline.csv"
    p = run_script("perf_check.py", base_dir, "--baseline", baseline, "--write-baseline")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(open(baseline)))
    assert len(rows) == 10 and list(rows[0])[:4] == ["scene", "method", "ray_type", "bounce"]
    nc = next(r for r in rows if r["method"] == "oq" and r["ray_type"] == "refraction")
    assert (nc["rays_per_frame"], nc["mrays_s"], nc["clock"]) == ("0", "", "none")
    base = perf_check.read_baseline(baseline)

    def check(rows_, name):
        return perf_check.compare(base, summarize.summarize_run(
            summarize.load_run(write_run(tmp_path / name, rows_, meta=WHITTED_META))), 0.15)

    same = check(whitted_rows(), "same")
    assert all(r["ok"] for r in same)
    assert [r["why"] for r in same if r["ray_type"] == "refraction"] == \
        ["0 rays per frame in the run and the baseline"] * 2
    # Only shadow rays of bounce 1 got slower: that row fails and no other.
    slower = check(whitted_rows(shadow1_factor=0.7), "slower")
    failed = [(r["method"], r["ray_type"], r["bounce"]) for r in slower if not r["ok"]]
    assert failed == [("embree-packet16", "shadow", 1), ("oq", "shadow", 1)]
    assert "30.0% lower" in next(r for r in slower if not r["ok"])["why"]
    # A ray type cast now but not in the baseline is another workload.
    cast_now = check(whitted_rows(refraction_rays=5), "cast")
    assert [r["ok"] for r in cast_now if r["ray_type"] == "refraction"] == [False, False]
    assert "5 rays/frame, baseline 0" in next(r for r in cast_now if r["ray_type"] == "refraction")["why"]
    # Triangle agreement is checked like the others.
    worse = check(whitted_rows(oq_triangle=0.25), "worse")
    bad = [r for r in worse if not r["ok"]]
    assert len(bad) == 1 and "triangle agreement 0.250000 below the baseline's 0.500000" in bad[0]["why"]


def test_perf_check_reads_a_baseline_without_bounce_as_bounce_0(tmp_path):
    run_dir = write_run(tmp_path / "r", scaled_rows())
    records = summarize.summarize_run(summarize.load_run(run_dir))
    old = tmp_path / "old.csv"
    fields = [f for f in perf_check.BASELINE_FIELDS if f not in ("bounce", "min_triangle_agreement")]
    with open(old, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(fields)
        for rec in records:
            w.writerow([summarize.csv_cell(rec.get(k)) for k in fields])
    base = perf_check.read_baseline(old)
    assert [b["bounce"] for b in base] == [0] * 4
    assert all(r["ok"] and r["why"] == "" for r in perf_check.compare(base, records, 0.15))
    p = run_script("perf_check.py", run_dir, "--baseline", old)
    assert p.returncode == 0 and "ok: 4 rows" in p.stdout, p.stdout + p.stderr
    bad = tmp_path / "bad.csv"
    perf_check.write_baseline(bad, summarize.load_run(run_dir), records)
    bad.write_text(bad.read_text().replace(",primary,0,", ",primary,x,", 1))
    p = run_script("perf_check.py", run_dir, "--baseline", bad)
    assert p.returncode == 2 and "bad.csv:2: bounce: 'x' is not an integer" in p.stderr
