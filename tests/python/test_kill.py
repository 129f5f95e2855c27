"""Kill tests (docs/reliability.md): oqbench killed with SIGKILL at chosen points (failpoints,
bench/failpoint.hpp: the process sends itself SIGKILL there, as `kill -9` or an out-of-memory kill
would) leaves every completed frame readable with no torn row, a valid run.json, images that are
whole or absent, a run `oqtools summarize` reads (as killed), and one that --resume completes."""
import collections
import csv
import json
import os
import subprocess

import pytest
from PIL import Image

from conftest import OQTOOLS, ROOT

FRAMES = 5
ARGS = ["--no-progress", "--set", "render.width=32", "--set", "render.height=24", "--set",
        "scene.object_triangles=500", "--set", 'run.methods=["oq","embree-packet16"]', "--set",
        'run.ray_types=["primary","shadow"]', "--set", "run.frame_path=true", "--set", f"camera.frames={FRAMES}", "--set",
        "run.images=true", "--set", f"run.image_frames={list(range(FRAMES))}"]

# (failpoint, pass at which it kills), in the frame loop, while a frame's rows are written, while
# run.json is rewritten and while images are written, early, in the middle and at the end:
# - frame N: the start of frame N-1 (1: before any frame; 5: the last frame);
# - csv-write N: frame N-1's rows, before they reach frames.csv (1: the first frame's);
# - run-json-tmp N: run.json.tmp written but not renamed, at the N-th rewrite (2: the first after
#   the start; 4: after frame 1; 7: after the last frame, before "complete");
# - image N: an image written but not renamed (a frame writes 20: 1 is frame 0's first, 25 in
#   frame 1, 100 the last frame's last).
POINTS = [("frame", 1), ("frame", 3), ("frame", 5), ("csv-write", 1), ("csv-write", 3), ("csv-write", 5),
          ("run-json-tmp", 2), ("run-json-tmp", 4), ("run-json-tmp", 7), ("image", 1), ("image", 25),
          ("image", 100)]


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


@pytest.mark.parametrize("point,hit", POINTS, ids=[f"{p}-{n}" for p, n in POINTS])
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
    said = subprocess.run([*OQTOOLS, "summarize", str(out)], capture_output=True,
                          text=True, timeout=60)
    if by:
        assert said.returncode == 0 and "killed" in said.stdout, said.stdout + said.stderr
    else:  # killed before the first frame was complete: nothing to summarize, and it says so
        assert said.returncode == 2 and "killed before its first frame" in said.stderr, said.stderr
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


# `oqtools sweep` killed with SIGKILL in mid-point, with 300-frame points of the truth method (about 2 s
# each here), killed once the second point has written some frames.
SWEEP_SETS = ["--set", "render.width=160", "--set", "render.height=120", "--set", "scene.object_triangles=2000",
              "--set", 'run.methods=["truth"]', "--set", 'run.ray_types=["primary","shadow"]']


def start_sweep(oqbench, out, **kw):
    args = [*OQTOOLS, "sweep", str(ROOT / "configs" / "default.toml"), "--grid",
            "camera.frames=20,300,3", "--out", str(out), "--oqbench", str(oqbench), *SWEEP_SETS]
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL, **kw)


def wait_for_frames(path, frames, proc, seconds=120):
    import time
    deadline = time.time() + seconds
    while time.time() < deadline and proc.poll() is None:
        if path.exists() and len(path.read_text().splitlines()) > 2 * frames:  # 2 rows a frame
            return
        time.sleep(0.02)
    raise AssertionError(f"{path}: fewer than {frames} frames in {seconds} s")


def wait_gone(pid, seconds=60):
    import time
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


@pytest.mark.parametrize("what", ["sweep", "group"])
def test_killed_sweep_resumes_and_loses_no_frame(oqbench, tmp_path, what):
    """SIGKILL of the sweep alone (its oqbench gets SIGTERM from the kernel and stops after its
    frame: the sweep arranges that) or of the whole process group (the sweep and its oqbench, as a
    cancelled Slurm job or an out-of-memory kill of the cgroup): the same command again resumes the
    killed point after its last complete frame and runs the rest; every point ends with each of its
    frames exactly once, and sweep.csv has every point."""
    import signal
    out = tmp_path / "sw"
    p = start_sweep(oqbench, out, start_new_session=True)
    point = out / "frames-300"
    wait_for_frames(point / "frames.csv", 5, p)
    child = json.loads((point / "run.json").read_text())["process"]["pid"]
    if what == "sweep":
        os.kill(p.pid, signal.SIGKILL)
    else:
        os.killpg(p.pid, signal.SIGKILL)
    p.communicate(timeout=60)
    assert p.returncode == -9
    assert wait_gone(child), "the killed sweep's oqbench ran on"
    index = json.loads((out / "sweep.json").read_text())  # valid JSON: written by rename
    assert [pt["status"] for pt in index["points"]] == ["complete", "running", "pending"], index["points"]
    meta = json.loads((point / "run.json").read_text())
    assert meta["status"] == ("interrupted" if what == "sweep" else "running"), meta["status"]
    kept = rows_by_frame(point / "frames.csv")
    assert 5 <= len(kept) < 300 and sorted(kept) == list(range(len(kept)))

    p = start_sweep(oqbench, out)
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 0, stdout + stderr
    assert "frames-300: resuming" in stdout
    points = json.loads((out / "sweep.json").read_text())["points"]
    assert [pt["status"] for pt in points] == ["complete"] * 3
    for name, frames in [("frames-20", 20), ("frames-300", 300), ("frames-3", 3)]:
        by = rows_by_frame(out / name / "frames.csv")
        assert sorted(by) == list(range(frames)) and {len(v) for v in by.values()} == {2}, name
    again = rows_by_frame(point / "frames.csv")
    assert all(again[f] == kept[f] for f in kept)  # the kept frames are the first run's rows
    with open(out / "sweep.csv", newline="") as f:
        assert {r["point"] for r in csv.DictReader(f)} == {"frames-20", "frames-300", "frames-3"}
