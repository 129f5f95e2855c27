"""The speed/accuracy trade of a sweep (matplotlib, python/requirements.txt).

    oqtools tradeoff SWEEP_DIR [--out DIR] [--skip-frames K] [--max-error E] [--exact POINT]
                     [--agreement-budgets 0.9999,0.999,0.99] [--psnr-budgets 50,40,30]
                     [--flip-budgets 0.02,0.05,0.1]

Reads every complete point of a sweep (oqtools sweep, e.g. --preset tradeoff) and, per scene x method
x ray type, takes each point's cost (cast ms per frame: the mean over frames of the sum over
bounces) and its error (1 - the worst frame's agreement with truth: hit_agreement for
primary/reflection/refraction rays, shadow_agreement for shadow rays, frame_shadow_agreement_exact
for the frame, and for the primary surface's shadow rays and the frame also 1 - ref_false_occlusion
- ref_false_light, the lit decisions per pixel against the run's reference; and the worst frame's
psnr_ref_db, against the reference, or psnr_db where a run has none; with images, the worst mean
FLIP error of the method's images, oqtools images). A point only counts for the methods its settings
reach (oq.* keys: the OQ method; reference.*: the Embree tracers and truth; other sections: every
method; the frame's own keys, oq.frame_*, only the frame); for the others it is the exact point
again and is left out. Writes into DIR (default
SWEEP_DIR/tradeoff):

  tradeoff.csv    every point: cost, error, PSNR, speed-up over exact, dominated or on the front
  front.csv       the Pareto front only (no other point is both as fast and as accurate)
  front.md        the front per series, and for each error budget the fastest point within it
  pareto.png/.pdf cost against error, a panel per ray type, a colour per method; dominated
                  points hollow, the exact default a star, the front a line

--max-error leaves out points whose error exceeds E (their rows say "beyond --max-error").
--exact names the point that speed-ups are taken against (default "exact", the tradeoff preset's;
e.g. invisible_requery_interval-1 for a --grid sweep whose first value is the default).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib

from . import images
from .common import ToolError, pyplot, run_command
from .runs import NOT_CAST_CLOCK, RAY_TYPE_ORDER, Run, load_run, read_meta

AGREEMENT_COLUMN = {"primary": "hit_agreement", "reflection": "hit_agreement", "refraction": "hit_agreement",
                    "shadow": "shadow_agreement", "ao": "shadow_agreement", "diffuse": "hit_agreement",
                    "frame": "frame_shadow_agreement_exact"}
EXACT = "exact"


class TradeoffError(ToolError):
    """Bad input: one line, exit status 2."""


# Approximations of the Whitted tree (its depth, front-face-only refraction): judged by the images alone (PSNR, FLIP).
IMAGE_ONLY_KEYS = ("render.max_depth", "shading.min_throughput", "shading.refraction")
# Keys of the OQ method that change only its frame ("frame" rows).
FRAME_ONLY_KEYS = ("oq.frame_depth", "oq.frame_surface", "oq.frame_reflections")


# The keys of Aila and Laine's sampled rays (docs/sampled-rays.md) and the ray types each reaches.
SAMPLED_KEYS = {"render.ao_samples": ("ao",), "render.ao_radius": ("ao",), "render.diffuse_samples": ("diffuse",),
                "render.sample_seed": ("ao", "diffuse"), "render.sample_rotation": ("ao", "diffuse"),
                "run.reference_samples": ("ao", "diffuse")}


def affects(method: str, ray_type: str, key: str) -> bool:
    """Whether a config key can change what `method` does for `ray_type` rays."""
    section = key.split(".", 1)[0]
    if key in FRAME_ONLY_KEYS:
        return method == "oq" and ray_type == "frame"
    if key in SAMPLED_KEYS:  # the AO and diffuse rays' own settings touch no other ray
        return ray_type in SAMPLED_KEYS[key]
    if section in ("oq", "gl"):
        return method == "oq"
    if section == "reference":
        return method != "oq"
    return True


def parse_floats(text: str, option: str) -> list[float]:
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise TradeoffError(f"{option} {text!r}: expected numbers separated by commas") from None


def load_points(sweep_dir: pathlib.Path) -> list[dict]:
    """The sweep's points whose run is complete: {"name", "values", "run"}."""
    index_path = sweep_dir / "sweep.json"
    if not index_path.is_file():
        raise TradeoffError(f"{sweep_dir}: no sweep.json (is it an oqtools sweep --out folder?)")
    try:
        index = json.loads(index_path.read_text())
    except ValueError as e:
        raise TradeoffError(f"{index_path}: not valid JSON ({e})") from None
    points = []
    for p in index.get("points", []):
        run_dir = sweep_dir / p["name"]
        if (read_meta(run_dir) or {}).get("status") != "complete":
            continue
        points.append({"name": p["name"], "values": p.get("values", {}), "run": load_run(run_dir)})
    return points


