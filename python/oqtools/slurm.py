"""The sweep's Slurm backend: the pending points of a sweep as one job array, followed to the end.

    oqtools sweep CONFIG --grid ... --out DIR --backend slurm [--partition P] [--time T] [--gres gpu:1]
                  [--sbatch-arg ARG ...] [--no-requeue] [--poll SECONDS]

Every point that is not complete (pending, failed, cancelled, pre-empted, timed out, interrupted)
goes into one `sbatch --array`; each task runs `oqtools sweep --slurm-task` on its point (the same
console entry, from the same environment), which runs oqbench exactly as the local backend does (and resumes a point stopped after some frames with
`oqbench run --resume`). The array id and each point's job id (ARRAY_TASK) go into sweep.json.

Jobs are followed without accounting (no slurmdbd, so no sacct): `squeue -h -r -t all` and, for a
task squeue no longer lists, `scontrol show job`; a task neither knows has ended, and its run.json
says how. Ctrl-C (or SIGTERM) cancels the array with scancel and waits for its tasks to stop:
oqbench finishes the frame in flight and keeps the frames done, so the rerun resumes them. Jobs
are submitted with --requeue unless --no-requeue: a pre-empted or requeued task starts again and
resumes from its last complete frame. Python standard library only.
"""
from __future__ import annotations

import json
import os
import pathlib
import shlex
import signal
import subprocess
import sys
import time

from .common import ToolError, oqtools_command, utc_now
from .points import Terminated, last_line, raise_terminated, run_or_resume
from .runs import point_is_complete

# Job states after which a task does nothing more (squeue's long names).
TERMINAL = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "OUT_OF_MEMORY",
            "BOOT_FAIL", "DEADLINE", "GONE"}
# The sweep status of a task that ended without a complete run.
STATUS_OF = {"CANCELLED": "cancelled", "PREEMPTED": "preempted", "TIMEOUT": "timeout"}
CANCEL_WAIT_S = 120  # how long Ctrl-C waits for the cancelled tasks to stop (Slurm's KillWait is 30 s)


class SlurmError(ToolError):
    """sbatch refused the array, or a Slurm tool is missing: one line, exit status 2."""


