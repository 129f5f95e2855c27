#!/usr/bin/env python3
"""Runs oqbench over a parameter grid, one run folder per grid point, resumably.

    sweep.py CONFIG --grid oq.max_leaf_triangles=4,8,16,32,64 --grid oq.sph_depth=3,4,5,6 \\
             --grid oq.split=relative_area,first_sph --out DIR [--set k=v ...] [--oqbench PATH] [--dry-run]
    sweep.py configs/sibenik.toml --preset thesis-figures --out results/sweeps/sibenik-fig6
    sweep.py configs/sibenik.toml --preset tradeoff --out results/sweeps/sibenik-tradeoff

Writes DIR/<point>/ (oqbench's frames.csv and run.json, plus oqbench.log), DIR/sweep.json (the
index: settings and every point's status) and, at the end, DIR/sweep.csv: one row per point x
method x ray type x bounce with the grid values and the summarize.py figures (bounce among them;
a point run before the bounce column gives bounce 0) as columns. Rerunning the
same command skips points whose run.json says "complete", resumes those an earlier run stopped
after some frames (`oqbench run --resume`: killed, interrupted, timed out, failed) and runs the rest. Python standard library only.
"""
from __future__ import annotations

import argparse
import csv
import datetime
import itertools
import json
import os
import pathlib
import re
import shlex
import signal
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.modules.setdefault("sweep", sys.modules[__name__])  # slurm_backend's `import sweep` is this module
import slurm_backend  # noqa: E402 -- sibling modules, found through the line above
import summarize  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]

# Ready-made grids. thesis-figures: Altman 2014, Figures 6.2 (primary) and 6.4 (shadow rays):
# frame time against the maximum triangles per BVH leaf (the thesis swept 4..64; its best values
# were 20 for Sibenik and 44 for FairyForest), one curve per SPH depth (3..6), one panel per split
# criterion. Only the OQ method is run; plot with `plot.py sweep DIR`.
# tradeoff: the speed/accuracy trade (scripts/tradeoff.py draws it). Not a grid but a list of
# points: the exact default, each approximate setting alone over its values, and a few
# combinations. Runs the OQ method and the Embree 16-wide tracer (whose own approximation is
# [reference] embree_robust = false) on primary and shadow rays and the frame, validated by truth;
# the [render] and [shading] approximations are measured against the run's exact deep reference
# (max_depth and min_throughput only matter with reflection or refraction rays in run.ray_types).
TRADEOFF_POINTS = (
    [{}]
    + [{"oq.visibility_threshold": v} for v in ("1", "4", "16", "64")]
    + [{"oq.query_stride": v} for v in ("2", "3", "4")]
    + [{"oq.invisible_requery_interval": v} for v in ("2", "4", "8")]
    + [{"oq.robust_numerics": "false"}]
    + [{"oq.frame_depth": v} for v in ('"depth24"', '"depth16"')]
    + [{"reference.embree_robust": "false"}]
    + [{"render.ray_offset_scale": v} for v in ("0", "0.1", "10", "100")]
    + [{"render.resolution_scale": "0.5"}, {"render.resolution_scale": "0.5", "render.reconstruction": '"nearest"'},
       {"render.resolution_scale": "0.7071"}]
    + [{"render.max_depth": v} for v in ("1", "2")]
    + [{"shading.min_throughput": v} for v in ("0.01", "0.1")]
    + [{"shading.refraction": '"front_only"'}]
    + [{"oq.query_stride": "2", "oq.invisible_requery_interval": "4"},
       {"oq.visibility_threshold": "4", "oq.robust_numerics": "false"},
       {"oq.query_stride": "2", "oq.invisible_requery_interval": "4", "oq.robust_numerics": "false"}]
)
PRESETS = {
    "tradeoff": {
        "points": TRADEOFF_POINTS,
        "set": ['run.methods=["oq","embree-packet16"]', 'run.ray_types=["primary","shadow","frame"]',
                'run.images=true', 'run.image_frames=[-1]'],
    },
    "thesis-figures": {
        "grid": [("oq.max_leaf_triangles", ["4", "8", "12", "16", "20", "24", "32", "44", "64"]),
                 ("oq.sph_depth", ["3", "4", "5", "6"]),
                 ("oq.split", ["first_sph", "relative_area"])],
        "set": ['run.methods=["oq"]', 'run.ray_types=["primary","shadow"]'],
    },
}


class SweepError(Exception):
    """Bad arguments or an unusable output folder: one line, exit status 2."""


