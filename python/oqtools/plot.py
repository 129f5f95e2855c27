"""Draws oqbench results (pandas + matplotlib, python/requirements.txt).

    oqtools plot sweep SWEEP_DIR|sweep.csv [--out DIR] [--method oq] [--stat mean|median|min] [--where KEY=VALUE]
                       [--bounce N|all]
    oqtools plot run RUN_DIR [--out DIR] [--bounce N|all]

`sweep` draws the thesis's Figures 6.2 (primary rays) and 6.4 (shadow rays): frame time against
the maximum triangles per BVH leaf, one curve per SPH depth, one panel per split criterion, one
file per ray type (sweep-primary.png, sweep-shadow.png). --x, --curve and --panel pick other grid
keys. `run` draws per-frame cast time (and occlusion queries, where a method counts them) of every
method of one run, one panel per ray type (frames.png). Both plot bounce 0 (the rays from the
camera's hits, the thesis's figures) unless --bounce picks another bounce or all of them; files
and CSVs from before the bounce column count as bounce 0. Ray types that were not cast (0 rays,
clock "none") are left out.
"""
from __future__ import annotations

import argparse
import math
import pathlib
import sys
import types
import typing

from .common import ToolError, pyplot, require, run_command
from .runs import NOT_CAST_CLOCK

if typing.TYPE_CHECKING:
    import pandas as pd

STATS = {"mean": "cast_ms_mean", "median": "cast_ms_median", "min": "cast_ms_min"}
LABELS = {"oq.max_leaf_triangles": "maximum triangles per BVH leaf", "oq.sph_depth": "SPH depth",
          "oq.split": "split criterion"}
THESIS_FIGURE = {"primary": "Figure 6.2", "shadow": "Figure 6.4"}
THESIS_SPLIT_ORDER = ("first_sph", "relative_area")  # the panels of Figures 6.2 and 6.4, left to right


class PlotError(ToolError):
    """Bad input: one line, exit status 2."""


def read_sweep(path: pathlib.Path) -> tuple[pd.DataFrame, list[str]]:
    """sweep.csv and its grid columns (those between "point" and "scene")."""
    pd = require("pandas", PlotError)
    csv_path = path / "sweep.csv" if path.is_dir() else path
    if not csv_path.is_file():
        raise PlotError(f"{csv_path}: no such file (run oqtools sweep first)")
    cols = list(pd.read_csv(csv_path, nrows=0).columns)
    if "point" not in cols or "scene" not in cols or cols.index("point") > cols.index("scene"):
        raise PlotError(f"{csv_path}: not a sweep.csv (no point ... scene columns)")
    grid = cols[cols.index("point") + 1:cols.index("scene")]
    # Grid values stay text as given on the command line ("4", not 4.0), for labels and --where.
    df = pd.read_csv(csv_path, dtype={c: str for c in ["point"] + grid})
    if df.empty:
        raise PlotError(f"{csv_path}: no rows (no point of the sweep is complete yet)")
    return cast_rows(df), grid


def cast_rows(df: pd.DataFrame) -> pd.DataFrame:
    """Without the rows of ray types that were not cast; with a bounce column (0 where the file
    predates it)."""
    if "bounce" not in df.columns:
        df = df.assign(bounce=0)
    if "clock" in df.columns:
        df = df[df["clock"] != NOT_CAST_CLOCK]
    return df


def parse_bounce(text: str) -> int | None:
    """--bounce: a number, or "all" (None)."""
    if text == "all":
        return None
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is neither a bounce number nor 'all'") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text}: bounces count from 0")
    return value


def bounces_of(df: pd.DataFrame, wanted: int | None) -> list[int]:
    """The bounces to plot: the one asked for, or every one in df (--bounce all)."""
    present = sorted(int(b) for b in df["bounce"].dropna().unique())
    return present if wanted is None else [wanted]


def grid_key(name: str | None, grid: list[str], option: str) -> str | None:
    """A grid column by its full key (oq.sph_depth) or its last part (sph_depth); None stays None."""
    if name is None or name in grid:
        return name
    matches = [g for g in grid if g.split(".")[-1] == name]
    if len(matches) == 1:
        return matches[0]
    raise PlotError(f"{option} {name}: not a grid key of this sweep (grid: {', '.join(grid) or 'none'})")


def sort_key(value):
    """Numbers by value; text keeps its order of appearance (the sweep's grid order), as sorted()
    is stable."""
    try:
        return (0, float(value))
    except (TypeError, ValueError):
        return (1, 0.0)


