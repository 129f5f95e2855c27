"""What oqbench really writes, read back as a user does: run.json's fields, the images (which frames,
and what is in them), and oqtools (summarize, perf check, plot run) on that output rather than on
synthetic files; one small run of the default room (every method kind, every ray type and the OQ
method's frame) serves those tests. Then sweeps stopped from outside, with the real binary:
SIGTERM of `oqtools sweep` and its --timeout (SIGINT and SIGTERM of oqbench itself: test_cli.py)."""
import csv
import datetime
import json
import math
import os
import pathlib
import struct
import subprocess
import zlib

import pytest

from conftest import OQTOOLS, ROOT, oqtools

W, H, FRAMES = 48, 36, 3
METHODS = ["oq", "embree-packet16", "truth"]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_png(path):
    """An 8-bit RGB, non-interlaced PNG (what OpenImageIO writes here) as rows of (r, g, b)."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 2, 0), (path, depth, colour, interlace)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride, rows, prev = zlib.decompress(idat), 3 * width, [], bytearray(3 * width)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b, c = prev[i], prev[i - 3] if i >= 3 else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[3 * x:3 * x + 3]) for x in range(width)])
        prev = line
    return rows


@pytest.fixture(scope="module")
def real_run(oqbench, tmp_path_factory):
    out = tmp_path_factory.mktemp("real") / "run"
    p = subprocess.run([str(oqbench), "--out", str(out), "--no-progress",
                        "--set", f"render.width={W}", "--set", f"render.height={H}",
                        "--set", "scene.object_triangles=2000", "--set", f"camera.frames={FRAMES}",
                        "--set", "run.methods=" + json.dumps(METHODS),
                        "--set", 'run.ray_types=["primary","shadow","reflection","refraction"]', "--set", "run.frame_path=true",
                        "--set", "run.images=true", "--set", "run.image_frames=[0, -1]"],
                       capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr
    return out


def test_run_json_has_every_documented_field(real_run):
    meta = json.loads((real_run / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == meta["frames_planned"] == FRAMES
    started = datetime.datetime.fromisoformat(meta["started_utc"].replace("Z", "+00:00"))
    updated = datetime.datetime.fromisoformat(meta["updated_utc"].replace("Z", "+00:00"))
    assert started <= updated and started.tzinfo is not None
    o = meta["oqbench"]
    assert len(o["git_revision"]) == 40 and isinstance(o["git_dirty"], bool)
    assert o["build_type"] == "Release" and o["compiler"] and "--out" in o["command_line"]
    m = meta["machine"]
    assert m["cpu_model"] and m["hardware_threads"] >= 1 and m["memory_gib"] > 0 and m["os"] and m["hostname"]
    assert meta["libraries"]["embree"].startswith("3.")
    s = meta["scene"]
    assert s["name"] == "default-room" and s["source"].startswith("builtin:")
    assert s["triangles"] > 2000 and s["materials"] >= 2 and s["degenerate_triangles"] == 0
    assert all(lo < hi for lo, hi in zip(s["bounds_min"], s["bounds_max"])) and len(s["light"]) == 3
    assert meta["config"]["render"]["width"] == W and meta["config"]["run"]["methods"] == METHODS
    plan = meta["ray_plan"]
    assert set(plan["ray_types"]) == {"primary", "shadow", "reflection", "refraction", "ao", "diffuse"}
    # the room has a mirror and glass; AO and diffuse rays only when run.ray_types names them
    assert {t for t, v in plan["ray_types"].items() if v["run"]} == {"primary", "shadow", "reflection", "refraction"}
    assert plan["ray_types"]["ao"]["reason"].startswith("not in run.ray_types")
    assert plan["ray_types"]["ao"]["samples"] == plan["ray_types"]["diffuse"]["samples"] == 0
    assert plan["ray_types"]["ao"]["radius"] > 0 and meta["memory_estimate"]["sampled_sets"] == 0
    assert "depth" in plan["gbuffer_channels"] and plan["max_depth"] == 3
    assert set(meta["methods"]) == set(METHODS)
    for name, method in meta["methods"].items():
        assert method["build_ms"] > 0 and method["build_info"], name
    oq = meta["methods"]["oq"]["description"]
    assert oq["gl_renderer"] and oq["gl_version"].startswith("4.") and oq["oq_frame_surface"] == "exact"
    rows = read_csv(real_run / "frames.csv")
    assert meta["csv_columns"] == list(rows[0])
    # The summary adds up the rows: per method x ray type x bounce, frames and rays.
    for entry in meta["summary"]:
        mine = [r for r in rows if (r["method"], r["ray_type"], int(r["bounce"])) ==
                (entry["method"], entry["ray_type"], entry["bounce"])]
        assert entry["frames"] == len(mine) == FRAMES, entry
        assert entry["rays"] == sum(int(r["rays"]) for r in mine), entry
        assert entry["cast_ms"] == pytest.approx(sum(float(r["cast_ms"]) for r in mine), rel=1e-4)


def test_images_only_for_image_frames_and_their_content(real_run):
    images = real_run / "images"
    names = {p.name for p in images.iterdir()}
    for f in (0, FRAMES - 1):
        for m in METHODS:
            assert f"default-room-{m}-f{f:04d}.png" in names and f"default-room-{m}-f{f:04d}.exr" in names
        assert f"default-room-groundtruth-f{f:04d}.png" in names
        assert f"default-room-groundtruth-direct-f{f:04d}.png" in names
        assert f"default-room-oq-frame-f{f:04d}.png" in names
    assert not any("-f0001." in n for n in names), sorted(n for n in names if "-f0001." in n)  # not an image frame

    truth = read_png(images / "default-room-groundtruth-f0000.png")
    assert len(truth) == H and len(truth[0]) == W
    colours = {px for line in truth for px in line}
    assert len(colours) > 50  # a shaded room, not a flat fill
    # Every method's image is truth's to within one 8-bit step (measured: identical; float rounding
    # may flip a value at a rounding boundary).
    for m in ("embree-packet16", "oq"):
        img = read_png(images / f"default-room-{m}-f0000.png")
        worst = max(abs(a - b) for la, lb in zip(img, truth) for pa, pb in zip(la, lb) for a, b in zip(pa, pb))
        assert worst <= 1, m
    # The OQ frame against truth's direct light: the same picture but for a few edge pixels.
    frame = read_png(images / "default-room-oq-frame-f0000.png")
    direct = read_png(images / "default-room-groundtruth-direct-f0000.png")
    off = sum(max(abs(a - b) for a, b in zip(pa, pb)) > 8 for la, lb in zip(frame, direct) for pa, pb in zip(la, lb))
    assert off <= 2, off  # measured: 0 of 1,728 (at larger sizes 1 in 36,000: rasterization at an edge)
    assert direct != truth  # direct light only: the mirror and the glass look different
    pair = read_png(images / "default-room-oq-vs-groundtruth-f0000.png")
    assert len(pair) == H and len(pair[0]) == 2 * W + 8
    assert [line[W + 8:] for line in pair] == truth


def test_non_finite_values_are_written_as_documented_and_read_back(real_run):
    """truth's images equal the reference's own rays' answers: PSNR is infinite, written as `inf`
    (docs/output.md, "Non-finite values"), which Python and pandas read as float infinity."""
    import math

    import pandas
    text = (real_run / "frames.csv").read_text()
    truth_rows = [r for r in read_csv(real_run / "frames.csv") if r["method"] == "truth" and r["psnr_db"]]
    assert truth_rows and all(r["psnr_db"] == "inf" for r in truth_rows)
    assert "nan" not in text.split(",")
    frame = pandas.read_csv(real_run / "frames.csv")
    psnr = frame.loc[frame["method"] == "truth", "psnr_db"].dropna()
    assert len(psnr) == len(truth_rows) and all(math.isinf(v) and v > 0 for v in psnr)
    p = oqtools("summarize", real_run)
    assert p.returncode == 0, p.stderr


def test_summarize_reads_the_run(real_run):
    p = oqtools("summarize", real_run, "--format", "csv")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(p.stdout.splitlines()))
    frames = read_csv(real_run / "frames.csv")
    keys = {(r["method"], r["ray_type"], r["bounce"]) for r in frames}
    assert {(r["method"], r["ray_type"], r["bounce"]) for r in rows} == keys
    for r in rows:
        mine = [f for f in frames if (f["method"], f["ray_type"], f["bounce"]) == (r["method"], r["ray_type"],
                                                                                  r["bounce"])]
        rays, ms = sum(int(f["rays"]) for f in mine), sum(float(f["cast_ms"]) for f in mine)
        if rays:
            assert float(r["mrays_s"]) == pytest.approx(rays / (ms * 1e3), rel=1e-3), r
    frame = [r for r in rows if r["ray_type"] == "frame"]
    assert len(frame) == 1 and frame[0]["method"] == "oq"
    p = oqtools("summarize", real_run)
    assert p.returncode == 0 and "embree-packet16" in p.stdout


def test_perf_check_on_the_run_against_its_own_baseline(real_run, tmp_path):
    baseline = tmp_path / "baseline.csv"
    p = oqtools("perf", "check", real_run, "--baseline", baseline, "--write-baseline")
    assert p.returncode == 0, p.stderr
    # Against itself every row passes, the PSNR included (a real run has inf and finite values).
    p = oqtools("perf", "check", real_run, "--baseline", baseline)
    assert p.returncode == 0, p.stdout + p.stderr
    # A baseline that promised a better image fails the row.
    rows = read_csv(baseline)
    i = next(k for k, r in enumerate(rows) if r["method"] == "oq" and r["ray_type"] == "frame")
    assert math.isfinite(float(rows[i]["min_psnr_db"]))
    rows[i]["min_psnr_db"] = str(float(rows[i]["min_psnr_db"]) + 1.0)
    with open(baseline, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    p = oqtools("perf", "check", real_run, "--baseline", baseline)
    assert p.returncode == 1 and "PSNR" in p.stdout and "below the baseline's" in p.stdout


def test_plot_run_draws_the_real_run(real_run, tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    p = oqtools("plot", "run", real_run, "--out", tmp_path)
    assert p.returncode == 0, p.stderr
    png = tmp_path / "frames.png"
    assert png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_run_draws_every_cast_ms_of_the_real_run(real_run, tmp_path, monkeypatch):
    """The plotted lines are frames.csv's: a panel per ray type and bounce cast, in each a line per
    method whose points are its cast_ms frame by frame (and below, the OQ method's queries)."""
    pytest.importorskip("matplotlib")
    pytest.importorskip("pandas")
    import plot_capture
    [axes] = plot_capture.drawn(monkeypatch, ["run", real_run, "--out", tmp_path])
    rows = [r for r in read_csv(real_run / "frames.csv") if r["clock"] != "none" and r["bounce"] == "0"]  # --bounce 0
    panels = list(dict.fromkeys((r["ray_type"], int(r["bounce"])) for r in rows))
    top = axes[:len(panels)]
    assert len(axes) == 2 * len(panels)  # cast ms above, queries below
    for (ray_type, bounce), ax in zip(sorted(panels, key=lambda p: ([t for t, _ in panels].index(p[0]), p[1])), top):
        assert ax["title"].startswith("whole frame" if ray_type == "frame" else f"{ray_type} rays"), ax["title"]
        of = [r for r in rows if (r["ray_type"], int(r["bounce"])) == (ray_type, bounce)]
        methods = list(dict.fromkeys(r["method"] for r in of))
        assert sorted(ax["lines"]) == sorted(methods), (ray_type, bounce, ax["lines"].keys())
        for m in methods:
            mine = [r for r in of if r["method"] == m]
            assert ax["lines"][m] == ([float(r["frame"]) for r in mine], [float(r["cast_ms"]) for r in mine]), (ray_type, m)
    queries = axes[len(panels)]["lines"]["oq"]
    first = panels[0]
    assert queries[1] == [float(r["queries"]) for r in rows if r["method"] == "oq"
                          and (r["ray_type"], int(r["bounce"])) == first]


# ---- runs stopped from outside --------------------------------------------------------------

LONG = ["--set", "render.width=160", "--set", "render.height=120", "--set", "scene.object_triangles=2000",
        "--set", 'run.methods=["truth"]', "--set", 'run.ray_types=["primary","shadow"]']


def sweep(*args, **kw):
    return subprocess.Popen([*OQTOOLS, "sweep", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def test_sweep_timeout_stops_a_point_and_goes_on(oqbench, tmp_path):
    cfg = ROOT / "configs" / "default.toml"
    out = tmp_path / "sw"
    # The point with 100000 frames runs into the timeout; the 1-frame point completes.
    p = sweep(cfg, "--grid", "camera.frames=100000,1", "--out", out, "--oqbench", oqbench, "--timeout", "3",
              *[a for i in range(0, len(LONG), 2) for a in (LONG[i], LONG[i + 1])])
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 1, stdout + stderr
    index = json.loads((out / "sweep.json").read_text())
    status = {pt["name"]: pt["status"] for pt in index["points"]}
    assert status == {"frames-100000": "timeout", "frames-1": "complete"}, status
    assert "frames-100000: timeout" in stderr
    slow = index["points"][0]
    assert 3.0 <= slow["seconds"] < 60 and slow["exit_code"] == 130  # stopped with SIGINT after a frame
    kept = read_csv(out / "frames-100000" / "frames.csv")
    assert len(kept) >= 2 and len(kept) % 2 == 0  # its completed frames are kept
    assert json.loads((out / "frames-100000" / "run.json").read_text())["status"] == "interrupted"
    assert {r["point"] for r in read_csv(out / "sweep.csv")} == {"frames-1"}


def test_sweep_sigterm_records_the_point_and_resumes(oqbench, tmp_path):
    cfg = ROOT / "configs" / "default.toml"
    out = tmp_path / "sw"
    # SIGTERM reaches the sweep at a known frame, not by the clock: at the start of the point's
    # third frame its oqbench sends it to the sweep and waits for the sweep's stop (a failpoint,
    # bench/failpoint.hpp), so the point keeps exactly 3 frames.
    args = [cfg, "--grid", "camera.frames=300,2", "--out", out, "--oqbench", oqbench, *LONG]
    p = sweep(*args, env={**os.environ, "OQBENCH_FAILPOINT": "frame:3:term-parent"})
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, stdout + stderr
    assert "interrupted; rerun the same command to resume" in stderr
    first, second = json.loads((out / "sweep.json").read_text())["points"]
    assert first["status"] == "interrupted" and first["exit_code"] == 130, first
    assert second["status"] == "pending", second
    assert not (out / "frames-2").exists()  # the sweep stopped: the next point never started
    rows = read_csv(out / "frames-300" / "frames.csv")
    assert len(rows) == 6  # 3 frames of 2 rows
    # The same command again: the interrupted point resumes after its last frame (oqbench run
    # --resume: its frames stay), then the one never started runs.
    p = sweep(*args)
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 0, stdout + stderr
    points = json.loads((out / "sweep.json").read_text())["points"]
    assert [pt["status"] for pt in points] == ["complete"] * 2
    assert points[0]["resumed"] == 1 and "frames-300: resuming" in stdout
    again = read_csv(out / "frames-300" / "frames.csv")
    assert len(again) == 600 and again[:len(rows)] == rows  # the kept frames are the first run's rows
    assert json.loads((out / "frames-300" / "run.json").read_text())["resumed"][0]["frames_kept"] == len(rows) // 2
    assert {r["point"] for r in read_csv(out / "sweep.csv")} == {"frames-300", "frames-2"}
