"""Kill tests (docs/reliability.md): oqbench killed with SIGKILL at chosen points (failpoints,
bench/failpoint.hpp: the process sends itself SIGKILL there, as `kill -9` or an out-of-memory kill
would) leaves every completed frame readable with no torn row, a valid run.json, images that are
whole or absent, a run summarize.py reads (as killed), and one that --resume completes."""
import collections
import csv
import json
import os
import subprocess
import sys

import pytest
from PIL import Image

from conftest import ROOT

FRAMES = 5
ARGS = ["--no-progress", "--set", "render.width=32", "--set", "render.height=24", "--set",
        "scene.object_triangles=500", "--set", 'run.methods=["oq","embree-packet16"]', "--set",
        'run.ray_types=["primary","shadow","frame"]', "--set", f"camera.frames={FRAMES}", "--set",
        "run.images=true", "--set", f"run.image_frames={list(range(FRAMES))}"]

# (failpoint, pass at which it kills): the 3rd frame's start; the 3rd frame's rows before they reach
# frames.csv; run.json.tmp written before its rename (the 4th rewrite: after frame 1); an image
# written before its rename (the 25th: a frame writes 20, so in frame 1).
POINTS = [("frame", 3), ("csv-write", 3), ("run-json-tmp", 4), ("image", 25)]


def rows_by_frame(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        columns = reader.fieldnames
    for r in rows:  # a torn row has too few fields (None values) or an unparsable number
        assert None not in r.values() and set(r) == set(columns), r
        int(r["frame"]), int(r["rays"])
    by = collections.defaultdict(list)
    for r in rows:
        by[int(r["frame"])].append(r)
    return by


@pytest.mark.parametrize("point,hit", POINTS, ids=[p for p, _ in POINTS])
def test_killed_at_a_point_keeps_what_was_done_and_resumes(oqbench, tmp_path, point, hit):
    out = tmp_path / "run"
    p = subprocess.run([str(oqbench), *ARGS, "--out", str(out)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300, env={**os.environ, "OQBENCH_FAILPOINT": f"{point}:{hit}"},
                       stdin=subprocess.DEVNULL)
    assert p.returncode == -9, (p.returncode, p.stderr)
    meta = json.loads((out / "run.json").read_text())  # valid JSON, whatever the point
    assert meta["status"] == "running" and 0 <= meta["frames_done"] < FRAMES
    by = rows_by_frame(out / "frames.csv")
    per_frame = {len(v) for v in by.values()}
    assert len(per_frame) <= 1, per_frame  # no frame is half written
    assert sorted(by) == list(range(len(by))) and len(by) >= meta["frames_done"]
    for png in (out / "images").glob("*.png") if (out / "images").exists() else []:
        if ".tmp." in png.name:
            continue  # the image being written when the process died: never renamed into place
        with Image.open(png) as im:
            im.load()  # a whole image decodes
    said = subprocess.run([sys.executable, str(ROOT / "scripts" / "summarize.py"), str(out)], capture_output=True,
                          text=True, timeout=60)
    assert said.returncode == 0 and "killed" in said.stdout, said.stdout + said.stderr
    r = subprocess.run([str(oqbench), "run", "--resume", str(out)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stderr
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == FRAMES
    by = rows_by_frame(out / "frames.csv")
    assert sorted(by) == list(range(FRAMES)) and len({len(v) for v in by.values()}) == 1
    for f in range(FRAMES):
        with Image.open(out / "images" / f"default-room-oq-f{f:04d}.png") as im:
            im.load()


def test_a_failpoint_that_is_not_reached_changes_nothing(oqbench, tmp_path):
    out = tmp_path / "run"
    p = subprocess.run([str(oqbench), *ARGS, "--out", str(out)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300, env={**os.environ, "OQBENCH_FAILPOINT": "frame:99"}, stdin=subprocess.DEVNULL)
    assert p.returncode == 0, p.stderr
    assert json.loads((out / "run.json").read_text())["status"] == "complete"
    assert not list((out / "images").glob("*.tmp.*"))
