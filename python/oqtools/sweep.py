"""Runs oqbench over a parameter grid, one run folder per grid point, resumably.

    oqtools sweep CONFIG --grid oq.max_leaf_triangles=4,8,16,32,64 --grid oq.sph_depth=3,4,5,6 \\
                  --grid oq.split=relative_area,first_sph --out DIR [--set k=v ...] [--oqbench PATH] [--dry-run]
    oqtools sweep configs/sibenik.toml --preset thesis-figures --out results/sweeps/sibenik-fig6
    oqtools sweep configs/sibenik.toml --preset tradeoff --out results/sweeps/sibenik-tradeoff

Writes DIR/<point>/ (oqbench's frames.csv and run.json, plus oqbench.log), DIR/sweep.json (the
index: settings and every point's status) and, at the end, DIR/sweep.csv: one row per point x
method x ray type x bounce with the grid values and the summary figures (runs.summarize_run;
bounce among them; a point run before the bounce column gives bounce 0) as columns. Rerunning the
same command skips points whose run.json says "complete", resumes those an earlier run stopped
after some frames (`oqbench run --resume`: killed, interrupted, timed out, failed) and runs the
rest, on this machine (points) or as a Slurm job array (slurm). Standard library only.
"""
from __future__ import annotations

import argparse
import csv
import itertools
import json
import pathlib
import shlex
import signal
import sys
import time

from . import slurm
from .common import ToolError, atomic_write, check_oqbench, csv_cell, default_oqbench, run_command, safe_name, utc_now
from .points import Terminated, last_line, raise_terminated, run_or_resume
from .runs import load_run, point_is_complete, point_is_resumable, summarize_run, summary_fields

# Ready-made grids. thesis-figures: Altman 2014, Figures 6.2 (primary) and 6.4 (shadow rays):
# frame time against the maximum triangles per BVH leaf (the thesis swept 4..64; its best values
# were 20 for Sibenik and 44 for FairyForest), one curve per SPH depth (3..6), one panel per split
# criterion. Only the OQ method is run; plot with `oqtools plot sweep DIR`.
# tradeoff: the speed/accuracy trade (`oqtools tradeoff` draws it). Not a grid but a list of
# points: the exact default, each approximate setting alone over its values, and a few
# combinations. Runs the OQ method and the Embree 16-wide tracer (whose own approximation is
# [reference] embree_robust = false) on primary, shadow, AO and diffuse rays (4 samples each, against
# a 64-sample reference) and the frame, validated by truth;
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
    # Aila and Laine's AO and diffuse rays: the sample count (the preset's 4 a pixel) and the
    # per-pixel rotation, against a 64-sample reference (run.reference_samples)
    + [{"render.ao_samples": v, "render.diffuse_samples": v} for v in ("1", "16")]
    + [{"render.sample_rotation": "false"}]
    + [{"oq.query_stride": "2", "oq.invisible_requery_interval": "4"},
       {"oq.visibility_threshold": "4", "oq.robust_numerics": "false"},
       {"oq.query_stride": "2", "oq.invisible_requery_interval": "4", "oq.robust_numerics": "false"}]
)
PRESETS = {
    "tradeoff": {
        "points": TRADEOFF_POINTS,
        "set": ['run.methods=["oq","embree-packet16"]', 'run.ray_types=["primary","shadow","ao","diffuse"]',
                "render.ao_samples=4", "render.diffuse_samples=4", "run.reference_samples=64", "run.frame_path=true",
                'run.images=true', 'run.image_frames=[-1]'],
    },
    "thesis-figures": {
        "grid": [("oq.max_leaf_triangles", ["4", "8", "12", "16", "20", "24", "32", "44", "64"]),
                 ("oq.sph_depth", ["3", "4", "5", "6"]),
                 ("oq.split", ["first_sph", "relative_area"])],
        "set": ['run.methods=["oq"]', 'run.ray_types=["primary","shadow"]'],
    },
}


class SweepError(ToolError):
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


def name_points(values_list: list[dict], keys: list[str], what: str) -> list[dict]:
    """{"name", "values"} of each point: names read like max_leaf_triangles-16__sph_depth-4
    ("exact" for the point of defaults only); SweepError where two points get the same name."""
    names = short_names(keys)
    points, seen = [], {}
    for values in values_list:
        name = "__".join(f"{names[k]}-{safe_name(v)}" for k, v in values.items()) or "exact"
        if name in seen:
            raise SweepError(f"{what} {seen[name]} and {values} get the same folder name {name!r}")
        seen[name] = values
        points.append({"name": name, "values": dict(values)})
    return points


