"""One point of a sweep: oqbench run (or resumed after its last complete frame) in a child process
whose output goes to POINT/oqbench.log, stopped cleanly on a timeout, Ctrl-C or SIGTERM. The same
code runs a point on this machine (sweep, local backend) and inside a Slurm array task (slurm).
Standard library only."""
from __future__ import annotations

import pathlib
import shlex
import signal
import subprocess
import time

from .common import ToolError
from .runs import point_is_complete, point_is_resumable, process_state, read_meta


class Terminated(Exception):
    """SIGTERM, handled like Ctrl-C: let oqbench finish its frame, record the point, stop."""


def raise_terminated(signum, frame):
    raise Terminated()


def last_line(path: pathlib.Path) -> str:
    """The last non-blank line of a log ("" when there is none)."""
    try:
        lines = [x for x in path.read_text(errors="replace").splitlines() if x.strip()]
    except OSError:
        return ""
    return lines[-1] if lines else ""


def stop_with_parent() -> None:
    """In the oqbench child, before it starts: Linux sends it SIGTERM when the sweep dies, even by
    SIGKILL, so that it stops after the frame in flight (resumable) instead of running on unseen."""
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: a killed sweep leaves its oqbench running
        pass


def stop(proc: subprocess.Popen) -> int:
    """oqbench stops cleanly on SIGINT after the frame in flight (and keeps the frames done)."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait()


def run_point(cmd: list[str], point_dir: pathlib.Path, timeout: float | None) -> tuple[str, int | None]:
    """Runs oqbench for one point; its output goes to POINT/oqbench.log. Returns (status, exit code)
    with status complete, failed, timeout or interrupted."""
    point_dir.mkdir(parents=True, exist_ok=True)
    with open(point_dir / "oqbench.log", "w") as log:
        log.write("$ " + shlex.join(cmd) + "\n")
        log.flush()
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                preexec_fn=stop_with_parent)
        try:
            rc = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            rc = stop(proc)
            return "timeout", rc
        except (KeyboardInterrupt, Terminated):
            rc = stop(proc)
            return "interrupted", rc
    if rc == 0 and point_is_complete(point_dir):
        return "complete", rc
    return "failed", rc


def wait_for_earlier_run(point_dir: pathlib.Path, patience: float = 120.0) -> None:
    """When the point's run.json says "running" and names a live oqbench on this host (the child of
    a sweep that was killed, still finishing its frame), waits for it to stop before touching the
    folder; ToolError if it is still running after `patience` seconds."""
    t0 = time.monotonic()
    while True:
        meta = read_meta(point_dir)
        if meta is None or meta.get("status") != "running":
            return
        process = meta.get("process")
        if not isinstance(process, dict) or process_state(process) != "alive":
            return
        if time.monotonic() - t0 > patience:
            raise ToolError(f"{point_dir}: still being run by oqbench pid {process.get('pid')} "
                            f"(an earlier sweep's); stop it, then run the sweep again")
        time.sleep(0.2)


def run_or_resume(oqbench: str, cmd: list[str], point_dir: pathlib.Path,
                  timeout: float | None) -> tuple[str, int | None, int]:
    """Runs a point, or resumes it after its last complete frame when an earlier run stopped after
    some (a refused resume, exit 2, runs it afresh). Returns (status, exit code, 1 if resumed)."""
    wait_for_earlier_run(point_dir)
    if not point_is_resumable(point_dir):
        return (*run_point(cmd, point_dir, timeout), 0)
    status, rc = run_point([oqbench, "run", "--resume", str(point_dir), "--no-progress"], point_dir, timeout)
    if status == "failed" and rc == 2:
        status, rc = run_point(cmd, point_dir, timeout)
    return status, rc, 1