def tool(name: str, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    try:
        done = subprocess.run([name, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    except FileNotFoundError:
        raise SlurmError(f"{name} not found: is this a Slurm submit host? (scripts/slurm_local.sh up starts a "
                         f"local cluster)") from None
    if check and done.returncode != 0:
        raise SlurmError(f"{name} {' '.join(args)}: {(done.stderr or done.stdout).strip().splitlines()[-1:]}")
    return done


def sbatch_command(args, script: pathlib.Path, n: int, log_dir: pathlib.Path) -> list[str]:
    cmd = ["sbatch", "--parsable", f"--array=0-{n - 1}", "--job-name=oqbench-sweep",
           f"--output={log_dir / '%A_%a.out'}"]
    if not args.no_requeue:
        cmd.append("--requeue")
    for option in ("partition", "time", "gres"):
        if getattr(args, option):
            cmd.append(f"--{option}={getattr(args, option)}")
    return cmd + list(args.sbatch_arg) + [str(script)]


def job_states(array_id: str, tasks: int) -> dict[int, str]:
    """The state of every task of the array: squeue first, scontrol for tasks squeue has dropped,
    GONE for a task neither knows any more (it ended long ago)."""
    states: dict[int, str] = {}
    done = tool("squeue", "-h", "-r", "-t", "all", "-j", array_id, "-o", "%i|%T", check=False)
    if done.returncode == 0:
        for line in done.stdout.split():
            job, _, state = line.partition("|")
            head, _, task = job.partition("_")
            if head == array_id and task.isdigit():
                states[int(task)] = state
    for i in range(tasks):
        if i not in states:
            shown = tool("scontrol", "show", "job", "-o", f"{array_id}_{i}", check=False)
            state = next((w.split("=", 1)[1] for w in shown.stdout.split() if w.startswith("JobState=")), None)
            states[i] = state if shown.returncode == 0 and state else "GONE"
    return states


def write_submission(out: pathlib.Path, number: int, tasks: list[dict]) -> pathlib.Path:
    """DIR/slurm/submit-K.json (the tasks: point folder and oqbench command) and submit-K.sh, the
    job script: `oqtools sweep --slurm-task` on task $SLURM_ARRAY_TASK_ID."""
    folder = out / "slurm"
    folder.mkdir(exist_ok=True)
    spec = folder / f"submit-{number}.json"
    spec.write_text(json.dumps({"tasks": tasks}, indent=2) + "\n")
    script = folder / f"submit-{number}.sh"
    task = shlex.join([*oqtools_command(), "sweep", "--slurm-task", str(spec.resolve())])
    script.write_text("#!/bin/sh\n# Written by oqtools sweep --backend slurm: one point of the sweep per array task.\n"
                      f"exec {task}\n")
    script.chmod(0o755)
    return script


def run(args, out: pathlib.Path, points: list[dict], current: list[dict], index: dict, save,
        command_of) -> tuple[list[str], bool]:
    """Submits the points that are not complete as one array and follows it to the end. Returns
    (names of the points that did not complete, interrupted)."""
    pending = []
    for p, entry in zip(points, current):
        if point_is_complete(out / p["name"]):
            entry["status"] = "complete"
        else:
            pending.append((p, entry))
    save()
    if not pending:
        print(f"{args.prog}: every point is complete; nothing to submit", flush=True)
        return [], False
    submissions = index.setdefault("slurm_submissions", [])
    tasks = [{"name": p["name"], "dir": str((out / p["name"]).resolve()), "cmd": command_of(p),
              "oqbench": args.oqbench, "timeout": args.timeout} for p, _ in pending]
    script = write_submission(out, len(submissions) + 1, tasks)
    cmd = sbatch_command(args, script, len(tasks), (out / "slurm").resolve())
    array_id = tool(*cmd).stdout.strip().split(";")[0]
    print(f"{args.prog}: submitted {len(tasks)} point(s) as job array {array_id}: {shlex.join(cmd)}", flush=True)
    submissions.append({"array_job_id": array_id, "submitted_utc": utc_now(), "sbatch": cmd,
                        "points": [p["name"] for p, _ in pending]})
    for i, (p, entry) in enumerate(pending):
        job = f"{array_id}_{i}"
        entry.update({"status": "submitted", "slurm_job_id": job})
        entry.setdefault("slurm_job_ids", []).append(job)
        entry.pop("error", None)
    save()
    interrupted = False
    try:
        states = follow(args, array_id, pending, save)
    except (KeyboardInterrupt, Terminated):
        interrupted = True
        print(f"\n{args.prog}: cancelling job array {array_id} (scancel)", file=sys.stderr, flush=True)
        tool("scancel", array_id, check=False)
        states = wait_cancelled(array_id, len(pending))
    return finish(out, pending, states, save, args.prog), interrupted


def follow(args, array_id: str, pending: list[tuple[dict, dict]], save) -> dict[int, str]:
    """Polls the array until every task has ended, printing each change of state."""
    seen: dict[int, str] = {}
    while True:
        states = job_states(array_id, len(pending))
        for i, state in sorted(states.items()):
            if seen.get(i) != state:
                p, entry = pending[i]
                print(f"[{array_id}_{i}] {p['name']}: {state.lower()}", flush=True)
                entry["slurm_state"] = state
                if state == "RUNNING":
                    entry["status"] = "running"
        if states != seen:
            save()
        seen = states
        if all(s in TERMINAL for s in states.values()):
            return states
        time.sleep(args.poll)


def wait_cancelled(array_id: str, tasks: int) -> dict[int, str]:
    deadline = time.monotonic() + CANCEL_WAIT_S
    while True:
        states = job_states(array_id, tasks)
        if all(s in TERMINAL for s in states.values()) or time.monotonic() > deadline:
            return states
        time.sleep(1)


def finish(out: pathlib.Path, pending: list[tuple[dict, dict]], states: dict[int, str], save,
           prog: str = "oqtools sweep") -> list[str]:
    """Each point's status from its run.json (complete or not) and its task's last state."""
    failed = []
    for i, (p, entry) in enumerate(pending):
        state = states.get(i, "GONE")
        entry["slurm_state"] = state
        point_dir = out / p["name"]
        if point_is_complete(point_dir):
            entry["status"] = "complete"
            entry.pop("error", None)
            continue
        entry["status"] = STATUS_OF.get(state, "failed" if state in TERMINAL else "interrupted")
        entry["error"] = last_line(point_dir / "oqbench.log") or f"Slurm job state {state}"
        failed.append(p["name"])
        print(f"{prog}: {p['name']}: {entry['status']} (job {entry['slurm_job_id']}, {state}): {entry['error']}",
              file=sys.stderr, flush=True)
    save()
    return failed


def run_task(spec_path: str, prog: str = "oqtools sweep") -> int:
    """The body of one array task: the point of $SLURM_ARRAY_TASK_ID, run or resumed as locally.
    Exit status 0 when the point is complete, 1 when it failed, 130 when it was stopped (scancel,
    pre-emption), so that Slurm's state says what happened."""
    task = int(os.environ.get("SLURM_ARRAY_TASK_ID", "-1"))
    tasks = json.loads(pathlib.Path(spec_path).read_text())["tasks"]
    if not 0 <= task < len(tasks):
        print(f"{prog} --slurm-task: SLURM_ARRAY_TASK_ID {task} is not a task of {spec_path}", file=sys.stderr)
        return 2
    t = tasks[task]
    signal.signal(signal.SIGTERM, raise_terminated)  # scancel, pre-emption: stop after the frame
    point_dir = pathlib.Path(t["dir"])
    print(f"{prog} --slurm-task: {t['name']} on {os.uname().nodename}, job {os.environ.get('SLURM_JOB_ID')}"
          f" (restart {os.environ.get('SLURM_RESTART_COUNT', '0')})", flush=True)
    status, rc, resumed = run_or_resume(t["oqbench"], t["cmd"], point_dir, t.get("timeout"))
    print(f"{prog} --slurm-task: {t['name']}: {status} (oqbench exit {rc}{', resumed' if resumed else ''})",
          flush=True)
    return {"complete": 0, "interrupted": 130}.get(status, 1)
