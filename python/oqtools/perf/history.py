"""A history of runs across commits, its exports for the common trackers, and a dashboard
(`oqtools perf record`, `export`, `html`).

    oqtools perf record RUN_DIR [RUN_DIR...] --history FILE [--case NAME] [--machine NAME] [--skip-frames K]
    oqtools perf export --history FILE --format gbench|bencher|gab [--revision REV] [--out FILE]
    oqtools perf html --history FILE --out DIR

`record` appends one JSON line per commit x machine x case of a complete run folder (its summary
figures and counter means); `export` writes one revision of the history as Google Benchmark's
JSON, the Bencher Metric Format or github-action-benchmark's; `html` a static page of plots over
the commits (matplotlib, python/requirements.txt). See docs/performance-tracking.md.
"""
from __future__ import annotations

import html as esc
import io
import json
import os
import pathlib
import sys

from ..common import ToolError, agreement, fmt_value, pyplot, read_text
from ..runs import load_run, provenance, summarize_run

HISTORY_COUNTERS = ("queries", "queries_visible", "qph_pairs", "qph_leaves", "pairs_rendered", "pairs_skipped",
                    "box_tests", "tri_tests", "nodes_visited")


def history_entry(run_dir: str, case: str | None, machine: str | None, skip_frames: int) -> dict:
    """One history line for a complete oqbench run folder: where and what ran, and per method x ray
    type x bounce its figures (times, rate, agreements) and per-frame counter means."""
    run = load_run(run_dir)
    meta = run.meta
    if meta.get("status") != "complete":
        raise ToolError(f"{run_dir}/run.json: status {meta.get('status')!r}: record only complete runs")
    records = summarize_run(run, skip_frames)
    width, height = meta.get("config", {}).get("render", {}).get("width"), meta.get("config", {}).get("render", {}).get("height")
    figures = []
    for r in records:
        figures.append({
            "method": r["method"], "ray_type": r["ray_type"], "bounce": r["bounce"], "frames": r["frames"],
            "rays_per_frame": r["rays_per_frame"], "cast_ms_median": r["cast_ms_median"],
            "cast_ms_mean": r["cast_ms_mean"], "cast_ms_min": r["cast_ms_min"], "mrays_s": r["mrays_s"],
            "min_hit_agreement": r["min_hit_agreement"], "min_shadow_agreement": r["min_shadow_agreement"],
            "min_psnr_db": r["min_psnr_db"] if r["min_psnr_db"] is None or r["min_psnr_db"] != float("inf") else "inf",
            "counters": {c: r[c] for c in HISTORY_COUNTERS if r.get(c) is not None}})
    origin = provenance(meta)
    return {"revision": origin["git_revision"],
            "dirty": meta.get("oqbench", {}).get("git_dirty"),
            "date_utc": meta.get("updated_utc") or meta.get("started_utc", ""),
            "machine": machine or meta.get("machine", {}).get("cpu_model", ""),
            "hostname": meta.get("machine", {}).get("hostname", ""),
            "gl_renderer": origin["gl_renderer"],
            "case": case or f"{meta.get('scene', {}).get('name', 'scene')}-{width}x{height}",
            "run": str(pathlib.Path(run_dir).resolve()), "figures": figures}


def read_history(path: pathlib.Path) -> list[dict]:
    if not path.is_file():
        return []
    entries = []
    for n, line in enumerate(read_text(path).split("\n"), 1):
        if not line.strip():
            continue
        try:
            entry = json.loads(line)
        except json.JSONDecodeError as e:
            raise ToolError(f"{path}:{n}: not JSON: {e.msg}") from None
        check_history_entry(entry, f"{path}:{n}")
        entries.append(entry)
    return entries


# What `record` writes on a history line, and the JSON type export and html rely on: str, int,
# "number" (int or float), "number?" (a number or null), bool? (true, false or null).
HISTORY_SHAPE = {"revision": "str", "dirty": "bool?", "date_utc": "str", "machine": "str", "hostname": "str",
                 "gl_renderer": "str", "case": "str", "run": "str", "figures": "list"}
FIGURE_SHAPE = {"method": "str", "ray_type": "str", "bounce": "int", "frames": "int", "rays_per_frame": "number?",
                "cast_ms_median": "number?", "cast_ms_mean": "number?", "cast_ms_min": "number?",
                "mrays_s": "number?", "min_hit_agreement": "number?", "min_shadow_agreement": "number?",
                "min_psnr_db": "psnr", "counters": "dict"}


