"""Every oqtools command on real oqbench output of every shipped config: Conference, the
three Cornell boxes, Sibenik and sibenik-glass, the walks and the Aila-Laine views, the default room,
at 32x24 and 2 frames (5 for the signature views) with every ray type and the OQ method's frame;
a run killed by SIGKILL; a real `oqtools sweep` over render.max_depth = 0, 1 (local backend, and the
Slurm backend's result reading on the same folder); tradeoff, images and plot on it; perf check,
record and export on every run. The runs are made once per pytest session (conftest.py: real_runs,
real_sweep) and skipped with the reason where ../shared/scenes is absent.

Synthetic CSVs test the parsers (test_runs.py, test_summarize.py, ...); these show the workflows
work on what the binary really writes: a ray type a scene cannot produce (Conference has no mirror
and no glass) is a row with 0 rays, clock "none" and a text `note`, which the summary once read as
a number and rejected."""
import csv
import json
import math
import shutil

import pytest

from conftest import KILLED_RUN, REAL_RUNS, ROOT, SWEEP_GRID, oqtools
from oqtools import common, plot, runs, slurm, sweep

RUN_NAMES = [*REAL_RUNS, "killed"]
# What each scene cannot produce (run.json's ray plan; a text note on its 0-ray rows): Conference has
# no mirror and no glass, Sibenik glass windows but no mirror, CornellBox-Mirror no glass; the other
# Cornell boxes and the default room need every ray type.
NOT_CAST = {"conference": {"reflection", "refraction"}, "cornellbox-mirror": {"refraction"},
            "cornellbox-sphere": set(), "cornellbox-water": set(), "sibenik": {"reflection"}, "default": set()}
# Secondary rays these views do reach at 32x24 (Sibenik's static views see no glass window).
REACHED = {"cornellbox-mirror": {"reflection"}, "cornellbox-sphere": {"reflection", "refraction"},
           "cornellbox-water": {"reflection", "refraction"}, "default": {"reflection", "refraction"},
           "sibenik-glass": {"refraction"}}
CLOSEST = ("primary", "reflection", "refraction")  # agreement column hit_agreement; shadow: shadow_agreement


def not_cast_expected(name):
    config = REAL_RUNS[name][0] if name in REAL_RUNS else KILLED_RUN[0]
    return next(v for k, v in NOT_CAST.items() if config == k or config.startswith(k + "-"))


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def meta_of(run):
    return json.loads((run / "run.json").read_text())


def groups(frames):
    """(method, ray_type, bounce) -> frames.csv rows, as strings."""
    out = {}
    for r in frames:
        out.setdefault((r["method"], r["ray_type"], r["bounce"]), []).append(r)
    return out