def split_values(text: str) -> list[str]:
    """Splits "4,8,16" on commas outside brackets and quotes, so that a value may be a TOML array
    such as ["oq","truth"]."""
    values, depth, quote, start = [], 0, None, 0
    for i, ch in enumerate(text):
        if quote:
            quote = None if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        elif ch == "," and depth == 0:
            values.append(text[start:i].strip())
            start = i + 1
    values.append(text[start:].strip())
    return values


def parse_assignment(text: str, option: str) -> tuple[str, str]:
    key, eq, value = text.partition("=")
    key = key.strip()
    if not eq or not key or "." not in key or any(not part for part in key.split(".")):
        raise SweepError(f"{option} {text!r}: expected section.key=value (e.g. oq.sph_depth=4)")
    return key, value


def parse_grid(specs: list[str]) -> list[tuple[str, list[str]]]:
    grid, seen = [], set()
    for spec in specs:
        key, values_text = parse_assignment(spec, "--grid")
        values = split_values(values_text)
        if any(v == "" for v in values):
            raise SweepError(f"--grid {spec!r}: empty value")
        if len(set(values)) != len(values):
            raise SweepError(f"--grid {spec!r}: a value is listed twice")
        if key in seen:
            raise SweepError(f"--grid {key}: given twice")
        seen.add(key)
        grid.append((key, values))
    return grid


def short_names(keys: list[str]) -> dict[str, str]:
    """The last part of each key (oq.sph_depth -> sph_depth), or the whole key where two keys end
    alike (oq.seed and camera.seed)."""
    last = [k.split(".")[-1] for k in keys]
    return {k: (s if last.count(s) == 1 else k.replace(".", "-")) for k, s in zip(keys, last)}


def safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", text).strip("_") or "_"


def expand(grid: list[tuple[str, list[str]]]) -> list[dict]:
    """Every grid point, the first grid varying slowest: {"name", "values": {key: value}}. Names
    read like max_leaf_triangles-16__sph_depth-4__split-relative_area."""
    keys = [k for k, _ in grid]
    names = short_names(keys)
    points, seen = [], {}
    for combo in itertools.product(*(values for _, values in grid)):
        values = dict(zip(keys, combo))
        name = "__".join(f"{names[k]}-{safe(v)}" for k, v in values.items())
        if name in seen:
            raise SweepError(f"grid points {seen[name]} and {values} get the same folder name {name!r}")
        seen[name] = values
        points.append({"name": name, "values": values})
    return points


def expand_points(points: list[dict]) -> tuple[list[tuple[str, list[str]]], list[dict]]:
    """A preset's list of points (each {key: value}, {} = every key at its default): the keys as a
    grid (every key any point sets, with the values it takes; for sweep.csv's columns) and the
    points, named like the grid's, "exact" for the point of defaults only."""
    keys: list[str] = []
    for values in points:
        keys += [k for k in values if k not in keys]
    names = short_names(keys)
    out, seen = [], {}
    for values in points:
        name = "__".join(f"{names[k]}-{safe(v)}" for k, v in values.items()) or "exact"
        if name in seen:
            raise SweepError(f"points {seen[name]} and {values} get the same folder name {name!r}")
        seen[name] = values
        out.append({"name": name, "values": dict(values)})
    grid = [(k, sorted({p[k] for p in points if k in p})) for k in keys]
    return grid, out


def command(oqbench: str, config: str, out_dir: pathlib.Path, sets: list[str], values: dict) -> list[str]:
    cmd = [oqbench, "run", config, "--out", str(out_dir), "--no-progress"]
    for s in sets:
        cmd += ["--set", s]
    for k, v in values.items():
        cmd += ["--set", f"{k}={v}"]
    return cmd


def point_is_complete(point_dir: pathlib.Path) -> bool:
    """True when oqbench finished this point: run.json says status "complete" and frames.csv is
    there. Interrupted, failed, half-written or missing runs are run again."""
    try:
        meta = json.loads((point_dir / "run.json").read_text())
    except (OSError, ValueError):
        return False
    return isinstance(meta, dict) and meta.get("status") == "complete" and (point_dir / "frames.csv").is_file()


def point_is_resumable(point_dir: pathlib.Path) -> bool:
    """True when an earlier run of this point stopped after some frames (killed, interrupted, timed
    out, failed) and left what `oqbench run --resume` needs: run.json with frames done and an
    invocation, and frames.csv."""
    try:
        meta = json.loads((point_dir / "run.json").read_text())
    except (OSError, ValueError):
        return False
    return (isinstance(meta, dict) and meta.get("status") in ("running", "interrupted", "failed")
            and (meta.get("frames_done") or 0) > 0 and "invocation" in meta and (point_dir / "frames.csv").is_file())


