"""Reading oqbench run folders: RUN_DIR/frames.csv (one row per frame x method x ray type x bounce;
files written before the bounce column count every row as bounce 0) and RUN_DIR/run.json
(machine, GL renderer, revision, the ray plan, the Embree device), and their figures per scene x
method x ray type x bounce (summarize_run). Throughput is MRays/s = sum(rays) / sum(cast time)
over the frames, the way Aila & Laine report it (not the mean of per-frame rates, which
overweights fast frames). Rows of a ray type the scene cannot produce (0 rays, clock "none") take
no part in any rate. Standard library only; above common, below every command."""
from __future__ import annotations

import csv
import functools
import io
import json
import math
import os
import pathlib
import socket
import statistics
import typing
from dataclasses import dataclass, field

from .common import InputError, obj, read_text

REFERENCE_METHOD = "embree-packet16"  # the ratio column compares every method with this one

# frames.csv columns that are not pass times or counters (bench/csv_schema.cpp). Every text column of
# docs/output.md's table is here: any other cell is read as a number.
TEXT_COLUMNS = ("scene", "method", "ray_type", "clock", "note")
INT_COLUMNS = ("bounce", "frame", "width", "height", "rays", "hits")
FLOAT_COLUMNS = ("cast_ms", "wall_ms", "mrays_s", "build_ms", "hit_agreement", "triangle_agreement",
                 "shadow_agreement", "rmse", "psnr_db")
BASE_COLUMNS = TEXT_COLUMNS + INT_COLUMNS + FLOAT_COLUMNS
REQUIRED_COLUMNS = ("scene", "method", "ray_type", "frame", "rays", "cast_ms")
RAY_TYPE_ORDER = ("primary", "shadow", "reflection", "refraction", "ao", "diffuse", "frame")
NOT_CAST_CLOCK = "none"  # the clock of rows whose ray type the scene cannot produce (0 rays)

# Order of the per-frame summary fields; pass_*_ms means and counter means follow, in CSV order,
# then the temporal-coherence fields and the note.
LEADING_FIELDS = ("scene", "method", "ray_type", "bounce", "clock", "width", "height", "frames", "rays_per_frame",
                  "cast_ms_mean", "cast_ms_stdev", "cast_ms_median", "cast_ms_min", "cast_ms_max",
                  "mrays_s", "vs_" + REFERENCE_METHOD, "build_ms",
                  "min_hit_agreement", "min_triangle_agreement", "min_shadow_agreement", "min_psnr_db")
TEMPORAL_FIELDS = ("first_frame_queries", "later_queries_mean", "first_frame_cast_ms", "later_cast_ms_mean")
# "0 rays: <the ray plan's reason>" for a ray type that was not cast; run.json's description of an
# Embree method's packets ("16-wide packets, emulated as 2 x 8-wide"; empty for other methods and
# runs written before it).
TRAILING_FIELDS = ("note", "embree_packets")


@dataclass
class Run:
    path: pathlib.Path
    meta: dict                      # run.json, {} when the run has none
    columns: list[str]              # frames.csv header
    rows: list[dict] = field(default_factory=list)  # parsed values; None where the cell is empty

    @functools.cached_property
    def pass_columns(self) -> list[str]:
        return [c for c in self.columns if c.startswith("pass_") and c.endswith("_ms")]

    @functools.cached_property
    def counter_columns(self) -> list[str]:
        passes = set(self.pass_columns)
        return [c for c in self.columns if c not in BASE_COLUMNS and c not in passes]


def shown(name: str) -> str:
    """A column name for a one-line message: as it is, or quoted with escapes when it holds line
    breaks or other unprintable characters."""
    return name if name.isprintable() else repr(name)