def flip_of(run_dir: pathlib.Path) -> dict[tuple, float]:
    """(scene, method, "whitted" | "frame") -> the worst mean FLIP error of the run's images
    (oqtools images; read from its image_metrics.csv, else computed and written); {} without
    images or without the packages FLIP needs."""
    cached = run_dir / "image_metrics.csv"
    if cached.is_file():
        with open(cached, newline="") as f:
            rows = [{**r, "flip_mean": float(r["flip_mean"])} for r in csv.DictReader(f)]
    elif (run_dir / "images").is_dir():
        try:
            rows = images.evaluate(run_dir)
        except images.ImagesError:
            return {}
        images.write_csv(cached, rows)
    else:
        return {}
    worst: dict[tuple, float] = {}
    for r in rows:
        key = (r["scene"], r["method"], r["image"])
        worst[key] = max(worst.get(key, 0.0), r["flip_mean"])
    return worst


def measure(run: Run, skip_frames: int) -> dict[tuple, dict]:
    """(scene, method, ray_type) -> {"cost_ms", "agreement", "psnr_db", "frames"} of one run."""
    by_frame: dict[tuple, dict[int, list[dict]]] = {}
    for row in run.rows:
        if row.get("clock") == NOT_CAST_CLOCK:
            continue
        key = (row["scene"], row["method"], row["ray_type"])
        by_frame.setdefault(key, {}).setdefault(row["frame"], []).append(row)
    out = {}
    for key, frames in by_frame.items():
        kept = [frames[f] for f in sorted(frames)][skip_frames:]
        if not kept:
            continue
        column = AGREEMENT_COLUMN.get(key[2])
        same = [r[column] for rows in kept for r in rows if column and r.get(column) is not None]
        # Per pixel against the run's reference (the exact, full-resolution, deep rays): what the
        # same-ray agreement cannot see of a [render] or [shading] approximation.
        ref = [1.0 - r["ref_false_occlusion"] - r["ref_false_light"] for rows in kept for r in rows
               if r.get("ref_false_occlusion") is not None and r.get("ref_false_light") is not None]
        psnrs = [r["psnr_ref_db"] if r.get("psnr_ref_db") is not None else r["psnr_db"] for rows in kept for r in rows
                 if r.get("psnr_ref_db") is not None or r.get("psnr_db") is not None]
        out[key] = {"cost_ms": sum(sum(r["cast_ms"] for r in rows) for rows in kept) / len(kept),
                    "agreement": min(same + ref) if same else None,
                    "ref_agreement": min(ref) if ref else None,
                    "psnr_db": min(psnrs) if psnrs else None, "frames": len(kept)}
    return out


def ray_approximation(values: dict) -> bool:
    """Whether a point approximates the rays every method and truth cast ([render], [shading])."""
    return any(k.split(".", 1)[0] in ("render", "shading") for k in values)


def pareto(points: list[dict]) -> None:
    """Marks each point's "dominated": another point is at most as costly and at most as wrong,
    and better in one of the two."""
    for p in points:
        p["dominated"] = any(q is not p and q["cost_ms"] <= p["cost_ms"] and q["error"] <= p["error"]
                             and (q["cost_ms"] < p["cost_ms"] or q["error"] < p["error"]) for q in points)