def check_summary(run, rows):
    """`oqtools summarize`'s CSV records of one run against its own frames.csv and run.json: every group,
    the frames, rays per frame, MRays/s = sum rays / sum ms, vs p16, the minimum agreements, and the
    note of every ray type not cast (the plan's reason, which the rows' note cells carry too)."""
    meta, frames = meta_of(run), read_csv(run / "frames.csv")
    by_key = groups(frames)
    assert [(r["method"], r["ray_type"], r["bounce"]) for r in rows] == sorted(
        by_key, key=lambda k: ([r["method"] for r in frames].index(k[0]), [r["ray_type"] for r in frames].index(k[1]),
                               int(k[2])))
    assert {r["method"] for r in rows} == set(meta["config"]["run"]["methods"])
    plan = meta["ray_plan"]["ray_types"]
    rate = {}
    for r in rows:
        mine = by_key[(r["method"], r["ray_type"], r["bounce"])]
        assert int(r["frames"]) == len(mine) == len({f["frame"] for f in mine}), r
        cast = [f for f in mine if f["clock"] != "none"]
        if not cast:
            reason = plan[r["ray_type"]]["reason"]
            assert reason and all(f["note"] == reason and f["rays"] == "0" for f in mine), mine
            assert r["note"] == f"0 rays: {reason}" and r["rays_per_frame"] == "0" and r["mrays_s"] == "", r
            continue
        assert r["note"] == "" and all(f["note"] == "" for f in mine), r
        rays, ms = sum(int(f["rays"]) for f in cast), sum(float(f["cast_ms"]) for f in cast)
        assert float(r["rays_per_frame"]) == pytest.approx(rays / len(cast))
        if ms > 0:
            assert float(r["mrays_s"]) == pytest.approx(rays / (ms * 1e3), rel=1e-6), r
            rate[(r["method"], r["ray_type"], r["bounce"])] = float(r["mrays_s"])
        column = "hit_agreement" if r["ray_type"] in CLOSEST else "shadow_agreement"
        if r["ray_type"] != "frame" and r["method"] != "truth":  # truth is not compared with itself
            values = [float(f[column]) for f in cast if f[column]]
            if rays:
                assert values and float(r[f"min_{column}"]) == pytest.approx(min(values)), (r, column)
            else:
                assert r[f"min_{column}"] == ("" if not values else r[f"min_{column}"]), r
    for (method, ray_type, bounce), value in rate.items():
        p16 = rate.get(("embree-packet16", ray_type, bounce))
        row = next(r for r in rows if (r["method"], r["ray_type"], r["bounce"]) == (method, ray_type, bounce))
        if p16:
            assert float(row["vs_embree-packet16"]) == pytest.approx(value / p16, rel=1e-6)


@pytest.mark.parametrize("name", RUN_NAMES)
def test_summarize_every_real_run(real_runs, name):
    run = real_runs[name]
    meta = meta_of(run)
    p = oqtools("summarize", run, "--format", "csv")
    assert p.returncode == 0, p.stderr  # on the old TEXT_COLUMNS: "note: '...' is not a number", exit 2
    rows = list(csv.DictReader(p.stdout.splitlines()))
    check_summary(run, rows)
    # The ray types: what the plan casts, what it cannot (a note), and the OQ method's frame.
    plan = meta["ray_plan"]["ray_types"]
    # (types asked for: the shipped configs do not ask for AO and diffuse rays)
    assert {t for t, e in plan.items() if not e["run"] and e["requested"]} == not_cast_expected(name)
    assert not plan["ao"]["run"] and not plan["diffuse"]["run"]
    notes = {r["ray_type"] for r in rows if r["note"]}
    assert notes == not_cast_expected(name)
    assert {r["ray_type"] for r in rows} == {"primary", "shadow", "reflection", "refraction", "frame"}
    frame = [r for r in rows if r["ray_type"] == "frame"]
    assert [r["method"] for r in frame] == ["oq"] and float(frame[0]["frame_shadow_agreement_exact"]) > 0.9
    assert math.isfinite(float(frame[0]["min_psnr_db"]))
    for t, e in plan.items():  # cast: timed rows (a view may reach none of its glass: 0 rays, timed)
        if e["run"]:
            assert all(r["clock"] not in ("", "none") for r in rows if r["ray_type"] == t), t
    reached = {r["ray_type"] for r in rows if float(r["rays_per_frame"]) > 0}
    assert reached >= {"primary", "shadow", "frame"} | REACHED.get(REAL_RUNS.get(name, KILLED_RUN)[0], set())
    # The text and markdown tables: every method (by its label), ray type and note.
    for fmt in ("text", "markdown"):
        p = oqtools("summarize", run, "--format", fmt)
        assert p.returncode == 0, p.stderr
        for method in meta["config"]["run"]["methods"]:
            assert runs.method_label(meta, method) in p.stdout, (fmt, method)
        for t in not_cast_expected(name):
            reason = plan[t]["reason"]
            assert f"{t}: {reason}" in p.stdout and f"0 rays: {reason}" in p.stdout, (fmt, t)
        assert f"ray plan{'**' if fmt == 'markdown' else ''}" in p.stdout
    frames_done = meta["frames_done"]
    if name == "killed":
        assert meta["status"] == "running" and frames_done == KILLED_RUN[1] - 1
        assert f"killed (its process is gone; oqbench run --resume continues it), {frames_done} of" in p.stdout
        assert {int(r["frames"]) for r in rows} == {frames_done}
    else:
        assert meta["status"] == "complete" and frames_done == REAL_RUNS[name][1]
        assert "warning  run is" not in p.stdout