def pick(df: pd.DataFrame, column: str, wanted: str | None, option: str) -> tuple[pd.DataFrame, str]:
    values = sorted(df[column].dropna().unique(), key=sort_key)
    if wanted is None:
        if len(values) > 1:
            raise PlotError(f"the sweep has several {column}s ({', '.join(map(str, values))}): choose one with {option}")
        wanted = values[0]
    if wanted not in values:
        raise PlotError(f"{option} {wanted}: not in the sweep ({', '.join(map(str, values))})")
    return df[df[column] == wanted], wanted


def sweep_view(args, df, grid: list[str]) -> types.SimpleNamespace:
    """What a sweep plot shows: its grid keys on the x axis, per curve and per panel (the defaults
    where the sweep has them), its scene and method, the --where rows, and the --reference rows."""
    # Given keys must exist; the default curve and panel keys are used where the sweep has them.
    x = grid_key(args.x, grid, "--x")
    curve = grid_key(args.curve, grid, "--curve") if args.curve else (
        "oq.sph_depth" if "oq.sph_depth" in grid and x != "oq.sph_depth" else None)
    panel = grid_key(args.panel, grid, "--panel") if args.panel else (
        "oq.split" if "oq.split" in grid and "oq.split" not in (x, curve) else None)
    if len({x, curve, panel} - {None}) != len([k for k in (x, curve, panel) if k]):
        raise PlotError("--x, --curve and --panel must be different grid keys")
    for w in args.where:
        key, eq, value = w.partition("=")
        if not eq:
            raise PlotError(f"--where {w!r}: expected KEY=VALUE")
        key = grid_key(key, grid, "--where")
        df = df[df[key].astype(str) == value]
        if df.empty:
            raise PlotError(f"--where {w}: no rows left")
    df, scene = pick(df, "scene", args.scene, "--scene")
    reference = df[df["method"] == args.reference] if args.reference else None
    df, method = pick(df, "method", args.method, "--method")
    for g in grid:
        if g not in (x, curve, panel) and df[g].nunique() > 1:
            raise PlotError(f"the sweep also varies {g} ({', '.join(map(str, sorted(df[g].unique(), key=sort_key)))}): "
                            f"fix it with --where {g}=VALUE or plot it with --curve/--panel")
    return types.SimpleNamespace(x=x, curve=curve, panel=panel, scene=scene, method=method, df=df,
                                 reference=reference, y=STATS[args.stat])


def sweep_figures(args, df) -> list[tuple]:
    """(ray type, bounce, its rows) of every figure to draw: one file each."""
    figures = []
    for ray_type in args.ray_types:
        of_type = df[df["ray_type"] == ray_type]
        subs = [(b, of_type[of_type["bounce"] == b]) for b in bounces_of(of_type, args.bounce)]
        subs = [(b, sub) for b, sub in subs if not sub.empty]
        if not subs:
            at = "" if args.bounce is None else f" of bounce {args.bounce}"
            print(f"{args.prog}: no {ray_type} rays{at} in the sweep; skipped", file=sys.stderr)
        figures += [(ray_type, b, sub) for b, sub in subs]
    return figures


def draw_sweep_panel(ax, part, view, args, ray_type: str, bounce: int, title_value) -> None:
    """One panel: a curve per value of the curve key, the reference's mean as a dashed line."""
    pd = require("pandas", PlotError)
    curves = sorted(part[view.curve].unique(), key=sort_key) if view.curve else [None]
    for cv in curves:
        line = (part if cv is None else part[part[view.curve] == cv]).copy()
        line["_x"] = pd.to_numeric(line[view.x], errors="coerce")
        line = line.sort_values("_x")
        label = view.method if cv is None else f"{LABELS.get(view.curve, view.curve)} {cv}"
        ax.plot(line["_x"], line[view.y], marker="o", label=label)
    if view.reference is not None and not view.reference.empty:
        ref = view.reference[(view.reference["ray_type"] == ray_type) & (view.reference["bounce"] == bounce)][view.y]
        if not ref.empty:
            ax.axhline(ref.mean(), color="gray", linestyle="--", label=f"{args.reference}")
    xs = sorted(pd.to_numeric(part[view.x], errors="coerce").dropna().unique())
    if xs and min(xs) > 0 and max(xs) / min(xs) >= 8:
        ax.set_xscale("log", base=2)
    ax.set_xticks(xs)
    ax.set_xticklabels([f"{v:g}" for v in xs])
    ax.minorticks_off()
    ax.set_xlabel(LABELS.get(view.x, view.x))
    ax.grid(True, alpha=0.3)
    if title_value is not None:
        ax.set_title(f"{LABELS.get(view.panel, view.panel)}: {title_value}")