def expand(grid: list[tuple[str, list[str]]]) -> list[dict]:
    """Every grid point, the first grid varying slowest: {"name", "values": {key: value}}."""
    keys = [k for k, _ in grid]
    combos = [dict(zip(keys, combo)) for combo in itertools.product(*(values for _, values in grid))]
    return name_points(combos, keys, "grid points")


def expand_points(points: list[dict]) -> tuple[list[tuple[str, list[str]]], list[dict]]:
    """A preset's list of points (each {key: value}, {} = every key at its default): the keys as a
    grid (every key any point sets, with the values it takes; for sweep.csv's columns) and the
    points, named like the grid's, "exact" for the point of defaults only."""
    keys: list[str] = []
    for values in points:
        keys += [k for k in values if k not in keys]
    grid = [(k, sorted({p[k] for p in points if k in p})) for k in keys]
    return grid, name_points(points, keys, "points")


def command(oqbench: str, config: str, out_dir: pathlib.Path, sets: list[str], values: dict) -> list[str]:
    cmd = [oqbench, "run", config, "--out", str(out_dir), "--no-progress"]
    for s in sets:
        cmd += ["--set", s]
    for k, v in values.items():
        cmd += ["--set", f"{k}={v}"]
    return cmd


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
        run = load_run(point_dir)
        for f in summary_fields(run):
            if f not in fields:
                fields.append(f)
        for rec in summarize_run(run, skip_frames):
            rows.append({"point": p["name"], **p["values"], **rec})
    with atomic_write(out / "sweep.csv", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(fields)
        for r in rows:
            writer.writerow([csv_cell(r.get(k)) for k in fields])
    return len(rows), left_out


def write_json(path: pathlib.Path, doc: dict) -> None:
    with atomic_write(path) as f:  # a sweep killed mid-write keeps the previous index
        f.write(json.dumps(doc, indent=2) + "\n")


# ---------------------------------------------------------------------------------------------
# The local backend


def run_local_point(args, point_dir: pathlib.Path, entry: dict, cmd: list[str], label: str, save) -> str:
    """Runs or resumes one point that is not complete and records it in its index entry; returns
    its status."""
    resume = point_is_resumable(point_dir)
    print(f"{label}: {'resuming' if resume else 'running'} ...", end="", flush=True)
    t0 = time.monotonic()
    entry.update({"status": "running", "started_utc": utc_now()})
    save()
    status, rc, resumed = run_or_resume(args.oqbench, cmd, point_dir, args.timeout)
    entry["resumed"] = entry.get("resumed", 0) + resumed
    entry.update({"status": status, "exit_code": rc, "seconds": round(time.monotonic() - t0, 3)})
    entry.pop("error", None)
    if status != "complete":
        entry["error"] = last_line(point_dir / "oqbench.log")
    save()
    print(f" {status} in {entry['seconds']:.1f} s", flush=True)
    if status not in ("complete", "interrupted"):
        print(f"{args.prog}: {point_dir.name}: {status} (exit {rc}): {entry['error']} "
              f"(see {point_dir / 'oqbench.log'})", file=sys.stderr, flush=True)
    return status


def run_local(args, out: pathlib.Path, points: list[dict], current: list[dict], save,
              command_of) -> tuple[list[str], bool]:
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
            status = run_local_point(args, point_dir, entry, command_of(p), label, save)
            if status == "interrupted":
                interrupted = True
                break
            if status != "complete":
                failed.append(p["name"])
    except (KeyboardInterrupt, Terminated):  # between two points: nothing is running
        interrupted = True
        for entry in current:
            if entry["status"] == "running":
                entry["status"] = "interrupted"
        save()
    return failed, interrupted


# ---------------------------------------------------------------------------------------------
# The command


def parser_for(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog,
        description="Run oqbench over a parameter grid (one run folder per point, resumable) and "
                    "collect DIR/sweep.csv.",
        epilog=f"Example (thesis Figures 6.2/6.4): {prog} configs/sibenik.toml --preset thesis-figures "
               "--out results/sweeps/sibenik-fig6; then oqtools plot sweep results/sweeps/sibenik-fig6")
    parser.add_argument("config", metavar="CONFIG", help="oqbench TOML config (see configs/)")
    parser.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...",
                        help="a swept config key and its values (repeatable; the first varies slowest)")
    parser.add_argument("--preset", choices=sorted(PRESETS),
                        help="a ready-made grid (thesis-figures, tradeoff: see docs/oqtools.md)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a config override applied to every point (repeatable)")
    parser.add_argument("--out", required=True, metavar="DIR", help="sweep folder")
    parser.add_argument("--oqbench", default=default_oqbench(), metavar="PATH",
                        help="oqbench executable (default: $OQBENCH_BIN, else build/release/oqbench)")
    parser.add_argument("--scenes", metavar="DIR", help="passed to oqbench --scenes")
    parser.add_argument("--skip-frames", type=int, default=0, metavar="K",
                        help="warm-up frames left out of sweep.csv's figures (as in oqtools summarize)")
    parser.add_argument("--timeout", type=float, metavar="SECONDS", help="stop a point that runs longer")
    parser.add_argument("--dry-run", action="store_true", help="print the points and commands, run nothing")
    group = parser.add_argument_group("Slurm (--backend slurm; see docs/oqtools.md, \"Sweeps on a Slurm cluster\")")
    parser.add_argument("--backend", choices=["local", "slurm"], default="local",
                        help="local: the points one after another here; slurm: one job array (default local)")
    group.add_argument("--partition", metavar="NAME", help="sbatch --partition")
    group.add_argument("--time", metavar="LIMIT", help="sbatch --time, per point (e.g. 2:00:00)")
    group.add_argument("--gres", metavar="SPEC", help="sbatch --gres (e.g. gpu:1: one GPU per point)")
    group.add_argument("--sbatch-arg", action="append", default=[], metavar="ARG",
                       help="another sbatch option, e.g. --sbatch-arg=--exclusive (repeatable)")
    group.add_argument("--no-requeue", action="store_true",
                       help="submit without --requeue (by default a pre-empted task is requeued and resumes)")
    group.add_argument("--poll", type=float, default=5.0, metavar="SECONDS", help="how often squeue is asked (default 5)")
    return parser