def test_the_real_runs_cover_every_shipped_config(real_runs):
    """Every configs/*.toml is among the runs, each on its own scene and camera path."""
    shipped = {p.stem for p in (ROOT / "configs").glob("*.toml")}
    assert shipped == {cfg for cfg, _, _ in REAL_RUNS.values()}
    scenes = {name: meta_of(real_runs[name])["scene"]["name"] for name in REAL_RUNS}
    assert scenes["conference-walk"] == scenes["conference-aila-laine"] == "conference"
    assert {scenes[n] for n in ("sibenik", "sibenik-glass", "sibenik-walk", "sibenik-aila-laine")} == {"sibenik"}
    assert scenes["cornellbox-water"] == "CornellBox-Water" and scenes["default"] == "default-room"
    # The signature views and the walks move the camera: their frames differ, a static view's do not.
    for name, moving in (("conference-aila-laine", True), ("sibenik-walk", True), ("sibenik", False)):
        seen = {}
        for r in read_csv(real_runs[name] / "frames.csv"):
            if r["method"] == "truth" and r["ray_type"] in ("primary", "shadow") and r["bounce"] == "0":
                seen.setdefault(r["frame"], []).append((r["rays"], r["hits"], r["psnr_ref_db"]))
        assert (len({tuple(v) for v in seen.values()}) > 1) == moving, (name, seen)


@pytest.mark.parametrize("name", ["conference", "sibenik", "cornellbox-water"])
def test_emulated_packet_widths_are_labelled(real_runs, name, tmp_path):
    """run.json says per Embree method whether its packet width is native on the device; `oqtools
    summarize` names an emulated one "embree-packet16 (emulated 2x8)" in its tables (on this AVX2 machine
    packet16 is two 8-wide halves), keeps the method key in its CSV, and a run without these
    fields (older binaries) prints plain names."""
    run = real_runs[name]
    meta = meta_of(run)
    libs = meta["libraries"]
    native_widths = libs["embree_native_packet_widths"]
    assert libs["embree_isa_used"] and 1 in native_widths and 4 in native_widths
    text = oqtools("summarize", run).stdout
    csv_rows = list(csv.DictReader(oqtools("summarize", run, "--format", "csv").stdout.splitlines()))
    embree = [m for m in meta["config"]["run"]["methods"] if m.startswith("embree-")]
    assert embree
    for method in embree:
        info, desc = meta["methods"][method]["build_info"], meta["methods"][method]["description"]
        width, kernel = int(info["embree_packet_width"]), int(info["embree_kernel_width"])
        assert (info["embree_packet_native"] == 1) == (width in native_widths), (method, info, native_widths)
        assert {r["embree_packets"] for r in csv_rows if r["method"] == method} == {desc["embree_packets"]}
        if info["embree_packet_native"] == 0:
            assert kernel < width and desc["embree_packets"] == f"{width}-wide packets, emulated as " \
                                                                f"{width // kernel} x {kernel}-wide"
            assert f"{method} (emulated {width // kernel}x{kernel})" in text
            assert f"{method}: {desc['embree_packets']}" in text  # the header's embree line
        else:
            assert f"{method} (emulated" not in text
    if 16 not in native_widths:  # AVX2 or SSE: 16-wide packets run as narrower ones
        assert "embree-packet16 (emulated" in text and "embree-packet16 was emulated as" in text
    assert f"ISA {libs['embree_isa_used']}" in text
    # Without the fields (an older run): plain names, no embree line, empty embree_packets.
    old = tmp_path / "old"
    shutil.copytree(run, old)
    for key in ("embree_isa", "embree_isa_used", "embree_cpu_isa", "embree_native_packet_widths"):
        meta["libraries"].pop(key, None)
    for method in embree:
        for key in ("embree_packet_native", "embree_kernel_width", "embree_packet_width"):
            meta["methods"][method]["build_info"].pop(key, None)
        for key in ("embree_packets", "embree_isa", "embree_isa_used"):
            meta["methods"][method]["description"].pop(key, None)
    (old / "run.json").write_text(json.dumps(meta))
    p = oqtools("summarize", old)
    assert p.returncode == 0 and "(emulated" not in p.stdout and " was emulated" not in p.stdout, p.stderr
    assert "\nembree " not in p.stdout and "libraries  embree 3." in p.stdout
    p = oqtools("summarize", old, "--format", "csv")
    assert p.returncode == 0 and {r["embree_packets"] for r in csv.DictReader(p.stdout.splitlines())} == {""}