def _number(text: str, column: str, where: str) -> float | int | None:
    if text == "":
        return None
    try:
        value = int(text) if column in INT_COLUMNS else float(text)  # float() accepts inf and nan
    except ValueError:
        raise InputError(f"{where}: {shown(column)}: {text!r} is not a number") from None
    # Times are what oqbench measured: finite and not negative (other columns may be inf or nan,
    # e.g. the PSNR of an image equal to its reference).
    if column.endswith("_ms") and not (math.isfinite(value) and value >= 0):
        raise InputError(f"{where}: {shown(column)}: {text!r} is not a time in milliseconds (finite, >= 0)")
    return value


# The top-level scalars of run.json that the commands print, and the JSON type each must have where
# present. Its objects are read through obj(): one of another type counts as absent.
META_SHAPE = {"status": str, "frames_done": int, "frames_planned": int, "started_utc": str, "updated_utc": str}
JSON_TYPE_NAMES = {dict: "an object", str: "a string", int: "an integer"}


def check_meta(meta, where) -> None:
    """InputError unless run.json is an object whose scalars have the types of META_SHAPE."""
    if not isinstance(meta, dict):
        raise InputError(f"{where}: the document: expected an object, not {type(meta).__name__}")
    for key, kind in META_SHAPE.items():
        value = meta.get(key)
        if value is not None and (not isinstance(value, kind) or (kind is int and isinstance(value, bool))):
            raise InputError(f"{where}: {key}: expected {JSON_TYPE_NAMES[kind]}, not {type(value).__name__}")


def read_meta(run_dir: pathlib.Path) -> dict | None:
    """RUN_DIR/run.json when it can be read and is an object, else None (no questions asked: for
    a run folder's status; load_run reports what is wrong with one)."""
    try:
        meta = json.loads((pathlib.Path(run_dir) / "run.json").read_text())
    except (OSError, ValueError):
        return None
    return meta if isinstance(meta, dict) else None


def point_is_complete(run_dir: pathlib.Path) -> bool:
    """True when oqbench finished this run: run.json says status "complete" and frames.csv is
    there. Interrupted, failed, half-written or missing runs are not."""
    meta = read_meta(run_dir)
    return meta is not None and meta.get("status") == "complete" and (pathlib.Path(run_dir) / "frames.csv").is_file()


def point_is_resumable(run_dir: pathlib.Path) -> bool:
    """True when an earlier run stopped after some frames (killed, interrupted, timed out, failed)
    and left what `oqbench run --resume` needs: run.json with frames done and an invocation, and
    frames.csv."""
    meta = read_meta(run_dir)
    return (meta is not None and meta.get("status") in ("running", "interrupted", "failed")
            and (meta.get("frames_done") or 0) > 0 and "invocation" in meta
            and (pathlib.Path(run_dir) / "frames.csv").is_file())