def build_series(points: list[dict], skip_frames: int, max_error: float | None,
                 exact_point: str = EXACT) -> dict[tuple, list[dict]]:
    """(scene, method, ray_type) -> its entries, exact first: point, values, cost, error, psnr,
    speed-up over exact, dominated, beyond (error above max_error)."""
    series: dict[tuple, list[dict]] = {}
    for p in points:
        flips = flip_of(p["run"].path)
        for key, m in measure(p["run"], skip_frames).items():
            if p["name"] != exact_point and not any(affects(key[1], key[2], k) for k in p["values"]):
                continue  # the exact point again for this method
            if m["agreement"] is None:
                continue  # not validated: no error to plot
            # An approximation of the rays themselves ([render], [shading]) changes truth's rays
            # too: only the reference judges it (its per-pixel lit decisions where there are any,
            # else PSNR and FLIP alone: no agreement, off the plot and the agreement budgets).
            agreement = m["ref_agreement"] if ray_approximation(p["values"]) else m["agreement"]
            if any(k in IMAGE_ONLY_KEYS for k in p["values"]):
                agreement = None  # it drops later bounces, which a bounce-0 agreement cannot see
            series.setdefault(key, []).append({
                "point": p["name"], "values": p["values"], "cost_ms": m["cost_ms"],
                "agreement": agreement, "error": None if agreement is None else max(0.0, 1.0 - agreement),
                "psnr_db": m["psnr_db"], "frames": m["frames"],
                # FLIP of the image the ray type shades: the frame, the Whitted image; none of the
                # AO and diffuse images (FLIP is for colour images, and images.py does not compute it)
                "flip": None if key[2] in ("ao", "diffuse")
                else flips.get((key[0], key[1], "frame" if key[2] == "frame" else "whitted"))})
    for key, entries in series.items():
        entries.sort(key=lambda e: (e["point"] != exact_point, e["cost_ms"]))
        exact = next((e for e in entries if e["point"] == exact_point), None)
        for e in entries:
            e["exact"] = e["point"] == exact_point
        for e in entries:
            e["speedup"] = exact["cost_ms"] / e["cost_ms"] if exact and e["cost_ms"] > 0 else None
            e["beyond"] = max_error is not None and e["error"] is not None and e["error"] > max_error
        pareto([e for e in entries if not e["beyond"] and e["error"] is not None])
        for e in entries:
            if e["beyond"] or e["error"] is None:
                e["dominated"] = None
    return series


def series_order(key: tuple) -> tuple:
    scene, method, ray_type = key
    rank = RAY_TYPE_ORDER.index(ray_type) if ray_type in RAY_TYPE_ORDER else len(RAY_TYPE_ORDER)
    return (scene, rank, method)


def budget_choices(entries: list[dict], agreement_budgets: list[float], psnr_budgets: list[float],
                   flip_budgets: list[float] = ()) -> list[dict]:
    """For each budget, the fastest point within it (None when no point is)."""
    rows = []
    candidates = [e for e in entries if not e["beyond"]]
    for b in agreement_budgets:
        within = [e for e in candidates if e["agreement"] is not None and e["agreement"] >= b]
        rows.append({"budget": f"agreement >= {b:g}", "best": min(within, key=lambda e: e["cost_ms"]) if within else None})
    for b in psnr_budgets:
        within = [e for e in candidates if e["psnr_db"] is not None and e["psnr_db"] >= b]
        rows.append({"budget": f"PSNR >= {b:g} dB", "best": min(within, key=lambda e: e["cost_ms"]) if within else None})
    if any(e.get("flip") is not None for e in candidates):
        for b in flip_budgets:
            within = [e for e in candidates if e.get("flip") is not None and e["flip"] <= b]
            rows.append({"budget": f"FLIP <= {b:g}", "best": min(within, key=lambda e: e["cost_ms"]) if within else None})
    return rows


def fmt(v, spec: str) -> str:
    if v is None:
        return ""
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return format(v, spec)


def setting_text(e: dict) -> str:
    text = ", ".join(f"{k}={v}" for k, v in e["values"].items()) or "defaults"
    return text + " (exact)" if e.get("exact") else text