# Set together by `record` (a group that cast rays) or all null (one that did not).
TIMED_FIGURES = ("cast_ms_median", "cast_ms_mean", "cast_ms_min", "mrays_s")


def _is(value, kind: str) -> bool:
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    return {"str": isinstance(value, str), "int": isinstance(value, int) and not isinstance(value, bool),
            "number": number, "number?": value is None or number, "bool?": value is None or isinstance(value, bool),
            "list": isinstance(value, list), "dict": isinstance(value, dict),
            "psnr": value is None or value == "inf" or number}[kind]


def check_history_entry(entry, where: str) -> None:
    """ToolError naming the line and key unless `entry` has the shape `record` writes."""
    def check(obj, shape, prefix):
        if not isinstance(obj, dict):
            raise ToolError(f"{where}: {prefix or 'the line'}: expected an object")
        for key, kind in shape.items():
            if key not in obj:
                raise ToolError(f"{where}: {prefix}{key}: missing")
            if not _is(obj[key], kind):
                raise ToolError(f"{where}: {prefix}{key}: {json.dumps(obj[key])[:40]} is not of type {kind}")
    check(entry, HISTORY_SHAPE, "")
    for i, f in enumerate(entry["figures"]):
        check(f, FIGURE_SHAPE, f"figures[{i}].")
        timed = [f[k] is not None for k in TIMED_FIGURES]
        if any(timed) and not all(timed):
            raise ToolError(f"{where}: figures[{i}]: {', '.join(TIMED_FIGURES)} are all numbers or all null "
                             f"(a group that cast rays, or one that did not)")
        for c, v in f["counters"].items():
            if not _is(v, "number"):
                raise ToolError(f"{where}: figures[{i}].counters.{c}: {json.dumps(v)[:40]} is not a number")


def record(args) -> int:
    path = pathlib.Path(args.history)
    history = read_history(path)
    for run_dir in args.runs:
        e = history_entry(run_dir, args.case, args.machine, args.skip_frames)
        key = (e["revision"], e["machine"], e["case"])
        history = [h for h in history if (h.get("revision"), h.get("machine"), h.get("case")) != key] + [e]
        print(f"recorded {e['case']} at {e['revision'][:12] or '?'} on {e['machine'] or '?'} ({len(e['figures'])} figures)")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(json.dumps(h, sort_keys=True) + "\n" for h in history))
    return 0


def latest(history: list[dict], revision: str | None) -> list[dict]:
    """The entries of one revision (default: the last recorded), one per machine x case."""
    if not history:
        raise ToolError("the history is empty")
    rev = revision or history[-1]["revision"]
    entries = [h for h in history if h["revision"].startswith(rev)]
    if not entries:
        raise ToolError(f"revision {rev} is not in the history")
    return entries


def timed_figures(entries: list[dict]):
    """(entry, figure) of every figure of the entries that has a cast time (the exports leave out
    the groups that cast no rays)."""
    for e in entries:
        for f in e["figures"]:
            if f["cast_ms_median"] is not None:
                yield e, f


def bench_name(e: dict, f: dict) -> str:
    return f"{e['case']}/{f['method']}/{f['ray_type']}/{f['bounce']}"


def cpu_caches() -> list[dict]:
    """Google Benchmark's context.caches, from sysfs (empty where it is not there)."""
    caches = []
    for d in sorted(pathlib.Path("/sys/devices/system/cpu/cpu0/cache").glob("index*")):
        try:
            size = (d / "size").read_text().strip()
            mult = {"K": 1024, "M": 1024 * 1024}.get(size[-1], 1)
            shared = (d / "shared_cpu_list").read_text().strip()
            sharing = sum(int(b) - int(a) + 1 for a, _, b in (p.partition("-") if "-" in p else (p, "", p)
                                                               for p in shared.split(",")))
            caches.append({"type": (d / "type").read_text().strip(), "level": int((d / "level").read_text()),
                           "size": int(size.rstrip("KM")) * mult, "num_sharing": sharing})
        except (OSError, ValueError):
            continue
    return caches