def sweep_figure(args, view, ray_type: str, bounce: int, sub, out_dir: pathlib.Path) -> pathlib.Path:
    """The file of one ray type and bounce: a panel per value of the panel key."""
    plt = pyplot()
    panel = view.panel
    panels = sorted(sub[panel].unique(), key=sort_key) if panel else [None]
    if panel == "oq.split":  # the thesis's layout: FirstSPH left, RelativeArea right
        panels = sorted(panels, key=lambda v: THESIS_SPLIT_ORDER.index(v) if v in THESIS_SPLIT_ORDER else 2)
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.2), sharey=True, squeeze=False)
    for ax, pv in zip(axes[0], panels):
        draw_sweep_panel(ax, sub if pv is None else sub[sub[panel] == pv], view, args, ray_type, bounce, pv)
    axes[0][0].set_ylabel(f"frame time, {args.stat} cast ms")
    axes[0][0].set_ylim(bottom=0)
    axes[0][-1].legend(fontsize="small")
    clock = ",".join(sorted(map(str, sub["clock"].dropna().unique())))
    res = f"{int(sub['width'].iloc[0])}x{int(sub['height'].iloc[0])}"
    where = "; " + ", ".join(args.where) if args.where else ""
    # The thesis's figures are of bounce 0; other bounces say so in the title and file name.
    rays = f"{ray_type} rays" + (f", bounce {bounce}" if bounce else "")
    figure = THESIS_FIGURE.get(ray_type, "thesis") if bounce == 0 else "thesis"
    fig.suptitle(f"{view.scene}, {view.method}, {rays}, {res}\n"
                 f"({figure} layout; clock {clock}{where})", fontsize="medium")
    fig.tight_layout()
    path = out_dir / (f"sweep-{ray_type}" + (f"-bounce{bounce}" if bounce else "") + f".{args.format}")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


def plot_sweep(args) -> list[pathlib.Path]:
    src = pathlib.Path(args.sweep)
    df, grid = read_sweep(src)
    view = sweep_view(args, df, grid)
    out_dir = pathlib.Path(args.out) if args.out else (src if src.is_dir() else src.parent)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [sweep_figure(args, view, ray_type, bounce, sub, out_dir)
               for ray_type, bounce, sub in sweep_figures(args, view.df)]
    if not written:
        bounce = "any bounce" if args.bounce is None else f"bounce {args.bounce}"
        raise PlotError(f"no rows for the ray types {', '.join(args.ray_types)} at {bounce}")
    return written