def write_csv(path: pathlib.Path, series: dict[tuple, list[dict]], front_only: bool) -> int:
    n = 0
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["scene", "method", "ray_type", "point", "settings", "frames", "cost_ms", "agreement", "error",
                    "psnr_db", "flip", "speedup_vs_exact", "on_front", "note"])
        for key in sorted(series, key=series_order):
            for e in series[key]:
                if front_only and (e["beyond"] or e["dominated"] is not False):
                    continue
                w.writerow([*key, e["point"], setting_text(e), e["frames"], fmt(e["cost_ms"], ".6g"),
                            fmt(e["agreement"], ".8g"), fmt(e["error"], ".6g"), fmt(e["psnr_db"], ".6g"),
                            fmt(e.get("flip"), ".6g"),
                            fmt(e["speedup"], ".4g"), "" if e["dominated"] is None else str(not e["dominated"]).lower(),
                            "beyond --max-error" if e["beyond"] else
                            "no agreement: judged by PSNR / FLIP against the reference" if e["error"] is None else ""])
                n += 1
    return n


def markdown(series: dict[tuple, list[dict]], agreement_budgets: list[float], psnr_budgets: list[float],
             flip_budgets: list[float] = ()) -> str:
    lines = ["# Speed/accuracy trade", "",
             "Cost: cast ms per frame (mean over frames, bounces summed). Error: 1 - the worst frame's agreement "
             "with truth. Speed-up: exact cost / cost, measured in the same sweep on the same machine.", ""]
    if not series:
        return "\n".join(lines + ["No validated point: the front is empty.", ""])
    for key in sorted(series, key=series_order):
        scene, method, ray_type = key
        entries = series[key]
        front = [e for e in entries if e["dominated"] is False]
        lines += [f"## {scene}: {method}, {ray_type} rays", ""]
        if not front:
            lines += ["The front is empty (every point is beyond --max-error).", ""]
        else:
            lines += ["| setting | ms/frame | agreement | min PSNR dB | max FLIP | speed-up |",
                      "|---|---:|---:|---:|---:|---:|"]
            for e in sorted(front, key=lambda e: e["cost_ms"]):
                lines.append(f"| {setting_text(e)} | {fmt(e['cost_ms'], '.2f')} | {fmt(e['agreement'], '.6f')} | "
                             f"{fmt(e['psnr_db'], '.2f')} | {fmt(e.get('flip'), '.4f')} | {fmt(e['speedup'], '.2f')} |")
            lines.append("")
        lines += ["| budget | fastest setting within it | ms/frame | speed-up over exact |", "|---|---|---:|---:|"]
        for b in budget_choices(entries, agreement_budgets, psnr_budgets, flip_budgets):
            e = b["best"]
            if e is None:
                lines.append(f"| {b['budget']} | none | | |")
            else:
                lines.append(f"| {b['budget']} | {setting_text(e)} | {fmt(e['cost_ms'], '.2f')} | "
                             f"{fmt(e['speedup'], '.2f')} |")
        buys_nothing = [e["point"] for e in entries
                        if not e["exact"] and not e["beyond"] and e["speedup"] is not None and e["speedup"] <= 1.0]
        if buys_nothing:
            lines += ["", "No faster than exact here: " + ", ".join(buys_nothing) + "."]
        lines.append("")
    return "\n".join(lines)