def export_gbench(entries: list[dict]) -> dict:
    """Google Benchmark's JSON: one benchmark per case/method/ray type/bounce (real_time = median cast
    ms), and every counter, rate and agreement as a benchmark of its own (compare.py and the
    trackers reading this format ignore extra keys of an entry)."""
    e0 = entries[0]
    out = {"context": {"date": e0["date_utc"], "host_name": e0["hostname"], "executable": "oqbench",
                       "num_cpus": os.cpu_count() or 1, "mhz_per_cpu": 0, "cpu_scaling_enabled": False,
                       "caches": cpu_caches(), "library_build_type": "release", "oqbench_revision": e0["revision"],
                       "machine": e0["machine"], "gl_renderer": e0["gl_renderer"]},
           "benchmarks": []}
    for e, f in timed_figures(entries):
        name = bench_name(e, f)
        base = {"run_type": "iteration", "repetitions": 1, "repetition_index": 0, "threads": 1,
                "iterations": f["frames"]}
        out["benchmarks"].append({"name": name, "run_name": name, **base, "real_time": f["cast_ms_median"],
                                  "cpu_time": f["cast_ms_median"], "time_unit": "ms"})
        extra = dict(f["counters"], mrays_s=f["mrays_s"])
        for k, v in extra.items():
            if v is None:
                continue
            out["benchmarks"].append({"name": f"{name}/{k}", "run_name": f"{name}/{k}", **base, "real_time": v,
                                      "cpu_time": v, "time_unit": "ns", "label": f"{k} (a count, not a time)"})
    return out


def export_bencher(entries: list[dict]) -> dict:
    """Bencher Metric Format: a benchmark per case/method/ray type/bounce, a measure per figure."""
    out = {}
    for e, f in timed_figures(entries):
        m = {"latency": {"value": f["cast_ms_median"] * 1e6, "lower_value": f["cast_ms_min"] * 1e6},
             "throughput": {"value": f["mrays_s"]}}
        for k, v in f["counters"].items():
            m[k.replace("_", "-")] = {"value": v}
        out[bench_name(e, f)] = m
    return out


def export_gab(entries: list[dict]) -> list[dict]:
    """github-action-benchmark's customSmallerIsBetter: times in ms, the counters as their own entries."""
    out = []
    for e, f in timed_figures(entries):
        name = bench_name(e, f)
        out.append({"name": name, "unit": "ms", "value": f["cast_ms_median"],
                    "extra": f"{e['machine']}; {e['gl_renderer']}; {f['frames']} frames; revision {e['revision'][:12]}"})
        for k, v in f["counters"].items():
            out.append({"name": f"{name} {k}", "unit": "count", "value": v})
    return out


def export(args) -> int:
    entries = latest(read_history(pathlib.Path(args.history)), args.revision)
    doc = {"gbench": export_gbench, "bencher": export_bencher, "gab": export_gab}[args.format](entries)
    text = json.dumps(doc, indent=1) + "\n"
    if args.out:
        pathlib.Path(args.out).write_text(text)
        print(f"wrote {args.out}: {args.format}, revision {entries[0]['revision'][:12]}, {len(entries)} case(s)")
    else:
        sys.stdout.write(text)
    return 0


HTML_HEAD = """<!doctype html><html><head><meta charset="utf-8"><title>oqbench performance</title><style>
body{font-family:sans-serif;margin:1.5em;max-width:1200px} table{border-collapse:collapse;margin:.5em 0 1.5em}
td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px;text-align:right} th{background:#eee}
td:first-child,th:first-child{text-align:left} .plots{display:flex;flex-wrap:wrap;gap:1em} figure{margin:0}
</style></head><body>
"""


