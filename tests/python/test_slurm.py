"""`oqtools sweep --backend slurm` against a real single-node Slurm (scripts/slurm_local.sh: Debian's
slurmctld, slurmd and munged), with the real oqbench on a tiny default room: submission as one
array, a failed point resubmitted by the rerun, Ctrl-C cancelling the array, and a requeued task
resuming after its last complete frame with the same counters as an uninterrupted run."""
import csv
import json
import os
import pathlib
import shutil
import signal
import subprocess
import tempfile
import time

import pytest

from conftest import OQTOOLS, ROOT
from oqtools import slurm, sweep

SWEEP = [*OQTOOLS, "sweep"]
SLURM_LOCAL = ROOT / "scripts" / "slurm_local.sh"
TINY = ["--set", "render.width=48", "--set", "render.height=32", "--set", "scene.object_triangles=2000",
        "--set", 'run.methods=["oq"]', "--set", 'run.ray_types=["primary","shadow"]']


@pytest.fixture(scope="module")
def cluster():
    if os.geteuid() != 0:
        pytest.skip("slurm_local.sh needs root (slurmd, munged as the munge user)")
    missing = [t for t in ("slurmctld", "slurmd", "munged", "sbatch") if not shutil.which(t)]
    if missing:  # bootstrap.sh --test-deps installs them; a test machine without them is broken
        pytest.fail(f"{', '.join(missing)} not installed: run scripts/bootstrap.sh --test-deps")
    folder = pathlib.Path(tempfile.mkdtemp(prefix="oqbench-slurm-"))  # munged (as munge) must reach it
    folder.chmod(0o755)
    env = dict(os.environ, OQBENCH_SLURM_PORT=str(7100 + os.getpid() % 800))
    up = subprocess.run(["bash", str(SLURM_LOCAL), "up", "--dir", str(folder)], env=env, capture_output=True,
                        text=True, timeout=60)
    assert up.returncode == 0, up.stderr
    env["SLURM_CONF"] = str(folder / "slurm.conf")
    env["OQBENCH_TEST_SLURM_DIR"] = str(folder)
    yield env
    down = subprocess.run(["bash", str(SLURM_LOCAL), "down", "--dir", str(folder)], env=env, capture_output=True,
                          text=True, timeout=60)
    assert down.returncode == 0, down.stderr
    status = subprocess.run(["bash", str(SLURM_LOCAL), "status", "--dir", str(folder)], env=env,
                            capture_output=True, text=True)
    assert status.returncode == 1 and "running" not in status.stdout, status.stdout
    shutil.rmtree(folder, ignore_errors=True)


def sweep_cmd(oqbench, out, frames, *extra):
    return [*SWEEP, str(ROOT / "configs" / "default.toml"), "--grid", "oq.sph_depth=3,4",
            *TINY, "--set", f"camera.frames={frames}", "--out", str(out), "--backend", "slurm", "--poll", "0.3",
            "--oqbench", str(oqbench), *extra]


def index(out):
    return {p["name"]: p for p in json.loads((out / "sweep.json").read_text())["points"]}


def squeue(env, *args):
    return subprocess.run(["squeue", "-h", "-r", "-t", "all", "-o", "%i|%T", *args], env=env, capture_output=True,
                          text=True).stdout.split()


def cluster_log(env, job=None):
    """The tail of slurmctld's log (and the job's record), for a failed assertion's message."""
    log = pathlib.Path(env["OQBENCH_TEST_SLURM_DIR"]) / "log" / "slurmctld.log"
    text = "\n".join(log.read_text(errors="replace").splitlines()[-25:]) if log.exists() else "(no log)"
    if job:
        text += "\n" + subprocess.run(["scontrol", "show", "job", job], env=env, capture_output=True, text=True).stdout
    return text


def untimed_rows(path):
    with open(path, newline="") as f:
        return [{k: v for k, v in r.items() if not (k.endswith("_ms") or k == "mrays_s")} for r in csv.DictReader(f)]


