"""A full disk (docs/reliability.md), on a small tmpfs: the run stops with exit 1 and one error line
naming the file it could not write and why, and every frame already in frames.csv is whole, as is
run.json. Needs root to mount the tmpfs (CI runs as root); skipped where mounting is refused."""
import csv
import json
import subprocess

import pytest


@pytest.fixture
def small_disk(tmp_path):
    mnt = tmp_path / "disk"
    mnt.mkdir()
    p = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=300k", "tmpfs", str(mnt)], capture_output=True, text=True)
    if p.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {p.stderr.strip()}")
    yield mnt
    subprocess.run(["umount", str(mnt)], check=True)


def test_a_full_disk_names_the_file_and_keeps_the_frames(oqbench, small_disk, tmp_path):
    out = small_disk / "run"
    p = subprocess.run([str(oqbench), "--out", str(out), "--no-progress", "--set", "render.width=32", "--set",
                        "render.height=24", "--set", "camera.frames=400", "--set", "scene.object_triangles=200",
                        "--set", 'run.methods=["embree-packet16"]'], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600, stdin=subprocess.DEVNULL)
    assert p.returncode == 1, (p.returncode, p.stderr)
    errors = [line for line in p.stderr.splitlines() if line.startswith("oqbench: error:")]
    assert len(errors) == 1 and str(out) in errors[0] and "No space left on device" in errors[0], p.stderr
    with open(out / "frames.csv", newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    assert rows and all(None not in r.values() for r in rows)
    frames = {}
    for r in rows:
        frames.setdefault(int(r["frame"]), []).append(r)
    assert sorted(frames) == list(range(len(frames))) and len({len(v) for v in frames.values()}) == 1
    meta = json.loads((out / "run.json").read_text())  # the last whole rewrite
    assert meta["frames_done"] <= len(frames) < 400


def test_a_short_write_of_frames_csv_leaves_no_half_frame(oqbench, tmp_path):
    """frames.csv itself hits the limit (a file size limit, RLIMIT_FSIZE, with SIGXFSZ ignored, so the
    write comes back short, as on a full disk): the frame's partial rows are cut off again."""
    import resource
    import signal

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (60_000, 60_000))

    out = tmp_path / "run"
    p = subprocess.run([str(oqbench), "--out", str(out), "--no-progress", "--set", "render.width=32", "--set",
                        "render.height=24", "--set", "camera.frames=400", "--set", "scene.object_triangles=200",
                        "--set", 'run.methods=["embree-packet16"]'], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600, stdin=subprocess.DEVNULL, preexec_fn=limit)
    assert p.returncode == 1, (p.returncode, p.stderr)
    errors = [line for line in p.stderr.splitlines() if line.startswith("oqbench: error:")]
    assert len(errors) == 1 and f"writing {out / 'frames.csv'} failed: File too large" in errors[0], p.stderr
    assert "cut off again" in errors[0]
    with open(out / "frames.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows and all(None not in r.values() for r in rows)
    frames = {}
    for r in rows:
        frames.setdefault(int(r["frame"]), []).append(r)
    assert sorted(frames) == list(range(len(frames))) and len({len(v) for v in frames.values()}) == 1
    assert (out / "frames.csv").stat().st_size < 60_000