def svg_plot(title: str, revisions: list[str], series: dict, ylabel: str) -> str:
    """A line plot of `series` (label -> values per revision) as inline SVG (matplotlib)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 3.2))
    x = list(range(len(revisions)))
    for label, values in sorted(series.items()):
        pts = [(i, v) for i, v in zip(x, values) if v is not None]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=label)
    ax.set_xticks(x, [r[:7] for r in revisions], rotation=45, fontsize=7)
    ax.set_title(title, fontsize=10)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.grid(alpha=0.3)
    top = max((v for vals in series.values() for v in vals if v is not None), default=1.0)
    ax.set_ylim(0, 1.08 * top if top > 0 else 1.0)  # from zero, the highest point inside the frame
    if series:
        ax.legend(fontsize=6)
    fig.tight_layout()
    buf = io.StringIO()
    fig.savefig(buf, format="svg")
    plt.close(fig)
    text = buf.getvalue()
    return text[text.index("<svg"):]


def html(args) -> int:
    history = read_history(pathlib.Path(args.history))
    if not history:
        raise ToolError(f"{args.history}: the history is empty")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    parts = [HTML_HEAD, "<h1>oqbench performance</h1>",
             f"<p>{len(history)} recorded run(s), {len({h['revision'] for h in history})} revision(s).</p>"]
    for (machine, case) in sorted({(h["machine"], h["case"]) for h in history}):
        entries = [h for h in history if (h["machine"], h["case"]) == (machine, case)]
        revisions = [h["revision"] for h in entries]
        parts.append(f"<h2>{esc.escape(case)} <small>on {esc.escape(machine)}</small></h2><div class=plots>")
        keys = sorted({(f["method"], f["ray_type"], f["bounce"]) for h in entries for f in h["figures"]
                       if f["cast_ms_median"] is not None})
        times = {f"{m} {t}/{b}": [next((f["cast_ms_median"] for f in h["figures"]
                                       if (f["method"], f["ray_type"], f["bounce"]) == (m, t, b)), None)
                                 for h in entries] for m, t, b in keys}
        parts.append(f"<figure>{svg_plot('median cast ms per frame', revisions, times, 'ms')}</figure>")
        for counter in ("queries", "box_tests", "tri_tests"):
            series = {f"{m} {t}/{b}": [next((f["counters"].get(counter) for f in h["figures"]
                                            if (f["method"], f["ray_type"], f["bounce"]) == (m, t, b)), None)
                                      for h in entries] for m, t, b in keys}
            series = {k: v for k, v in series.items() if any(x is not None for x in v)}
            if series:
                parts.append(f"<figure>{svg_plot(counter + ' per frame', revisions, series, 'count')}</figure>")
        last = entries[-1]
        parts.append("</div><h3>latest: " + esc.escape(last["revision"][:12]) + f", {esc.escape(last['date_utc'])}, "
                     f"{esc.escape(last['gl_renderer'])} - <a href=\"file://{esc.escape(last['run'])}\">run folder</a></h3>")
        parts.append("<table><tr><th>method</th><th>rays</th><th>bounce</th><th>median ms</th><th>MRays/s</th>"
                     "<th>queries</th><th>box tests</th><th>tri tests</th><th>min agreement</th></tr>")
        for f in last["figures"]:
            agree = agreement(f)
            cells = [f["method"], f["ray_type"], f["bounce"], f["cast_ms_median"], f["mrays_s"],
                     f["counters"].get("queries"), f["counters"].get("box_tests"), f["counters"].get("tri_tests"), agree]
            parts.append("<tr>" + "".join(f"<td>{esc.escape(fmt_value(c, 'text') if not isinstance(c, float) else f'{c:.4g}')}</td>"
                                          for c in cells) + "</tr>")
        parts.append("</table><p>runs: " + ", ".join(
            f"<a href=\"file://{esc.escape(h['run'])}\">{esc.escape(h['revision'][:7])}</a>" for h in entries) + "</p>")
    parts.append("</body></html>\n")
    (out / "index.html").write_text("\n".join(parts))
    print(f"wrote {out / 'index.html'}")
    return 0


def add_parsers(sub) -> None:
    r = sub.add_parser("record", help="append complete runs to a JSON-lines history")
    r.add_argument("runs", nargs="+", metavar="RUN_DIR")
    r.add_argument("--history", required=True, metavar="FILE")
    r.add_argument("--case", help="case name (default: <scene>-<width>x<height>)")
    r.add_argument("--machine", help="machine name (default: run.json's CPU model)")
    r.add_argument("--skip-frames", type=int, default=0, metavar="K")
    r.set_defaults(func=record, prog=r.prog)
    e = sub.add_parser("export", help="the history's latest revision for other trackers")
    e.add_argument("--history", required=True, metavar="FILE")
    e.add_argument("--format", required=True, choices=["gbench", "bencher", "gab"])
    e.add_argument("--revision", help="a revision (prefix) of the history (default: the last)")
    e.add_argument("--out", metavar="FILE", help="default: standard output")
    e.set_defaults(func=export, prog=e.prog)
    h = sub.add_parser("html", help="a static dashboard of the history")
    h.add_argument("--history", required=True, metavar="FILE")
    h.add_argument("--out", required=True, metavar="DIR")
    h.set_defaults(func=html, prog=h.prog)