def wait_for(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    pytest.fail(f"timed out waiting for {what}")


def status_of(point_dir):
    try:
        return json.loads((point_dir / "run.json").read_text()).get("status")
    except (OSError, ValueError):
        return None


def frames_done(point_dir):
    try:
        return json.loads((point_dir / "run.json").read_text()).get("frames_done", 0)
    except (OSError, ValueError):
        return 0


def test_the_job_script_runs_the_console_entry(fake_oqbench, tmp_path):
    """What an array task runs, without a cluster: the job script execs `oqtools sweep
    --slurm-task` (the same console entry, from the same environment) on task
    $SLURM_ARRAY_TASK_ID, which runs its point as the local backend does."""
    exe, cfg, invocations = fake_oqbench
    out = tmp_path / "sweep"
    out.mkdir()
    tasks = [{"name": name, "dir": str(out / name), "oqbench": str(exe), "timeout": None,
              "cmd": sweep.command(str(exe), str(cfg), out / name, [], {"oq.sph_depth": depth})}
             for name, depth in (("sph_depth-3", "3"), ("sph_depth-99", "99"))]
    script = slurm.write_submission(out, 1, tasks)
    lines = script.read_text().splitlines()
    assert lines[0] == "#!/bin/sh" and lines[-1].startswith(f"exec {OQTOOLS[0]} ")
    assert lines[-1].endswith(f" sweep --slurm-task {out / 'slurm' / 'submit-1.json'}"), lines[-1]
    env = dict(os.environ, SLURM_ARRAY_TASK_ID="0", SLURM_JOB_ID="7")
    done = subprocess.run([str(script)], env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "oqtools sweep --slurm-task: sph_depth-3: complete (oqbench exit 0)" in done.stdout
    assert invocations() == ["sph_depth-3"] and (out / "sph_depth-3" / "frames.csv").is_file()
    failed = subprocess.run([str(script)], env=dict(env, SLURM_ARRAY_TASK_ID="1"), capture_output=True, text=True,
                            timeout=120)
    assert failed.returncode == 1 and "sph_depth-99: failed (oqbench exit 2)" in failed.stdout
    beyond = subprocess.run([str(script)], env=dict(env, SLURM_ARRAY_TASK_ID="2"), capture_output=True, text=True,
                            timeout=120)
    assert beyond.returncode == 2 and "SLURM_ARRAY_TASK_ID 2 is not a task of" in beyond.stderr


def test_failed_point_is_resubmitted(cluster, oqbench, tmp_path):
    # A wrapper that fails the sph_depth=4 point while the marker file exists.
    marker = tmp_path / "fail-depth-4"
    marker.touch()
    wrapper = tmp_path / "oqbench-wrapper"
    wrapper.write_text(f"#!/bin/sh\ncase \"$*\" in *oq.sph_depth=4*) [ -e {marker} ] && "
                       f"{{ echo 'injected failure' >&2; exit 1; }} ;; esac\nexec {oqbench} \"$@\"\n")
    wrapper.chmod(0o755)
    out = tmp_path / "sweep"
    first = subprocess.run(sweep_cmd(wrapper, out, 2), env=cluster, capture_output=True, text=True, timeout=300)
    assert first.returncode == 1, first.stdout + first.stderr
    points = index(out)
    assert points["sph_depth-3"]["status"] == "complete"
    assert points["sph_depth-4"]["status"] == "failed"
    assert points["sph_depth-4"]["slurm_state"] == "FAILED"
    assert "injected failure" in points["sph_depth-4"]["error"]
    assert "submitted 2 point(s) as job array" in first.stdout
    marker.unlink()
    second = subprocess.run(sweep_cmd(wrapper, out, 2), env=cluster, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stdout + second.stderr
    assert "submitted 1 point(s)" in second.stdout  # only the failed one
    points = index(out)
    assert all(p["status"] == "complete" for p in points.values())
    assert len(points["sph_depth-4"]["slurm_job_ids"]) == 2 and len(points["sph_depth-3"]["slurm_job_ids"]) == 1
    submissions = json.loads((out / "sweep.json").read_text())["slurm_submissions"]
    assert [s["points"] for s in submissions] == [["sph_depth-3", "sph_depth-4"], ["sph_depth-4"]]
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert {r["point"] for r in rows} == {"sph_depth-3", "sph_depth-4"}


def test_ctrl_c_cancels_the_array_and_the_rerun_resumes(cluster, oqbench, tmp_path):
    out = tmp_path / "sweep"
    frames = 400
    proc = subprocess.Popen(sweep_cmd(oqbench, out, frames), env=cluster, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    wait_for(lambda: frames_done(out / "sph_depth-3") >= 5, 120, "the first point's frames")
    proc.send_signal(signal.SIGINT)
    output, _ = proc.communicate(timeout=180)
    assert proc.returncode == 130, output
    assert "cancelling job array" in output
    array = json.loads((out / "sweep.json").read_text())["slurm_submissions"][0]["array_job_id"]
    states = dict(line.split("|") for line in squeue(cluster, "-j", array))
    assert states and all(s == "CANCELLED" for s in states.values()), states
    points = index(out)
    assert all(p["status"] == "cancelled" for p in points.values()), points
    kept = frames_done(out / "sph_depth-3")
    assert 0 < kept < frames
    assert json.loads((out / "sph_depth-3" / "run.json").read_text())["status"] == "interrupted"

    rerun = subprocess.run(sweep_cmd(oqbench, out, frames), env=cluster, capture_output=True, text=True, timeout=600)
    assert rerun.returncode == 0, rerun.stdout + rerun.stderr
    meta = json.loads((out / "sph_depth-3" / "run.json").read_text())
    assert meta["status"] == "complete" and meta["frames_done"] == frames
    assert meta.get("resumed"), "the rerun started the point afresh instead of resuming it"
    rows = untimed_rows(out / "sph_depth-3" / "frames.csv")
    assert sorted({int(r["frame"]) for r in rows}) == list(range(frames))


def test_requeued_task_resumes_with_the_same_counters(cluster, oqbench, tmp_path):
    frames = 150
    reference = tmp_path / "reference"
    subprocess.run([str(oqbench), "run", str(ROOT / "configs" / "default.toml"), "--out", str(reference),
                    "--no-progress", *TINY, "--set", f"camera.frames={frames}", "--set", "oq.sph_depth=3"],
                   check=True, capture_output=True, timeout=300)
    out = tmp_path / "sweep"
    proc = subprocess.Popen(sweep_cmd(oqbench, out, frames), env=cluster, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    wait_for(lambda: frames_done(out / "sph_depth-3") >= 10, 120, "the first point's frames")
    job = index(out)["sph_depth-3"]["slurm_job_id"]
    subprocess.run(["scontrol", "requeue", job], env=cluster, check=True, capture_output=True)
    # A requeued job waits for a begin time (about two minutes) so that it never starts within the
    # second its old credential was revoked in (slurmd would kill it: "Job credential revoked").
    # Let it start sooner, but only a few seconds after the requeue.
    requeued_at = time.monotonic()
    wait_for(lambda: f"{job}|PENDING" in squeue(cluster, "-j", job.split("_")[0]), 60, "the requeued task")
    # Only once the first instance has stopped (oqbench recorded the point as interrupted), as it
    # has long since when Slurm's begin time comes.
    wait_for(lambda: status_of(out / "sph_depth-3") == "interrupted", 120, "the first instance to stop")
    time.sleep(max(0.0, 3.0 - (time.monotonic() - requeued_at)))
    subprocess.run(["scontrol", "update", f"JobId={job}", "StartTime=now"], env=cluster, check=True,
                   capture_output=True)
    output, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, output + cluster_log(cluster, job)
    assert "sph_depth-3: pending" in output.split("sph_depth-3: running", 1)[1], output  # it ran, then was requeued
    meta = json.loads((out / "sph_depth-3" / "run.json").read_text())
    assert meta["status"] == "complete" and meta.get("resumed"), meta.get("resumed")
    ours, theirs = untimed_rows(out / "sph_depth-3" / "frames.csv"), untimed_rows(reference / "frames.csv")
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert a == b  # counters, agreements and errors of every frame, the kept and the resumed ones


def test_real_scene_sweep_over_max_depth(cluster, oqbench, real_scenes, tmp_path):
    """A Slurm sweep of Conference over render.max_depth = 0, 1 (once it ran both jobs and then
    failed gathering them: the summary read the note of the ray types not cast as a number):
    sweep.csv holds both points, with the notes of the reflection and refraction rays Conference
    cannot produce (no mirror, no glass), the same as `oqtools summarize` gives each point's folder."""
    out = tmp_path / "sweep"
    cmd = [*SWEEP, str(ROOT / "configs" / "conference.toml"), "--grid", "render.max_depth=0,1",
           "--set", "render.width=32", "--set", "render.height=24", "--set", "camera.frames=1",
           "--set", 'run.methods=["embree-packet16","truth"]', "--scenes", str(real_scenes), "--out", str(out),
           "--backend", "slurm", "--poll", "0.3", "--oqbench", str(oqbench)]
    done = subprocess.run(cmd, env=cluster, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "submitted 2 point(s) as job array" in done.stdout
    points = index(out)
    assert {n: (p["status"], p["slurm_state"]) for n, p in points.items()} == {
        "max_depth-0": ("complete", "COMPLETED"), "max_depth-1": ("complete", "COMPLETED")}
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    summary = subprocess.run([*OQTOOLS, "summarize", str(out / "max_depth-0"),
                              "--format", "csv"], capture_output=True, text=True)
    assert summary.returncode == 0, summary.stderr
    depth0 = [r for r in rows if r["point"] == "max_depth-0"]
    assert [{k: v for k, v in r.items() if k not in ("point", "render.max_depth")} for r in depth0] == \
        [{k: v for k, v in r.items() if k != "run"} for r in csv.DictReader(summary.stdout.splitlines())]
    for point in ("max_depth-0", "max_depth-1"):
        notes = {(r["method"], r["ray_type"]): r["note"] for r in rows if r["point"] == point and r["note"]}
        assert set(notes) == {(m, t) for m in ("embree-packet16", "truth") for t in ("reflection", "refraction")}
        assert notes[("truth", "reflection")].startswith("0 rays: no material with mirror weight"), notes
        assert notes[("truth", "refraction")].startswith("0 rays: no transparent material"), notes
        assert all(float(r["rays_per_frame"]) > 0 for r in rows if r["point"] == point
                   and r["ray_type"] in ("primary", "shadow") and r["bounce"] == "0")