@pytest.mark.parametrize("name", RUN_NAMES)
def test_perf_check_every_real_run(real_runs, name, tmp_path):
    run = real_runs[name]
    baseline = tmp_path / "baseline.csv"
    p = oqtools("perf", "check", run, "--baseline", baseline, "--write-baseline")
    if name == "killed":  # a baseline from an incomplete run is refused
        assert p.returncode == 2 and "complete" in p.stderr and not baseline.exists(), p.stderr
        return
    assert p.returncode == 0, p.stderr
    base = read_csv(baseline)
    frames = read_csv(run / "frames.csv")
    assert {(r["method"], r["ray_type"], r["bounce"]) for r in base} == set(groups(frames))
    for r in base:  # the 0-ray rows of the ray types not cast are stored with an empty rate
        if r["clock"] == "none":
            assert r["mrays_s"] == "" and r["rays_per_frame"] == "0", r
        else:
            assert r["mrays_s"] != "" or r["rays_per_frame"] == "0", r
    p = oqtools("perf", "check", run, "--baseline", baseline)
    assert p.returncode == 0, p.stdout + p.stderr
    # A baseline that promised twice the rate of embree-packet16's primary rays fails that row.
    i = next(k for k, r in enumerate(base) if r["method"] == "embree-packet16" and r["ray_type"] == "primary")
    base[i]["mrays_s"] = str(2 * float(base[i]["mrays_s"]))
    with open(baseline, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(base[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(base)
    p = oqtools("perf", "check", run, "--baseline", baseline)
    assert p.returncode == 1, p.stdout + p.stderr
    failed = [line.split() for line in p.stdout.splitlines() if "  FAIL  " in line]
    assert [line[1:4] for line in failed] == [["embree-packet16", "primary", "0"]], p.stdout
    assert f"FAIL: 1 of {len(base)} rows regressed" in p.stdout, p.stdout


def test_perf_track_records_and_exports_every_real_run(real_runs, tmp_path):
    history = tmp_path / "history.jsonl"
    complete = [n for n in RUN_NAMES if n != "killed"]
    for name in complete:
        p = oqtools("perf", "record", real_runs[name], "--history", history, "--case", name)
        assert p.returncode == 0, p.stderr
    p = oqtools("perf", "record", real_runs["killed"], "--history", history, "--case", "killed")
    assert p.returncode == 2 and "record only complete runs" in p.stderr, p.stderr
    entries = [json.loads(line) for line in history.read_text().splitlines()]
    assert [e["case"] for e in entries] == complete
    for e in entries:
        frames = read_csv(real_runs[e["case"]] / "frames.csv")
        assert {(f["method"], f["ray_type"], f["bounce"]) for f in e["figures"]} == \
            {(m, t, int(b)) for m, t, b in groups(frames)}
    for fmt in ("gbench", "bencher", "gab"):
        out = tmp_path / f"export.{fmt}.json"
        p = oqtools("perf", "export", "--history", history, "--format", fmt, "--out", out)
        assert p.returncode == 0, p.stderr
        doc = json.loads(out.read_text())
        names = ([b["name"] for b in doc["benchmarks"]] if fmt == "gbench" else list(doc) if fmt == "bencher"
                 else [b["name"] for b in doc])
        for name in complete:  # every case, its oq primary rays and the frame; no not-cast type
            assert any(n.startswith(f"{name}/oq/primary/0") for n in names), (fmt, name)
            assert any(n.startswith(f"{name}/oq/frame/0") for n in names), (fmt, name)
        assert not any(n.startswith("conference/oq/reflection") for n in names), fmt


def test_plot_run_draws_every_real_run(real_runs, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    for name in RUN_NAMES:
        out = tmp_path / name
        assert plot.main(["run", str(real_runs[name]), "--out", str(out), "--dpi", "60"]) == 0, name
        err = capsys.readouterr().err
        for t in not_cast_expected(name):  # said on stderr, no panel
            assert f"{t} rays were not cast" in err, (name, err)
        png = out / "frames.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5_000, name


# ---- a real sweep: render.max_depth = 0, 1 x oq.query_stride = 1, 2 ----------------------------

POINTS = ["max_depth-0__query_stride-1", "max_depth-0__query_stride-2", "max_depth-1__query_stride-1",
          "max_depth-1__query_stride-2"]


def test_sweep_gathers_the_real_points(real_sweep):
    out, done = real_sweep
    index = json.loads((out / "sweep.json").read_text())
    assert [p["name"] for p in index["points"]] == POINTS and {p["status"] for p in index["points"]} == {"complete"}
    assert "4 complete points" in done.stdout
    rows = read_csv(out / "sweep.csv")
    assert list(rows[0])[:3] == ["point", "render.max_depth", "oq.query_stride"]
    for point in POINTS:
        mine = [r for r in rows if r["point"] == point]
        # The point's rows are the summary records of its folder, cell for cell.
        run = runs.load_run(out / point)
        records = runs.summarize_run(run)
        assert len(mine) == len(records)
        for r, rec in zip(mine, records):
            assert {k: r[k] for k in rec} == {k: common.csv_cell(v) for k, v in rec.items()}
        check_summary(out / point, [{k: v for k, v in r.items()} for r in mine])
        reflection = [r for r in mine if r["ray_type"] == "reflection"]
        if point.startswith("max_depth-0"):  # the mirror's rays are not cast at depth 0
            assert [(r["rays_per_frame"], r["note"]) for r in reflection] == [("0", "0 rays: render.max_depth = 0")] * 3
            assert {r["bounce"] for r in mine if r["ray_type"] == "shadow"} == {"0"}
        else:
            assert all(float(r["rays_per_frame"]) > 0 and r["note"] == "" for r in reflection)
            assert {r["bounce"] for r in mine if r["ray_type"] == "shadow"} == {"0", "1"}
        assert {r["note"] for r in mine if r["ray_type"] == "refraction"} == {
            "0 rays: " + meta_of(out / point)["ray_plan"]["ray_types"]["refraction"]["reason"]}


def test_slurm_result_reading_on_the_real_sweep(real_sweep, tmp_path):
    """What --backend slurm does after its array ends (slurm.finish: each point's status from
    its run.json and its task's last state; then sweep.csv as locally) on the real points: the same
    sweep.csv, and a point whose run stopped early is reported, not gathered."""
    src, _ = real_sweep
    out = tmp_path / "sweep"
    shutil.copytree(src, out)
    local = (out / "sweep.csv").read_text()
    (out / "sweep.csv").unlink()
    index = json.loads((out / "sweep.json").read_text())
    points = [{"name": p["name"], "values": p["values"]} for p in index["points"]]
    grid = [(g["key"], g["values"]) for g in index["grid"]]
    pending = [(p, {"slurm_job_id": f"7_{i}"}) for i, p in enumerate(points)]
    saved = []
    failed = slurm.finish(out, pending, {i: "COMPLETED" for i in range(len(points))}, lambda: saved.append(1))
    assert failed == [] and saved and all(e["status"] == "complete" for _, e in pending)
    n, left_out = sweep.write_sweep_csv(out, grid, points, 0)
    assert left_out == [] and (out / "sweep.csv").read_text() == local and n == len(local.splitlines()) - 1
    # A task pre-empted after its first frame: run.json says interrupted.
    stopped = out / POINTS[0] / "run.json"
    meta = json.loads(stopped.read_text())
    stopped.write_text(json.dumps({**meta, "status": "interrupted", "frames_done": 1}))
    failed = slurm.finish(out, pending, {i: "PREEMPTED" if i == 0 else "COMPLETED" for i in range(4)},
                                  lambda: None)
    assert failed == [POINTS[0]] and pending[0][1]["status"] == "preempted"
    n, left_out = sweep.write_sweep_csv(out, grid, points, 0)
    assert left_out == [POINTS[0]] and {r["point"] for r in read_csv(out / "sweep.csv")} == set(POINTS[1:])


def test_tradeoff_and_image_metrics_on_the_real_sweep(real_sweep, tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("flip_evaluator")
    out, _ = real_sweep
    for point in POINTS:  # FLIP of every method's Whitted image and the OQ frame against the reference
        p = oqtools("images", out / point)
        assert p.returncode == 0, p.stderr
        rows = read_csv(out / point / "image_metrics.csv")
        assert {(r["method"], r["image"]) for r in rows} == {("oq", "whitted"), ("oq", "frame"), ("truth", "whitted"),
                                                             ("embree-packet16", "whitted")}, point
        # Against the run's deep reference, at max_depth 0 too: its plan casts no reflection, but the
        # reference still shows the mirror (it was once truth itself, and the loss hidden).
        assert all(r["against"] == "reference" and 0 <= float(r["flip_mean"]) < 0.5 for r in rows), rows
        assert float(next(r["flip_mean"] for r in rows if r["method"] == "oq" and r["image"] == "whitted")) > 0
    exact = "max_depth-1__query_stride-1"
    p = oqtools("tradeoff", out, "--out", tmp_path, "--exact", exact)
    assert p.returncode == 0, p.stdout + p.stderr
    rows = read_csv(tmp_path / "tradeoff.csv")
    series = {}
    for r in rows:
        series.setdefault((r["method"], r["ray_type"]), set()).add(r["point"])
    # Every method's primary and shadow rays at every point, the frame of oq; reflection rays only
    # where they were cast (max_depth 1); never the refraction the mirror box cannot produce.
    for method in ("oq", "embree-packet16", "truth"):
        assert series[(method, "primary")] == series[(method, "shadow")] == set(POINTS), method
        assert series[(method, "reflection")] == {p for p in POINTS if p.startswith("max_depth-1")}, method
    assert series[("oq", "frame")] == set(POINTS) and not any(t == "refraction" for _, t in series)
    for r in rows:
        assert r["psnr_db"] and r["flip"] and float(r["cost_ms"]) > 0, r
        assert (r["point"] == exact) == r["settings"].endswith("(exact)"), r
        assert float(r["speedup_vs_exact"]) == pytest.approx(
            float(next(x["cost_ms"] for x in rows if (x["method"], x["ray_type"], x["point"]) ==
                       (r["method"], r["ray_type"], exact))) / float(r["cost_ms"]), rel=1e-3)
    # Fewer bounces cost accuracy: depth 0 (no mirror) is below depth 1 for every method's image
    # (measured 20.3-20.8 dB against 28.4-32.9 dB at 32x24; depth 0 once came out above).
    psnr = {(r["method"], r["ray_type"], r["point"]): float(r["psnr_db"]) for r in rows}
    for method in ("oq", "embree-packet16", "truth"):
        assert psnr[(method, "primary", "max_depth-0__query_stride-1")] < \
            psnr[(method, "primary", "max_depth-1__query_stride-1")] - 1, (method, psnr)
    assert (tmp_path / "front.md").read_text().startswith("# Speed/accuracy trade")
    assert (tmp_path / "pareto.png").stat().st_size > 10_000


def test_plot_sweep_draws_the_real_sweep(real_sweep, tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    out, _ = real_sweep
    p = oqtools("plot", "sweep", out, "--x", "query_stride", "--curve", "max_depth", "--reference",
               "embree-packet16", "--ray-types", "primary,shadow,reflection,frame", "--out", tmp_path)
    assert p.returncode == 0, p.stderr
    for t in ("primary", "shadow", "reflection", "frame"):
        png = tmp_path / f"sweep-{t}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", t


def test_plot_sweep_draws_every_point_of_the_real_sweep(real_sweep, tmp_path, monkeypatch):
    """The plotted curves are sweep.csv's: per ray type a curve per max_depth, its points the OQ
    method's median cast ms over query_stride, and the reference's mean as a flat line."""
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    import plot_capture
    out, _ = real_sweep
    types = ("primary", "shadow", "reflection", "frame")
    figures = plot_capture.drawn(monkeypatch, ["sweep", out, "--x", "query_stride", "--curve", "max_depth",
                                               "--reference", "embree-packet16", "--ray-types", ",".join(types),
                                               "--out", tmp_path])
    with open(out / "sweep.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["clock"] != "none" and r["bounce"] == "0"]
    assert len(figures) == len(types)
    for t, [ax] in zip(types, figures):
        of = [r for r in rows if r["ray_type"] == t]
        curves = {}
        for r in sorted((r for r in of if r["method"] == "oq"), key=lambda r: int(r["oq.query_stride"])):
            xs, ys = curves.setdefault(f"render.max_depth {r['render.max_depth']}", ([], []))
            xs.append(float(r["oq.query_stride"]))
            ys.append(float(r["cast_ms_median"]))
        assert curves, t
        ref = [float(r["cast_ms_median"]) for r in of if r["method"] == "embree-packet16"]
        lines = dict(ax["lines"])
        if ref:  # not for the frame, which only the OQ method has
            assert lines.pop("embree-packet16")[1] == pytest.approx([sum(ref) / len(ref)] * 2), t
        assert lines == curves, t  # reflection rays: no curve at max_depth 0, where none are cast


@pytest.mark.parametrize("name", ["conference", "sibenik"])
def test_the_gl_kernels_agree_with_truth_on_the_real_scenes(real_runs, name):
    """The GL traversal kernels (docs/gl-kernels.md) on Conference and Sibenik: on every row with
    rays, agreement >= 0.9999 and no less than the OQ method's on the same rays (measured at
    1024x768: 0.999997-1.000000, the report's; at 32x24 every ray agrees)."""
    with open(real_runs[name] / "frames.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    oq = {(r["frame"], r["ray_type"], r["bounce"]): r for r in rows if r["method"] == "oq"}
    for kernel in ("gl-while-while", "gl-speculative-while-while"):
        mine = [r for r in rows if r["method"] == kernel and int(r["rays"]) > 0]
        assert {r["ray_type"] for r in mine} >= {"primary", "shadow"}, kernel
        for r in mine:
            column = "hit_agreement" if r["ray_type"] in CLOSEST else "shadow_agreement"
            other = oq[(r["frame"], r["ray_type"], r["bounce"])]
            assert r["rays"] == other["rays"], (kernel, r["ray_type"])  # the same rays
            assert float(r[column]) >= 0.9999 and float(r[column]) >= float(other[column]), (kernel, r)