def utc_now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def write_json(path: pathlib.Path, doc: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(doc, indent=2) + "\n")
    os.replace(tmp, path)  # a sweep killed mid-write keeps the previous index


def last_line(path: pathlib.Path) -> str:
    try:
        lines = [x for x in path.read_text(errors="replace").splitlines() if x.strip()]
    except OSError:
        return ""
    return lines[-1] if lines else ""


def write_sweep_csv(out: pathlib.Path, grid: list[tuple[str, list[str]]], points: list[dict],
                    skip_frames: int) -> tuple[int, list[str]]:
    """DIR/sweep.csv from every complete point; returns (rows written, names of points left out)."""
    keys = [k for k, _ in grid]
    fields, rows, left_out = ["point"] + keys, [], []
    for p in points:
        point_dir = out / p["name"]
        if not point_is_complete(point_dir):
            left_out.append(p["name"])
            continue
        run = summarize.load_run(point_dir)
        for f in summarize.summary_fields(run):
            if f not in fields:
                fields.append(f)
        for rec in summarize.summarize_run(run, skip_frames):
            rows.append({"point": p["name"], **p["values"], **rec})
    tmp = out / "sweep.csv.tmp"
    with open(tmp, "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(fields)
        for r in rows:
            writer.writerow([summarize.csv_cell(r.get(k)) for k in fields])
    os.replace(tmp, out / "sweep.csv")
    return len(rows), left_out


def default_oqbench() -> str:
    return os.environ.get("OQBENCH_BIN") or str(ROOT / "build" / "release" / "oqbench")


class Terminated(Exception):
    """SIGTERM, handled like Ctrl-C: let oqbench finish its frame, record the point, stop."""


def raise_terminated(signum, frame):
    raise Terminated()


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


def stop_with_parent() -> None:
    """In the oqbench child, before it starts: Linux sends it SIGTERM when sweep.py dies, even by
    SIGKILL, so that it stops after the frame in flight (resumable) instead of running on unseen."""
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: a killed sweep leaves its oqbench running
        pass


def wait_for_earlier_run(point_dir: pathlib.Path, patience: float = 120.0) -> None:
    """When the point's run.json says "running" and names a live oqbench on this host (the child of
    a sweep that was killed, still finishing its frame), waits for it to stop before touching the
    folder; SweepError if it is still running after `patience` seconds."""
    t0 = time.monotonic()
    while True:
        try:
            meta = json.loads((point_dir / "run.json").read_text())
        except (OSError, ValueError):
            return
        if not isinstance(meta, dict) or meta.get("status") != "running":
            return
        process = meta.get("process")
        if not isinstance(process, dict) or summarize.process_state(process) != "alive":
            return
        if time.monotonic() - t0 > patience:
            raise SweepError(f"{point_dir}: still being run by oqbench pid {process.get('pid')} "
                             f"(an earlier sweep's); stop it, then run the sweep again")
        time.sleep(0.2)


def stop(proc: subprocess.Popen) -> int:
    """oqbench stops cleanly on SIGINT after the frame in flight (and keeps the frames done)."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait()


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


def run_local(args, out: pathlib.Path, points: list[dict], current: list[dict], save, oqbench: str, config: str,
              sets: list[str], extra: list[str]) -> tuple[list[str], bool]:
    """The points one after another on this machine; returns (names of failed points, interrupted)."""
    failed, interrupted = [], False
    try:
        save()
        for i, (p, entry) in enumerate(zip(points, current), 1):
            point_dir = out / p["name"]
            label = f"[{i}/{len(points)}] {p['name']}"
            if point_is_complete(point_dir):
                entry["status"] = "complete"
                print(f"{label}: complete, skipped", flush=True)
                continue
            cmd = command(oqbench, config, point_dir, sets, p["values"]) + extra
            resume = point_is_resumable(point_dir)
            print(f"{label}: {'resuming' if resume else 'running'} ...", end="", flush=True)
            t0 = time.monotonic()
            entry.update({"status": "running", "started_utc": utc_now()})
            save()
            status, rc, resumed = run_or_resume(oqbench, cmd, point_dir, args.timeout)
            entry["resumed"] = entry.get("resumed", 0) + resumed
            entry.update({"status": status, "exit_code": rc, "seconds": round(time.monotonic() - t0, 3)})
            entry.pop("error", None)
            if status != "complete":
                entry["error"] = last_line(point_dir / "oqbench.log")
            save()
            print(f" {status} in {entry['seconds']:.1f} s", flush=True)
            if status == "interrupted":
                interrupted = True
                break
            if status != "complete":
                failed.append(p["name"])
                print(f"sweep.py: {p['name']}: {status} (exit {rc}): {entry['error']} "
                      f"(see {point_dir / 'oqbench.log'})", file=sys.stderr, flush=True)
    except (KeyboardInterrupt, Terminated):  # between two points: nothing is running
        interrupted = True
        for entry in current:
            if entry["status"] == "running":
                entry["status"] = "interrupted"
        save()
    return failed, interrupted


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description="Run oqbench over a parameter grid (one run folder per point, resumable) and "
                    "collect DIR/sweep.csv.",
        epilog="Example (thesis Figures 6.2/6.4): sweep.py configs/sibenik.toml --preset thesis-figures "
               "--out results/sweeps/sibenik-fig6; then plot.py sweep results/sweeps/sibenik-fig6")
    parser.add_argument("config", metavar="CONFIG", help="oqbench TOML config (see configs/)")
    parser.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...",
                        help="a swept config key and its values (repeatable; the first varies slowest)")
    parser.add_argument("--preset", choices=sorted(PRESETS), help="a ready-made grid (see the top of sweep.py)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a config override applied to every point (repeatable)")
    parser.add_argument("--out", required=True, metavar="DIR", help="sweep folder")
    parser.add_argument("--oqbench", default=default_oqbench(), metavar="PATH",
                        help="oqbench executable (default: $OQBENCH_BIN, else build/release/oqbench)")
    parser.add_argument("--scenes", metavar="DIR", help="passed to oqbench --scenes")
    parser.add_argument("--skip-frames", type=int, default=0, metavar="K",
                        help="warm-up frames left out of sweep.csv's figures (as in summarize.py)")
    parser.add_argument("--timeout", type=float, metavar="SECONDS", help="stop a point that runs longer")
    parser.add_argument("--dry-run", action="store_true", help="print the points and commands, run nothing")
    slurm = parser.add_argument_group("Slurm (--backend slurm; see docs/scripts.md, \"Sweeps on a Slurm cluster\")")
    parser.add_argument("--backend", choices=["local", "slurm"], default="local",
                        help="local: the points one after another here; slurm: one job array (default local)")
    slurm.add_argument("--partition", metavar="NAME", help="sbatch --partition")
    slurm.add_argument("--time", metavar="LIMIT", help="sbatch --time, per point (e.g. 2:00:00)")
    slurm.add_argument("--gres", metavar="SPEC", help="sbatch --gres (e.g. gpu:1: one GPU per point)")
    slurm.add_argument("--sbatch-arg", action="append", default=[], metavar="ARG",
                       help="another sbatch option, e.g. --sbatch-arg=--exclusive (repeatable)")
    slurm.add_argument("--no-requeue", action="store_true",
                       help="submit without --requeue (by default a pre-empted task is requeued and resumes)")
    slurm.add_argument("--poll", type=float, default=5.0, metavar="SECONDS", help="how often squeue is asked (default 5)")
    if argv is None:
        argv = sys.argv[1:]
    # Ctrl-C must reach the sweep even when it was started with SIGINT ignored (a shell's
    # background job, nohup, a CI runner): Python only installs its handler when it is not.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    if argv[:1] == ["--slurm-task"] and len(argv) == 2:  # inside a job of the array (slurm_backend)
        return slurm_backend.run_task(argv[1])
    args = parser.parse_args(argv)
    try:
        return sweep(args)
    except (SweepError, summarize.InputError, slurm_backend.SlurmError) as e:
        print(f"sweep.py: error: {e}", file=sys.stderr)
        return 2


def sweep(args) -> int:
    preset = PRESETS.get(args.preset) or {"grid": [], "set": []}
    if "points" in preset:
        if args.grid:
            raise SweepError(f"--preset {args.preset} lists its own points; --grid cannot be added to it")
        grid, points = expand_points(preset["points"])
    else:
        grid = parse_grid([f"{k}={','.join(v)}" for k, v in preset["grid"]] + args.grid)
        points = expand(grid)
    if not grid:
        raise SweepError("nothing to sweep: give --grid KEY=V1,V2,... (or --preset)")
    if args.skip_frames < 0:
        raise SweepError("--skip-frames must be >= 0")
    user_sets = [parse_assignment(s, "--set") for s in args.set]
    grid_keys = {k for k, _ in grid}
    for k, _ in user_sets:
        if k in grid_keys:
            raise SweepError(f"--set {k}: the key is also swept by --grid")
    # Preset overrides first, so that the user's --set of the same key wins.
    user_keys = {k for k, _ in user_sets}
    sets = [s for s in preset["set"] if parse_assignment(s, "--set")[0] not in user_keys] + args.set
    config = str(pathlib.Path(args.config).resolve())
    if not pathlib.Path(config).is_file():
        raise SweepError(f"{args.config}: no such config file")
    oqbench = args.oqbench
    extra = ["--scenes", str(pathlib.Path(args.scenes).resolve())] if args.scenes else []
    out = pathlib.Path(args.out)

    if args.backend == "local" and (args.partition or args.time or args.gres or args.sbatch_arg or args.no_requeue):
        raise SweepError("--partition, --time, --gres, --sbatch-arg and --no-requeue need --backend slurm")
    if not args.poll > 0:
        raise SweepError("--poll must be > 0")
    if args.dry_run:
        if args.backend == "slurm":
            n = sum(not point_is_complete(out / p["name"]) for p in points)
            print("would submit: " + shlex.join(slurm_backend.sbatch_command(args, out / "slurm" / "submit-K.sh",
                                                                             max(n, 1), out / "slurm")))
        print(f"{len(points)} points, into {out}/<point>/")
        for i, p in enumerate(points, 1):
            status = "complete, would skip" if point_is_complete(out / p["name"]) else "would run"
            print(f"[{i}/{len(points)}] {p['name']} ({status})")
            print("    " + shlex.join(command(oqbench, config, out / p["name"], sets, p["values"]) + extra))
        return 0

    if not (os.path.isfile(oqbench) and os.access(oqbench, os.X_OK)):
        raise SweepError(f"{oqbench}: oqbench not found or not executable (build it, or give --oqbench PATH)")
    settings = {"config": config, "set": sets, "scenes": args.scenes and str(pathlib.Path(args.scenes).resolve())}
    index_path = out / "sweep.json"
    index = {}
    if index_path.exists():
        try:
            index = json.loads(index_path.read_text())
        except ValueError as e:
            raise SweepError(f"{index_path}: not valid JSON ({e}); move it away to start afresh") from None
        before = {k: index.get(k) for k in settings}
        if before != settings:
            changed = ", ".join(k for k in settings if before[k] != settings[k])
            raise SweepError(f"{index_path}: this folder was swept with other settings ({changed}); "
                             f"resume with the same CONFIG and --set, or use another --out")
    elif out.exists() and any(out.iterdir()):
        raise SweepError(f"{out}: exists and is not a sweep folder (no sweep.json); use an empty or new --out")
    out.mkdir(parents=True, exist_ok=True)

    # sweep.csv covers this grid only; points of earlier invocations with another grid stay on
    # disk and are listed under "other_points", so that the index never forgets a run folder.
    earlier = {p["name"]: p for p in index.get("points", []) + index.get("other_points", [])}
    current = [earlier.get(p["name"]) or {"name": p["name"], "values": p["values"], "status": "pending"}
               for p in points]
    for p, entry in zip(points, current):
        if entry["values"] != p["values"]:
            raise SweepError(f"{out / p['name']}: holds the point {entry['values']}, not {p['values']}; "
                             f"use another --out")
    names = {p["name"] for p in points}
    index.update(settings)
    index.update({"oqbench": oqbench, "backend": args.backend, "grid": [{"key": k, "values": v} for k, v in grid],
                  "points": current, "other_points": [p for n, p in earlier.items() if n not in names],
                  "created_utc": index.get("created_utc", utc_now())})

    def save():
        index["updated_utc"] = utc_now()
        write_json(index_path, index)

    previous = signal.signal(signal.SIGTERM, raise_terminated)
    try:
        if args.backend == "slurm":
            failed, interrupted = slurm_backend.run(args, out, points, current, index, save,
                                                   lambda p: command(oqbench, config, out / p["name"], sets, p["values"]) + extra)
        else:
            failed, interrupted = run_local(args, out, points, current, save, oqbench, config, sets, extra)
    finally:
        signal.signal(signal.SIGTERM, previous)
    if interrupted:
        print("sweep.py: interrupted; rerun the same command to resume", file=sys.stderr, flush=True)

    n_rows, left_out = write_sweep_csv(out, grid, points, args.skip_frames)
    print(f"wrote {out / 'sweep.csv'}: {n_rows} rows from {len(points) - len(left_out)} complete points"
          + (f"; {len(left_out)} incomplete left out" if left_out else ""))
    if interrupted:
        return 130
    if failed:
        print(f"sweep.py: {len(failed)} point(s) failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