def plot_run(args) -> list[pathlib.Path]:
    run_dir = pathlib.Path(args.run)
    csv_path = run_dir / "frames.csv"
    if not csv_path.is_file():
        raise PlotError(f"{csv_path}: no such file (is {run_dir} an oqbench --out folder?)")
    pd, plt = require("pandas", PlotError), pyplot()
    df = pd.read_csv(csv_path)
    if df.empty:
        raise PlotError(f"{csv_path}: no frames")
    if "clock" in df.columns:
        not_cast = df.groupby("ray_type", sort=False)["clock"].apply(lambda c: (c == NOT_CAST_CLOCK).all())
        for ray_type in not_cast[not_cast].index:
            print(f"{args.prog}: {ray_type} rays were not cast (0 rays; see oqtools summarize); no panel",
                  file=sys.stderr)
    df = cast_rows(df)
    if args.bounce is not None:
        df = df[df["bounce"] == args.bounce]
    if df.empty:
        at = "" if args.bounce is None else f" at bounce {args.bounce}"
        raise PlotError(f"{csv_path}: no rays cast{at}")
    # One panel per ray type (and bounce, with --bounce all), ray types in the order of frames.csv.
    type_order = list(dict.fromkeys(df["ray_type"]))
    panels = sorted(set(zip(df["ray_type"], df["bounce"])), key=lambda p: (type_order.index(p[0]), p[1]))
    with_queries = "queries" in df.columns and df["queries"].notna().any()
    rows = 2 if with_queries else 1
    fig, axes = plt.subplots(rows, len(panels), figsize=(5.5 * len(panels), 3.6 * rows), squeeze=False,
                             sharex=True)
    for col, (ray_type, bounce) in enumerate(panels):
        sub = df[(df["ray_type"] == ray_type) & (df["bounce"] == bounce)]
        ax = axes[0][col]
        for (scene, method), line in sub.groupby(["scene", "method"], sort=False):
            label = method if sub["scene"].nunique() == 1 else f"{scene} {method}"
            ax.plot(line["frame"], line["cast_ms"], marker=".", label=label)
        positive = sub["cast_ms"][sub["cast_ms"] > 0]
        if not positive.empty and positive.max() / positive.min() > 30:
            ax.set_yscale("log")  # methods 10-40x apart would flatten each other on a linear axis
        else:
            ax.set_ylim(bottom=0)
        # "frame" is the OQ method's whole thesis frame (its cast_ms: the sum of its passes).
        name = "whole frame (sum of passes)" if ray_type == "frame" else f"{ray_type} rays"
        ax.set_title(name + (f", bounce {bounce}" if args.bounce is None or bounce else ""))
        ax.set_ylabel("cast ms per frame")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
        if with_queries:
            ax = axes[1][col]
            for (scene, method), line in sub[sub["queries"].notna()].groupby(["scene", "method"], sort=False):
                ax.plot(line["frame"], line["queries"], marker=".", label=method)
                if "pairs_rendered" in line and line["pairs_rendered"].notna().any():
                    ax.plot(line["frame"], line["pairs_rendered"], marker=".", linestyle=":",
                            label=f"{method} pairs rendered")
            ax.set_ylabel("per frame: occlusion queries\n(dotted: pairs rendered)")
            ax.set_ylim(bottom=0)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize="small")
        axes[-1][col].set_xlabel("frame")
        if not math.isnan(df["frame"].max()) and df["frame"].max() < 20:
            axes[-1][col].set_xticks(sorted(df["frame"].unique()))
    fig.suptitle(f"{run_dir} ({int(df['width'].iloc[0])}x{int(df['height'].iloc[0])})", fontsize="medium")
    fig.tight_layout()
    out_dir = pathlib.Path(args.out) if args.out else run_dir
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"frames.{args.format}"
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return [path]


def main(argv: list[str] | None = None, prog: str = "oqtools plot") -> int:
    parser = argparse.ArgumentParser(prog=prog, description="Plot oqbench sweeps (thesis Figures 6.2/6.4) and runs.")
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("sweep", help="frame time vs a grid key, one curve and one panel per other key")
    s.add_argument("sweep", metavar="SWEEP", help="an oqtools sweep --out folder or its sweep.csv")
    s.add_argument("--method", default="oq", help="method to plot (default oq)")
    s.add_argument("--scene", help="scene to plot (needed when the sweep has several)")
    s.add_argument("--stat", choices=sorted(STATS), default="mean", help="frame time statistic (default mean)")
    s.add_argument("--x", default="oq.max_leaf_triangles", help="grid key on the x axis")
    s.add_argument("--curve", help="grid key with one curve per value (default oq.sph_depth, where swept)")
    s.add_argument("--panel", help="grid key with one panel per value (default oq.split, where swept)")
    s.add_argument("--where", action="append", default=[], metavar="KEY=VALUE",
                   help="keep only the points with this grid value (repeatable)")
    s.add_argument("--ray-types", type=lambda t: [x for x in t.split(",") if x], default=["primary", "shadow"],
                   help="comma-separated (default primary,shadow)")
    s.add_argument("--reference", metavar="METHOD",
                   help="also draw this method's mean frame time as a dashed line (e.g. embree-packet16)")
    r = sub.add_parser("run", help="per-frame cast time and queries of one run")
    r.add_argument("run", metavar="RUN_DIR")
    for p in (s, r):
        p.add_argument("--bounce", type=parse_bounce, default=0, metavar="N|all",
                       help="bounce to plot (default 0: the thesis's figures), or all (one figure or panel each)")
        p.add_argument("--out", metavar="DIR", help="output folder (default: the input folder)")
        p.add_argument("--format", choices=("png", "pdf", "svg"), default="png")
        p.add_argument("--dpi", type=int, default=150)
        p.set_defaults(prog=p.prog)
    args = parser.parse_args(argv)
    return run_command(args.prog, lambda: plot(args))


def plot(args) -> int:
    for path in plot_sweep(args) if args.command == "sweep" else plot_run(args):
        print(f"wrote {path}")
    return 0
