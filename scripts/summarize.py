#!/usr/bin/env python3
"""Summarizes oqbench runs: one line per scene x method x ray type x bounce.

    summarize.py RUN_DIR [RUN_DIR...] [--format text|markdown|csv] [--skip-frames K]

Reads RUN_DIR/frames.csv (one row per frame x method x ray type x bounce; files written before the
bounce column count every row as bounce 0) and RUN_DIR/run.json (machine, GL renderer, git
revision, the ray plan). Throughput is MRays/s = sum(rays) / sum(cast time) over the frames, the
way Aila & Laine report it (not the mean of per-frame rates, which overweights fast frames). Rows
of a ray type the scene cannot produce (0 rays, clock "none") take no part in any rate; they are
listed as "0 rays" with the ray plan's reason.
Python standard library only, so that it runs wherever oqbench does. Also a module: sweep.py and
perf_check.py use load_run() and summarize_run().
"""
from __future__ import annotations

import argparse
import csv
import functools
import io
import json
import math
import os
import pathlib
import socket
import statistics
import sys
import typing
from dataclasses import dataclass, field

REFERENCE_METHOD = "embree-packet16"  # the ratio column compares every method with this one

# frames.csv columns that are not pass times or counters (bench/csv_schema.cpp). Every text column of
# docs/output.md's table is here: any other cell is read as a number.
TEXT_COLUMNS = ("scene", "method", "ray_type", "clock", "note")
INT_COLUMNS = ("bounce", "frame", "width", "height", "rays", "hits")
FLOAT_COLUMNS = ("cast_ms", "wall_ms", "mrays_s", "build_ms", "hit_agreement", "triangle_agreement",
                 "shadow_agreement", "rmse", "psnr_db")
BASE_COLUMNS = TEXT_COLUMNS + INT_COLUMNS + FLOAT_COLUMNS
REQUIRED_COLUMNS = ("scene", "method", "ray_type", "frame", "rays", "cast_ms")
RAY_TYPE_ORDER = ("primary", "shadow", "reflection", "refraction", "frame")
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


class InputError(Exception):
    """Bad input (missing file, malformed CSV): reported as one line, exit status 2."""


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


# The top-level scalars of run.json that the scripts print, and the JSON type each must have where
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


def read_text(path: pathlib.Path) -> str:
    """A CSV or JSON-lines file's text; InputError naming the file and line when it is not UTF-8 or
    holds a NUL byte, which the csv and json modules would pass on or fail on without saying where."""
    data = path.read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise InputError(f"{path}:{line}: not UTF-8 text (byte {e.start})") from None
    if "\0" in text:
        raise InputError(f"{path}:{text.count(chr(10), 0, text.index(chr(0))) + 1}: a NUL byte")
    return text


