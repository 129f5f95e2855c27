"""Summarizes oqbench runs: one line per scene x method x ray type x bounce.

    oqtools summarize RUN_DIR [RUN_DIR...] [--format text|markdown|csv] [--skip-frames K]

A header from RUN_DIR/run.json (status, revision, machine, GL renderer, the Embree device, the ray
plan), then tables of the figures of runs.summarize_run: cast time, MRays/s = sum(rays) / sum(cast
time), agreement with the ground truth, pass times, counters and the OQ method's temporal
coherence. Rows of a ray type the scene cannot produce (0 rays, clock "none") take no part in any
rate; they are listed as "0 rays" with the ray plan's reason. Standard library only.
"""
from __future__ import annotations

import argparse
import csv
import sys

from .common import agreement, csv_cell, fmt_value, markdown_table, obj, run_command, text_table
from .runs import (RAY_TYPE_ORDER, REFERENCE_METHOD, Run, embree_packets, gl_description, load_run,
                   method_label, packet_emulation, process_gone, summarize_run, summary_fields)

# ---------------------------------------------------------------------------------------------
# The run header (from run.json)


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
# Tables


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


def main(argv: list[str] | None = None, prog: str = "oqtools summarize") -> int:
    parser = argparse.ArgumentParser(
        prog=prog,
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
    return run_command(prog, lambda: summarize(args))


def summarize(args) -> int:
    runs = []
    for path in args.runs:
        run = load_run(path)
        runs.append((run, summarize_run(run, args.skip_frames)))
    if args.format == "csv":
        write_csv(runs, sys.stdout)
    else:
        sys.stdout.write(render_text(runs, markdown=args.format == "markdown"))
    return 0