def main(argv: list[str] | None = None, prog: str = "oqtools sweep") -> int:
    if argv is None:
        argv = sys.argv[1:]
    # Ctrl-C must reach the sweep even when it was started with SIGINT ignored (a shell's
    # background job, nohup, a CI runner): Python only installs its handler when it is not.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    if argv[:1] == ["--slurm-task"] and len(argv) == 2:  # inside a job of the array (the job script)
        return run_command(prog, lambda: slurm.run_task(argv[1], prog))
    args = parser_for(prog).parse_args(argv)
    args.prog = prog
    return run_command(prog, lambda: sweep(args))


def plan(args) -> tuple[list[tuple[str, list[str]]], list[dict], list[str]]:
    """The grid (for sweep.csv's columns), its points and the fixed --set overrides of every point
    (the preset's first, so that the user's --set of the same key wins)."""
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
    user_keys = {k for k, _ in user_sets}
    sets = [s for s in preset["set"] if parse_assignment(s, "--set")[0] not in user_keys] + args.set
    return grid, points, sets


def dry_run(args, out: pathlib.Path, points: list[dict], command_of) -> int:
    """Prints the points, whether each is complete, and the commands; runs nothing."""
    if args.backend == "slurm":
        n = sum(not point_is_complete(out / p["name"]) for p in points)
        print("would submit: " + shlex.join(slurm.sbatch_command(args, out / "slurm" / "submit-K.sh",
                                                                 max(n, 1), out / "slurm")))
    print(f"{len(points)} points, into {out}/<point>/")
    for i, p in enumerate(points, 1):
        status = "complete, would skip" if point_is_complete(out / p["name"]) else "would run"
        print(f"[{i}/{len(points)}] {p['name']} ({status})")
        print("    " + shlex.join(command_of(p)))
    return 0