def load_run(path: str | pathlib.Path) -> Run:
    """Reads RUN_DIR/frames.csv and, when present, RUN_DIR/run.json."""
    path = pathlib.Path(path)
    csv_path = path / "frames.csv"
    if not path.is_dir():
        raise InputError(f"{path}: not a run folder (no such directory)")
    if not csv_path.is_file():
        raise InputError(f"{csv_path}: no such file (is {path} an oqbench --out folder?)")
    meta: dict = {}
    json_path = path / "run.json"
    if json_path.is_file():
        try:
            meta = json.loads(json_path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise InputError(f"{json_path}: not valid JSON ({e})") from None
        check_meta(meta, json_path)
    reader = csv.reader(io.StringIO(read_text(csv_path), newline=""))
    try:
        header = next(reader, None)
        if not header:
            raise InputError(f"{csv_path}: empty file (no header)")
        missing = [c for c in REQUIRED_COLUMNS if c not in header]
        if missing:
            raise InputError(f"{csv_path}:1: missing column(s) {', '.join(missing)}")
        run = Run(path, meta, header)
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
    except csv.Error as e:
        raise InputError(f"{csv_path}:{reader.line_num}: {e}") from None
    if not run.rows:
        status = meta.get("status", "unknown")
        if status == "running" and process_gone(obj(meta.get("process"))):
            raise InputError(f"{csv_path}: no frames: the run was killed before its first frame completed "
                             f"(oqbench run --resume {path} runs it)")
        raise InputError(f"{csv_path}: no frames (status in run.json: {status})")
    return run


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def _present(rows: list[dict], column: str) -> list[float]:
    return [r[column] for r in rows if r.get(column) is not None]


def _min_or_none(values: list[float]) -> float | None:
    return min(values) if values else None


def obj(value) -> dict:
    """`value` if it is a JSON object, else {} (run.json's optional parts, as written by any version)."""
    return value if isinstance(value, dict) else {}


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


def _group_order(rows: list[dict]):
    """Sort key of a (scene, method, ray_type, bounce) group: scenes, methods and ray types in order
    of first appearance, bounces by number (frames.csv interleaves them frame by frame)."""
    first: dict[tuple, int] = {}
    for r in rows:
        for part in (("scene", r["scene"]), ("method", r["method"]), ("ray_type", r["ray_type"])):
            first.setdefault(part, len(first))
    return lambda key: (first[("scene", key[0])], first[("method", key[1])], first[("ray_type", key[2])], key[3])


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
    records = []
    for key in sorted(groups, key=_group_order(run.rows)):
        scene, method, ray_type, bounce = key
        all_rows = sorted(groups[key], key=lambda r: r["frame"])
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
            records.append(rec)
            continue
        rows = cast_rows
        casts = [r["cast_ms"] for r in rows]
        total_rays = sum(r["rays"] for r in rows)
        total_ms = sum(casts)
        rec.update({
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
        })
        for column in run.pass_columns + run.counter_columns:
            rec[column] = _mean(_present(rows, column))
        # Temporal coherence of the OQ method: the first frame pairs from the roots, later frames
        # start from the previous frame's cut, so they should need far fewer queries.
        queries = [r.get("queries") for r in all_rows]
        if len(all_rows) > 1 and all(q is not None for q in queries):
            rec["first_frame_queries"] = queries[0]
            rec["later_queries_mean"] = _mean(queries[1:])
            rec["first_frame_cast_ms"] = all_rows[0]["cast_ms"]
            rec["later_cast_ms_mean"] = _mean([r["cast_ms"] for r in all_rows[1:]])
        records.append(rec)
    # The same rays (scene, ray type, bounce) of the reference method in the same run.
    reference = {(r["scene"], r["ray_type"], r["bounce"]): r["mrays_s"]
                 for r in records if r["method"] == REFERENCE_METHOD}
    for rec in records:
        ref = reference.get((rec["scene"], rec["ray_type"], rec["bounce"]))
        if ref and rec["mrays_s"] is not None:
            rec["vs_" + REFERENCE_METHOD] = rec["mrays_s"] / ref
    return records


def summary_fields(run: Run) -> list[str]:
    return (list(LEADING_FIELDS) + run.pass_columns + run.counter_columns + list(TEMPORAL_FIELDS)
            + list(TRAILING_FIELDS))


# ---------------------------------------------------------------------------------------------
# The run header (from run.json)


def gl_description(meta: dict) -> dict | None:
    """The GL context of the first method that reports one (the OQ method's description)."""
    for info in obj(meta.get("methods")).values():
        desc = obj(obj(info).get("description"))
        if desc.get("gl_renderer"):
            return desc
    return None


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


def header_lines(run: Run) -> list[tuple[str, str]]:
    meta = run.meta
    lines = [("run", str(run.path))]
    if not meta:
        lines.append(("warning", "no run.json: machine, revision and status unknown"))
        return lines
    status = meta.get("status", "unknown")
    done, planned = meta.get("frames_done"), meta.get("frames_planned")
    state = f"{status}, {done} of {planned} frames" if done is not None else status
    if meta.get("started_utc"):
        state += f", started {meta['started_utc']}"
    lines.append(("status", state))
    if status == "running" and process_gone(obj(meta.get("process"))):
        status = "killed"
        state = state.replace("running", "killed (its process is gone; oqbench run --resume continues it)", 1)
        lines[-1] = ("status", state)
    if status != "complete":
        lines.append(("warning", f"run is {status}: the figures cover the completed frames only"))
    ob = obj(meta.get("oqbench"))
    if ob:
        rev = str(ob.get("git_revision") or "?")[:12] + (" (dirty)" if ob.get("git_dirty") else "")
        lines.append(("oqbench", f"{rev}, {ob.get('build_type', '?')} build, {ob.get('compiler', '?')}"))
    m = obj(meta.get("machine"))
    if m:
        mem = m.get("memory_gib")
        mem_text = f", {mem:.1f} GiB" if isinstance(mem, (int, float)) else ""
        lines.append(("machine", f"{m.get('cpu_model', '?')}, {m.get('hardware_threads', '?')} threads{mem_text}; "
                                 f"{m.get('os', '?')}; host {m.get('hostname', '?')}"))
    gl = gl_description(meta)
    if gl:
        text = f"{gl.get('gl_renderer')} | {gl.get('gl_vendor', '?')} | {gl.get('gl_version', '?')}"
        if gl.get("gl_backend"):
            text += f" via {gl['gl_backend']}"
        if str(gl.get("gl_software")).lower() == "true":
            text += " (software renderer: not GPU timings)"
        lines.append(("GL", text))
    libs = obj(meta.get("libraries"))
    versions = {k: v for k, v in libs.items() if k not in EMBREE_DEVICE_KEYS}
    if versions:
        lines.append(("libraries", ", ".join(f"{k} {v}" for k, v in sorted(versions.items()))))
    embree = embree_line(meta)
    if embree:
        lines.append(("embree", embree))
    sc = obj(meta.get("scene"))
    if sc:
        tris = sc.get("triangles")
        tris_text = f"{tris:,} triangles" if isinstance(tris, int) else "? triangles"
        render = obj(obj(meta.get("config")).get("render"))
        res = f"; {render['width']}x{render['height']}" if "width" in render and "height" in render else ""
        lines.append(("scene", f"{sc.get('name', '?')}: {tris_text} ({sc.get('source', '?')}){res}"))
    lines += ray_plan_lines(meta)
    oq_config = obj(obj(meta.get("config")).get("oq"))
    if oq_config:
        lines.append(("[oq]", ", ".join(f"{k}={v}" for k, v in sorted(oq_config.items()))))
    return lines


# run.json's libraries entries that describe the Embree device rather than a library's version.
EMBREE_DEVICE_KEYS = ("embree_isa", "embree_isa_used", "embree_cpu_isa", "embree_native_packet_widths")


def embree_line(meta: dict) -> str | None:
    """The Embree device of the run: the ISA used (and asked for), the native packet widths, and
    each method whose packets were emulated; None for runs without these fields."""
    libs = obj(meta.get("libraries"))
    parts = []
    if libs.get("embree_isa_used") or libs.get("embree_isa"):
        asked = ([f"embree_isa = {libs['embree_isa']}"] if libs.get("embree_isa") else []) + \
                ([f"the CPU's: {libs['embree_cpu_isa']}"] if libs.get("embree_cpu_isa") else [])
        parts.append(f"ISA {libs.get('embree_isa_used') or '?'}" + (f" ({', '.join(asked)})" if asked else ""))
    widths = libs.get("embree_native_packet_widths")
    if isinstance(widths, list) and widths:
        parts.append("native packet widths " + ", ".join(str(w) for w in widths))
    for method in obj(meta.get("methods")):
        emulation = packet_emulation(meta, method)
        if emulation:
            parts.append(f"{method}: {embree_packets(meta, method) or emulation.short()}")
    return "; ".join(parts) or None


def _bounces(entry: dict) -> str:
    b = entry.get("bounces")
    if isinstance(b, list) and len(b) == 2:
        return f"bounce {b[0]}" if b[0] == b[1] else f"bounces {b[0]}-{b[1]}"
    return "bounces ?"


def ray_plan_lines(meta: dict) -> list[tuple[str, str]]:
    """The ray plan of run.json: the ray types cast (with their bounces), then every type not
    cast with the plan's reason, then the plan's warnings. Nothing for runs without a plan."""
    plan = meta.get("ray_plan")
    if not isinstance(plan, dict):
        return []
    types = obj(plan.get("ray_types"))
    # run.json's tables come sorted by name; the Whitted order reads better.
    types = dict(sorted(types.items(), key=lambda kv: (RAY_TYPE_ORDER.index(kv[0]) if kv[0] in RAY_TYPE_ORDER
                                                       else len(RAY_TYPE_ORDER), kv[0])))
    cast = [f"{name} ({_bounces(e)})" for name, e in types.items() if isinstance(e, dict) and e.get("run")]
    depth = plan.get("max_depth")
    lines = [("ray plan", (f"max depth {depth}; " if depth is not None else "")
              + "cast: " + (", ".join(cast) or "none"))]
    for name, e in types.items():
        if isinstance(e, dict) and not e.get("run"):
            lines.append(("not cast", f"{name}: {e.get('reason') or 'no reason given'}"))
    warnings = plan.get("warnings")
    lines += [("warning", str(w)) for w in (warnings if isinstance(warnings, list) else [])]
    return lines


# ---------------------------------------------------------------------------------------------
# Formatting


def fmt_value(value, kind: str) -> str:
    """kind: ms, rate, ratio, agree, db, count, per_ray, int, text."""
    if value is None:
        return "-"
    if kind == "text":
        return str(value)
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if kind == "ms":
        return f"{value:.3f}"
    if kind == "rate":
        return f"{value:.2f}"
    if kind == "ratio":
        return f"{value:.2f}x"
    if kind == "agree":
        # Rounded down, so that a single disagreeing ray in a million never shows as 1.000000.
        return f"{math.floor(value * 1e6) / 1e6:.6f}"
    if kind == "db":
        return f"{value:.1f}"
    if kind == "per_ray":
        return f"{value:.1f}"
    if kind in ("count", "int"):
        return f"{value:,.0f}"
    return str(value)


def agreement(rec: dict) -> float | None:
    """The minimum agreement with the ground truth that fits the ray type: occlusion for shadow
    rays, hits for the others."""
    if rec["ray_type"] == "shadow" or rec.get("min_hit_agreement") is None:
        return rec.get("min_shadow_agreement")
    return rec["min_hit_agreement"]


def _has(records: list[dict], key: str) -> bool:
    return any(r.get(key) is not None for r in records)


def _get(name: str):
    return lambda rec: rec.get(name)


def _ratio(numerator: str, denominator: str):
    def get(rec):
        a, b = rec.get(numerator), rec.get(denominator)
        return a / b if a is not None and b else None
    return get


# (header, format kind, alignment, getter) of the leading columns of every table.
KEY_COLUMNS = [("scene", "text", "<", _get("scene")), ("method", "text", "<", _get("method")),
               ("rays", "text", "<", _get("ray_type")), ("bounce", "int", ">", _get("bounce"))]
MAIN_COLUMNS = KEY_COLUMNS + [
    ("frames", "int", ">", _get("frames")), ("rays/frame", "count", ">", _get("rays_per_frame")),
    ("mean ms", "ms", ">", _get("cast_ms_mean")), ("± σ", "ms", ">", _get("cast_ms_stdev")),
    ("median ms", "ms", ">", _get("cast_ms_median")), ("min ms", "ms", ">", _get("cast_ms_min")),
    ("max ms", "ms", ">", _get("cast_ms_max")), ("MRays/s", "rate", ">", _get("mrays_s")),
    ("vs p16", "ratio", ">", _get("vs_" + REFERENCE_METHOD)), ("min agree", "agree", ">", agreement),
    ("tri agree", "agree", ">", _get("min_triangle_agreement")),
    ("min PSNR", "db", ">", _get("min_psnr_db")), ("clock", "text", "<", _get("clock"))]
COUNTER_COLUMNS = [("queries", "queries", "count"), ("visible", "queries_visible", "count"),
                   ("QPH pairs", "qph_pairs", "count"), ("QPH leaves", "qph_leaves", "count"),
                   ("pairs rendered", "pairs_rendered", "count"), ("nodes visited", "nodes_visited", "count"),
                   ("box/ray", "box_tests_per_ray", "per_ray"), ("tri/ray", "tri_tests_per_ray", "per_ray")]
TEMPORAL_COLUMNS = KEY_COLUMNS + [
    ("queries f0", "count", ">", _get("first_frame_queries")),
    ("queries later", "count", ">", _get("later_queries_mean")),
    ("queries later/f0", "ratio", ">", _ratio("later_queries_mean", "first_frame_queries")),
    ("ms f0", "ms", ">", _get("first_frame_cast_ms")), ("ms later", "ms", ">", _get("later_cast_ms_mean")),
    ("ms later/f0", "ratio", ">", _ratio("later_cast_ms_mean", "first_frame_cast_ms"))]


def tables(records: list[dict], run: Run) -> list[tuple[str, list[str], list[str], list[list[str]]]]:
    """(title, headers, alignments, rows) for every table worth printing: the main one, and the
    pass, counter and temporal-coherence ones where some method reports those figures."""
    out = []
    # An Embree method whose packets were emulated is named so ("embree-packet16 (emulated 2x8)"):
    # a row that says 16-wide measured two 8-wide halves on such a machine.
    labels = {r["method"]: method_label(run.meta, r["method"]) for r in records}

    def table(title, columns, recs):
        columns = [(h, k, a, (lambda rec: labels.get(rec["method"], rec["method"])) if h == "method" else get)
                   for h, k, a, get in columns]
        rows = [[fmt_value(get(r), kind) for _, kind, _, get in columns] for r in recs]
        out.append((title, [c[0] for c in columns], [c[2] for c in columns], rows))

    # Columns of figures that no record has (runs from before triangle agreement) are left out.
    main = [c for c in MAIN_COLUMNS if c[0] != "tri agree" or _has(records, "min_triangle_agreement")]
    main += [("note", "text", "<", lambda rec: rec.get("note") or "")] if _has(records, "note") else []
    emulated = packet_emulation(run.meta, REFERENCE_METHOD)
    table("Ray casting (cast time per frame; MRays/s = sum of rays / sum of cast time; "
          f"vs p16 = MRays/s relative to {REFERENCE_METHOD} on the same rays: ray type and bounce"
          + (f"; {REFERENCE_METHOD} was {emulated.text()} on this machine" if emulated else "") + ")",
          main, records)
    passes = [c for c in run.pass_columns if _has(records, c)]
    if passes:
        cols = KEY_COLUMNS + [(c[len("pass_"):-len("_ms")], "ms", ">", _get(c)) for c in passes]
        table("Passes (mean ms per frame)", cols, [r for r in records if any(r.get(c) is not None for c in passes)])
    counters = [(h, c, k) for h, c, k in COUNTER_COLUMNS if c in run.counter_columns and _has(records, c)]
    if counters:
        cols = KEY_COLUMNS + [(h, k, ">", _get(c)) for h, c, k in counters]
        table("Counters (mean per frame)", cols,
              [r for r in records if any(r.get(c) is not None for _, c, _ in counters)])
    temporal = [r for r in records if r["first_frame_queries"] is not None]
    if temporal:
        table("Temporal coherence (first frame against the mean of the later frames, all frames)",
              TEMPORAL_COLUMNS, temporal)
    return out


def text_table(headers: list[str], aligns: list[str], rows: list[list[str]]) -> str:
    widths = [max([len(h)] + [len(r[i]) for r in rows]) for i, h in enumerate(headers)]

    def line(cells):
        parts = [c.ljust(w) if a == "<" else c.rjust(w) for c, w, a in zip(cells, widths, aligns)]
        return "  ".join(parts).rstrip()
    return "\n".join([line(headers), line(["-" * w for w in widths])] + [line(r) for r in rows])


def markdown_table(headers: list[str], aligns: list[str], rows: list[list[str]]) -> str:
    def esc(s):
        return s.replace("|", "\\|")
    out = ["| " + " | ".join(esc(h) for h in headers) + " |",
           "|" + "|".join("---:" if a == ">" else ":---" for a in aligns) + "|"]
    out += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def csv_cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


def render_text(runs: list[tuple[Run, list[dict]]], markdown: bool) -> str:
    chunks = []
    for run, records in runs:
        head = header_lines(run)
        if markdown:
            chunks.append(f"### {run.path}\n\n" + "\n".join(f"- **{k}**: {v}" for k, v in head[1:]))
        else:
            width = max(len(k) for k, _ in head)
            chunks.append("\n".join(f"{k.ljust(width)}  {v}" for k, v in head))
        for title, headers, aligns, rows in tables(records, run):
            if markdown:
                chunks.append(f"**{title}**\n\n" + markdown_table(headers, aligns, rows))
            else:
                chunks.append(f"{title}\n" + text_table(headers, aligns, rows))
    return "\n\n".join(chunks) + "\n"


def write_csv(runs: list[tuple[Run, list[dict]]], out) -> None:
    fields = ["run"]
    for run, _ in runs:
        fields += [f for f in summary_fields(run) if f not in fields]
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(fields)
    for run, records in runs:
        for rec in records:
            writer.writerow([csv_cell(str(run.path) if f == "run" else rec.get(f)) for f in fields])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description="Summarize oqbench runs (RUN_DIR/frames.csv + run.json): per scene x method x ray type "
                    "x bounce cast time, MRays/s = sum(rays)/sum(cast time), agreement with the ground truth, "
                    "pass times, counters and the OQ method's temporal coherence.")
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR", help="an oqbench --out folder")
    parser.add_argument("--format", choices=("text", "markdown", "csv"), default="text")
    parser.add_argument("--skip-frames", type=int, default=0, metavar="K",
                        help="leave out each group's first K frames (warm-up); default 0")
    args = parser.parse_args(argv)
    if args.skip_frames < 0:
        parser.error("--skip-frames must be >= 0")
    try:
        runs = []
        for path in args.runs:
            run = load_run(path)
            runs.append((run, summarize_run(run, args.skip_frames)))
    except InputError as e:
        print(f"summarize.py: error: {e}", file=sys.stderr)
        return 2
    if args.format == "csv":
        write_csv(runs, sys.stdout)
    else:
        sys.stdout.write(render_text(runs, markdown=args.format == "markdown"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