def plot(series: dict[tuple, list[dict]], out: pathlib.Path) -> list[pathlib.Path]:
    plt = pyplot()
    panels = sorted({(k[0], k[2]) for k in series}, key=lambda p: series_order((p[0], "", p[1])))
    if not panels:
        panels = [("", "no validated point")]
    cols = min(3, len(panels))
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.2 * rows), squeeze=False)
    methods = sorted({k[1] for k in series})
    colours = {m: plt.cm.tab10(i % 10) for i, m in enumerate(methods)}
    for ax, (scene, ray_type) in zip(axes.flat, panels):
        ax.set_title(f"{scene}: {ray_type} rays" if scene else ray_type)
        keys = [k for k in series if k[0] == scene and k[2] == ray_type]
        if not keys:
            ax.text(0.5, 0.5, "empty front", ha="center", va="center", transform=ax.transAxes)
        smallest = min([e["error"] for k in keys for e in series[k] if e["error"] is not None and e["error"] > 0]
                       or [1e-6])
        floor = 10 ** math.floor(math.log10(smallest)) / 10  # where exact (error 0) is drawn
        for k in keys:
            c = colours[k[1]]
            shown = [e for e in series[k] if not e["beyond"] and e["error"] is not None]
            x = lambda e: max(e["error"], floor)  # noqa: E731
            front = sorted([e for e in shown if not e["dominated"]], key=lambda e: e["error"])
            if front:
                ax.step([x(e) for e in front], [e["cost_ms"] for e in front], where="post", color=c, lw=1.2,
                        label=f"{k[1]} front")
            for e in shown:
                if e["exact"]:
                    ax.scatter([x(e)], [e["cost_ms"]], marker="*", s=180, color=c, edgecolor="black", zorder=4,
                               label=f"{k[1]} exact")
                else:
                    ax.scatter([x(e)], [e["cost_ms"]], s=36, zorder=3, color="none" if e["dominated"] else c,
                               edgecolor=c)
                    if not e["dominated"]:  # only the front is named (the CSV names them all)
                        ax.annotate(e["point"], (x(e), e["cost_ms"]), fontsize=6, xytext=(4, 3),
                                    textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")  # methods differ by orders of magnitude
        ax.set_xlabel(f"error: 1 - agreement with truth\n(exact, error 0, drawn at {floor:.0e})")
        ax.set_ylabel("cast ms per frame")
        ax.grid(True, which="both", alpha=0.3)
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo / 1.3, hi * 1.5)  # every point and its label inside the axes
        lo, hi = ax.get_xlim()
        ax.set_xlim(lo, min(hi * 30, 3.0))  # room for the labels of the rightmost points (errors are <= 1)
        if keys:
            ax.legend(fontsize=7, loc="best")
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.suptitle("Speed/accuracy trade (hollow: dominated; star: the exact default)")
    fig.tight_layout()
    written = []
    for ext in ("png", "pdf"):
        path = out / f"pareto.{ext}"
        fig.savefig(path, dpi=130)
        written.append(path)
    plt.close(fig)
    return written


def main(argv: list[str] | None = None, prog: str = "oqtools tradeoff") -> int:
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep_dir", help="an oqtools sweep --out folder")
    parser.add_argument("--out", help="output folder (default SWEEP_DIR/tradeoff)")
    parser.add_argument("--skip-frames", type=int, default=0, help="drop each run's first K frames (warm-up)")
    parser.add_argument("--exact", default=EXACT, help="the point of exact defaults (default: %(default)s)")
    parser.add_argument("--max-error", type=float, help="leave out points whose error (1 - agreement) exceeds this")
    parser.add_argument("--agreement-budgets", default="0.9999,0.999,0.99")
    parser.add_argument("--psnr-budgets", default="50,40,30")
    parser.add_argument("--flip-budgets", default="0.02,0.05,0.1",
                        help="mean FLIP error budgets (runs with images; oqtools images)")
    args = parser.parse_args(argv)
    return run_command(prog, lambda: tradeoff(args))


def tradeoff(args) -> int:
    if args.skip_frames < 0:
        raise TradeoffError("--skip-frames must be >= 0")
    agreement_budgets = parse_floats(args.agreement_budgets, "--agreement-budgets")
    psnr_budgets = parse_floats(args.psnr_budgets, "--psnr-budgets")
    flip_budgets = parse_floats(args.flip_budgets, "--flip-budgets")
    sweep_dir = pathlib.Path(args.sweep_dir)
    points = load_points(sweep_dir)
    if not points:
        raise TradeoffError(f"{sweep_dir}: no complete point (run oqtools sweep first)")
    out = pathlib.Path(args.out) if args.out else sweep_dir / "tradeoff"
    out.mkdir(parents=True, exist_ok=True)
    series = build_series(points, args.skip_frames, args.max_error, args.exact)
    n_all = write_csv(out / "tradeoff.csv", series, front_only=False)
    n_front = write_csv(out / "front.csv", series, front_only=True)
    (out / "front.md").write_text(markdown(series, agreement_budgets, psnr_budgets, flip_budgets))
    plots = plot(series, out)
    print(f"wrote {out / 'tradeoff.csv'} ({n_all} rows), {out / 'front.csv'} ({n_front} on the front), "
          f"{out / 'front.md'}, " + ", ".join(str(p) for p in plots))
    return 0