def open_index(out: pathlib.Path, settings: dict) -> dict:
    """DIR/sweep.json of an earlier invocation ({} for a new folder); SweepError where the folder
    was swept with other settings or is not a sweep folder."""
    index_path = out / "sweep.json"
    if not index_path.exists():
        if out.exists() and any(out.iterdir()):
            raise SweepError(f"{out}: exists and is not a sweep folder (no sweep.json); use an empty or new --out")
        return {}
    try:
        index = json.loads(index_path.read_text())
    except ValueError as e:
        raise SweepError(f"{index_path}: not valid JSON ({e}); move it away to start afresh") from None
    before = {k: index.get(k) for k in settings}
    if before != settings:
        changed = ", ".join(k for k in settings if before[k] != settings[k])
        raise SweepError(f"{index_path}: this folder was swept with other settings ({changed}); "
                         f"resume with the same CONFIG and --set, or use another --out")
    return index


def index_entries(out: pathlib.Path, index: dict, points: list[dict]) -> tuple[list[dict], list[dict]]:
    """The index entry of every point (an earlier invocation's where there is one, else pending),
    and the entries of the earlier points that are not in this grid: sweep.csv covers this grid
    only; points of earlier invocations with another grid stay on disk and are listed under
    "other_points", so that the index never forgets a run folder."""
    earlier = {p["name"]: p for p in index.get("points", []) + index.get("other_points", [])}
    current = [earlier.get(p["name"]) or {"name": p["name"], "values": p["values"], "status": "pending"}
               for p in points]
    for p, entry in zip(points, current):
        if entry["values"] != p["values"]:
            raise SweepError(f"{out / p['name']}: holds the point {entry['values']}, not {p['values']}; "
                             f"use another --out")
    names = {p["name"] for p in points}
    return current, [p for n, p in earlier.items() if n not in names]


def sweep(args) -> int:
    grid, points, sets = plan(args)
    config = str(pathlib.Path(args.config).resolve())
    if not pathlib.Path(config).is_file():
        raise SweepError(f"{args.config}: no such config file")
    extra = ["--scenes", str(pathlib.Path(args.scenes).resolve())] if args.scenes else []
    out = pathlib.Path(args.out)

    def command_of(p):
        return command(args.oqbench, config, out / p["name"], sets, p["values"]) + extra

    if args.backend == "local" and (args.partition or args.time or args.gres or args.sbatch_arg or args.no_requeue):
        raise SweepError("--partition, --time, --gres, --sbatch-arg and --no-requeue need --backend slurm")
    if not args.poll > 0:
        raise SweepError("--poll must be > 0")
    if args.dry_run:
        return dry_run(args, out, points, command_of)
    check_oqbench(args.oqbench)
    settings = {"config": config, "set": sets, "scenes": args.scenes and str(pathlib.Path(args.scenes).resolve())}
    index = open_index(out, settings)
    out.mkdir(parents=True, exist_ok=True)
    current, others = index_entries(out, index, points)
    index.update(settings)
    index.update({"oqbench": args.oqbench, "backend": args.backend,
                  "grid": [{"key": k, "values": v} for k, v in grid], "points": current,
                  "other_points": others, "created_utc": index.get("created_utc", utc_now())})

    def save():
        index["updated_utc"] = utc_now()
        write_json(out / "sweep.json", index)

    previous = signal.signal(signal.SIGTERM, raise_terminated)
    try:
        if args.backend == "slurm":
            failed, interrupted = slurm.run(args, out, points, current, index, save, command_of)
        else:
            failed, interrupted = run_local(args, out, points, current, save, command_of)
    finally:
        signal.signal(signal.SIGTERM, previous)
    return finish(args, out, grid, points, failed, interrupted)


def finish(args, out: pathlib.Path, grid, points: list[dict], failed: list[str], interrupted: bool) -> int:
    """Writes sweep.csv from the complete points and returns the exit status: 130 interrupted, 1
    when a point failed, else 0."""
    if interrupted:
        print(f"{args.prog}: interrupted; rerun the same command to resume", file=sys.stderr, flush=True)
    n_rows, left_out = write_sweep_csv(out, grid, points, args.skip_frames)
    print(f"wrote {out / 'sweep.csv'}: {n_rows} rows from {len(points) - len(left_out)} complete points"
          + (f"; {len(left_out)} incomplete left out" if left_out else ""))
    if interrupted:
        return 130
    if failed:
        print(f"{args.prog}: {len(failed)} point(s) failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0