def _load_meta(path: pathlib.Path) -> dict:
    json_path = path / "run.json"
    if not json_path.is_file():
        return {}
    try:
        meta = json.loads(json_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{json_path}: not valid JSON ({e})") from None
    check_meta(meta, json_path)
    return meta


def _read_rows(run: Run, reader, csv_path: pathlib.Path) -> None:
    """The rows after frames.csv's header, parsed into run.rows."""
    header = run.columns
    has_bounce = "bounce" in header
    for cells in reader:
        if not cells:
            continue
        where = f"{csv_path}:{reader.line_num}"
        if len(cells) != len(header):
            raise InputError(f"{where}: {len(cells)} fields, the header has {len(header)}")
        row = {}
        for column, cell in zip(header, cells):
            row[column] = cell if column in TEXT_COLUMNS else _number(cell, column, where)
        if row["frame"] is None or row["rays"] is None or row["cast_ms"] is None:
            raise InputError(f"{where}: frame, rays and cast_ms must not be empty")
        if not has_bounce:
            row["bounce"] = 0  # written before the Whitted ray tree: primary and shadow rays only
        elif row["bounce"] is None:
            raise InputError(f"{where}: bounce must not be empty")
        run.rows.append(row)


def load_run(path: str | pathlib.Path) -> Run:
    """Reads RUN_DIR/frames.csv and, when present, RUN_DIR/run.json."""
    path = pathlib.Path(path)
    csv_path = path / "frames.csv"
    if not path.is_dir():
        raise InputError(f"{path}: not a run folder (no such directory)")
    if not csv_path.is_file():
        raise InputError(f"{csv_path}: no such file (is {path} an oqbench --out folder?)")
    meta = _load_meta(path)
    reader = csv.reader(io.StringIO(read_text(csv_path), newline=""))
    try:
        header = next(reader, None)
        if not header:
            raise InputError(f"{csv_path}: empty file (no header)")
        missing = [c for c in REQUIRED_COLUMNS if c not in header]
        if missing:
            raise InputError(f"{csv_path}:1: missing column(s) {', '.join(missing)}")
        run = Run(path, meta, header)
        _read_rows(run, reader, csv_path)
    except csv.Error as e:
        raise InputError(f"{csv_path}:{reader.line_num}: {e}") from None
    if not run.rows:
        status = meta.get("status", "unknown")
        if status == "running" and process_gone(obj(meta.get("process"))):
            raise InputError(f"{csv_path}: no frames: the run was killed before its first frame completed "
                             f"(oqbench run --resume {path} runs it)")
        raise InputError(f"{csv_path}: no frames (status in run.json: {status})")
    return run


# ---------------------------------------------------------------------------------------------
# run.json's parts


def gl_description(meta: dict) -> dict | None:
    """The GL context of the first method that reports one (the OQ method's description)."""
    for info in obj(meta.get("methods")).values():
        desc = obj(obj(info).get("description"))
        if desc.get("gl_renderer"):
            return desc
    return None


def provenance(meta: dict) -> dict:
    """What produced a run, for a baseline's record and its warnings: git_revision, cpu_model,
    gl_renderer, embree (its version) and embree_isa_used (the ISA of Embree's kernels: another one
    emulates other packet widths, docs/reference-tracers.md); "" where run.json does not say."""
    libraries = obj(meta.get("libraries"))
    return {"git_revision": obj(meta.get("oqbench")).get("git_revision", ""),
            "cpu_model": obj(meta.get("machine")).get("cpu_model", ""),
            "gl_renderer": (gl_description(meta) or {}).get("gl_renderer", ""),
            "embree": libraries.get("embree", ""),
            "embree_isa_used": libraries.get("embree_isa_used", "")}


def process_state(process: dict) -> str:
    """What became of the oqbench that wrote a run.json's process record {pid, host}: "alive" or
    "gone" when it ran on this host, "unknown" for another host or a run without the record."""
    pid, host = process.get("pid"), process.get("host")
    if not isinstance(pid, int) or isinstance(pid, bool) or pid <= 0 or host != socket.gethostname():
        return "unknown"
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return "gone"
    except PermissionError:  # exists, another user's
        return "alive"
    except OverflowError:  # no pid at all
        return "unknown"
    return "alive"


def process_gone(process: dict) -> bool:
    """Whether the oqbench that wrote a "running" run.json is gone: its pid on this host no longer
    exists (a run of another host, or without the record, is never called gone)."""
    return process_state(process) == "gone"


def ray_plan_entry(meta: dict, ray_type: str) -> dict:
    """run.json's ray_plan.ray_types[ray_type] ({} for runs without a ray plan or other types)."""
    entry = obj(obj(meta.get("ray_plan")).get("ray_types")).get(ray_type)
    return entry if isinstance(entry, dict) else {}


def not_cast_note(meta: dict, ray_type: str, rows: list[dict] = ()) -> str:
    """"0 rays: <reason>": the ray plan's reason, else the rows' own `note` cell (a run.json
    without a ray plan), else a generic one."""
    reason = (ray_plan_entry(meta, ray_type).get("reason")
              or next((r["note"] for r in rows if r.get("note")), None) or "the scene cannot produce them")
    return f"0 rays: {reason}"


def _number_or_none(value) -> float | None:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


class Emulation(typing.NamedTuple):
    """How Embree ran a packet width it has no kernel for: `count` packets of `kernel` lanes each
    (either None where run.json does not say)."""
    count: int | None
    kernel: int | None

    def short(self) -> str:
        """"emulated 2x8" (a table's label)."""
        if self.count:
            return f"emulated {self.count}x{self.kernel}"
        return f"emulated on {self.kernel}-wide kernels" if self.kernel else "emulated"

    def text(self) -> str:
        """"emulated as 2 x 8-wide packets" (a sentence's)."""
        return f"emulated as {self.count} x {self.kernel}-wide packets" if self.count else self.short()


def packet_emulation(meta: dict, method: str) -> Emulation | None:
    """How `method`'s packets ran when run.json says their width has no native kernel on the Embree
    device that ran it (methods.<m>.build_info.embree_packet_native = 0): Embree cast each packet as
    narrower ones, of embree_kernel_width lanes. None for a native width, a method that is not an
    Embree packet tracer, and runs written before these fields."""
    info = obj(obj(obj(meta.get("methods")).get(method)).get("build_info"))
    native = _number_or_none(info.get("embree_packet_native"))
    if native is None or native != 0:
        return None
    width = _number_or_none(info.get("embree_packet_width"))
    kernel = _number_or_none(info.get("embree_kernel_width"))
    kernel = int(kernel) if kernel and kernel >= 1 and math.isfinite(kernel) else None
    count = int(width // kernel) if width and kernel and width > kernel and width % kernel == 0 else None
    return Emulation(count, kernel)


def method_label(meta: dict, method: str) -> str:
    """The method as a table names it: "embree-packet16 (emulated 2x8)" where its packets were
    emulated, else the method's name (the machine-readable key, as in frames.csv)."""
    emulation = packet_emulation(meta, method)
    return f"{method} ({emulation.short()})" if emulation else method


def embree_packets(meta: dict, method: str) -> str | None:
    """run.json's methods.<m>.description.embree_packets (e.g. "16-wide packets, emulated as 2 x
    8-wide"), None where absent."""
    text = obj(obj(obj(meta.get("methods")).get(method)).get("description")).get("embree_packets")
    return text if isinstance(text, str) and text else None


# ---------------------------------------------------------------------------------------------
# The figures of a run per scene x method x ray type x bounce


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _present(rows: list[dict], column: str) -> list[float]:
    return [r[column] for r in rows if r.get(column) is not None]


def _min_or_none(values: list[float]) -> float | None:
    return min(values) if values else None


def _group_order(rows: list[dict]):
    """Sort key of a (scene, method, ray_type, bounce) group: scenes, methods and ray types in order
    of first appearance, bounces by number (frames.csv interleaves them frame by frame)."""
    first: dict[tuple, int] = {}
    for r in rows:
        for part in (("scene", r["scene"]), ("method", r["method"]), ("ray_type", r["ray_type"])):
            first.setdefault(part, len(first))
    return lambda key: (first[("scene", key[0])], first[("method", key[1])], first[("ray_type", key[2])], key[3])


def summary_fields(run: Run) -> list[str]:
    return (list(LEADING_FIELDS) + run.pass_columns + run.counter_columns + list(TEMPORAL_FIELDS)
            + list(TRAILING_FIELDS))


def _cast_figures(run: Run, rows: list[dict]) -> dict:
    """Times, rate, agreements, pass and counter means of a group's cast rows."""
    casts = [r["cast_ms"] for r in rows]
    total_rays = sum(r["rays"] for r in rows)
    total_ms = sum(casts)
    figures = {
        "clock": "+".join(sorted({r.get("clock") or "?" for r in rows})),
        "frames": len(rows),
        "rays_per_frame": total_rays / len(rows),
        "cast_ms_mean": total_ms / len(rows),
        "cast_ms_stdev": statistics.stdev(casts) if len(casts) > 1 else None,
        "cast_ms_median": statistics.median(casts),
        "cast_ms_min": min(casts), "cast_ms_max": max(casts),
        # Aila & Laine: total rays over total time (ms -> s and rays -> Mrays cancel to 1e3).
        "mrays_s": total_rays / (total_ms * 1e3) if total_ms > 0 else None,
        "build_ms": _mean(_present(rows, "build_ms")),
        "min_hit_agreement": _min_or_none(_present(rows, "hit_agreement")),
        "min_triangle_agreement": _min_or_none(_present(rows, "triangle_agreement")),
        "min_shadow_agreement": _min_or_none(_present(rows, "shadow_agreement")),
        "min_psnr_db": _min_or_none(_present(rows, "psnr_db")),
    }
    for column in run.pass_columns + run.counter_columns:
        figures[column] = _mean(_present(rows, column))
    return figures


def _temporal_figures(all_rows: list[dict]) -> dict:
    """Temporal coherence of the OQ method: the first frame pairs from the roots, later frames
    start from the previous frame's cut, so they should need far fewer queries ({} where a
    frame has no query count)."""
    queries = [r.get("queries") for r in all_rows]
    if len(all_rows) < 2 or any(q is None for q in queries):
        return {}
    return {"first_frame_queries": queries[0], "later_queries_mean": _mean(queries[1:]),
            "first_frame_cast_ms": all_rows[0]["cast_ms"],
            "later_cast_ms_mean": _mean([r["cast_ms"] for r in all_rows[1:]])}


def _group_record(run: Run, key: tuple, all_rows: list[dict], skip_frames: int) -> dict:
    scene, method, ray_type, bounce = key
    rows = all_rows[skip_frames:]
    if not rows:
        raise InputError(f"{run.path}: --skip-frames {skip_frames} leaves no frames of "
                         f"{scene}/{method}/{ray_type} bounce {bounce} ({len(all_rows)} frames)")
    rec = {name: None for name in summary_fields(run)}
    rec.update({"scene": scene, "method": method, "ray_type": ray_type, "bounce": bounce,
                "width": rows[0].get("width"), "height": rows[0].get("height"),
                "embree_packets": embree_packets(run.meta, method)})
    cast_rows = [r for r in rows if r.get("clock") != NOT_CAST_CLOCK]
    if not cast_rows:
        rec.update({"clock": NOT_CAST_CLOCK, "frames": len(rows), "rays_per_frame": 0,
                    "build_ms": _mean(_present(rows, "build_ms")), "note": not_cast_note(run.meta, ray_type, rows)})
        return rec
    rec.update(_cast_figures(run, cast_rows))
    rec.update(_temporal_figures(all_rows))
    return rec


def summarize_run(run: Run, skip_frames: int = 0) -> list[dict]:
    """One record per scene x method x ray type x bounce (fields: summary_fields(run): the
    LEADING_FIELDS, the run's pass_*_ms and counter columns as per-frame means, TEMPORAL_FIELDS,
    TRAILING_FIELDS), scenes, methods and ray types in order of first appearance, then by bounce.
    skip_frames drops each group's first K frames (warm-up) from every figure but the temporal
    coherence ones, which compare the very first frame with the others. A group whose rows all
    have clock "none" (a ray type the scene cannot produce) gets 0 rays per frame, no times or
    rates, and a note with the ray plan's reason; rows with clock "none" in other groups are left
    out of the figures."""
    groups: dict[tuple, list[dict]] = {}
    for row in run.rows:
        groups.setdefault((row["scene"], row["method"], row["ray_type"], row["bounce"]), []).append(row)
    records = [_group_record(run, key, sorted(groups[key], key=lambda r: r["frame"]), skip_frames)
               for key in sorted(groups, key=_group_order(run.rows))]
    # The same rays (scene, ray type, bounce) of the reference method in the same run.
    reference = {(r["scene"], r["ray_type"], r["bounce"]): r["mrays_s"]
                 for r in records if r["method"] == REFERENCE_METHOD}
    for rec in records:
        ref = reference.get((rec["scene"], rec["ray_type"], rec["bounce"]))
        if ref and rec["mrays_s"] is not None:
            rec["vs_" + REFERENCE_METHOD] = rec["mrays_s"] / ref
    return records
