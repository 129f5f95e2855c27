"""The harness's embree-packet16 against the bare Embree loop, on the same rays, in one run.

    oqtools embree-overhead [CONFIG] [--frames N] [--pairs K] [--set KEY=VALUE ...] [--oqbench PATH]
                            [--scenes DIR] [--work DIR] [--json FILE]

It alternates K times: `oqbench embree-loop CONFIG --frames N` (the bare loop: rtcIntersect16 over
the same camera rays, 16x16 tiles, coherent flag, robust scene, nothing else in between), then
`oqbench run CONFIG` with only embree-packet16 on primary rays for the same N frames. From each it
takes the cast time of every frame but the first (the first frame of a process pays thread start-up
and cold caches in both), and prints the best and the median MRays/s of each and their ratios,
harness / bare (the harness should reach >= 0.95 on both), per pair and over all frames, and the median of
the pairs' ratios (robust where the machine's load changes between pairs). It also checks that both hit the same number
of rays in every frame: the same rays. `--json` writes the figures. Standard library only.
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

from .common import default_oqbench


def bare_loop(oqbench: str, config: list[str], frames: int, sets: list[str], scenes: list[str]) -> list[dict]:
    cmd = [oqbench, "embree-loop", *config, "--frames", str(frames), *sets, *scenes]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [{"frame": int(r["frame"]), "ms": float(r["cast_ms"]), "hits": int(r["hits"])}
            for r in csv.DictReader(io.StringIO(out))]


def harness(oqbench: str, config: list[str], frames: int, sets: list[str], scenes: list[str],
            out: pathlib.Path) -> list[dict]:
    cmd = [oqbench, *(["run", *config] if config else []), "--out", str(out), "--quiet", *sets, *scenes,
           "--set", 'run.methods=["embree-packet16"]', "--set", 'run.ray_types=["primary"]',
           "--set", f"camera.frames={frames}", "--set", "run.images=false"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    with open(out / "frames.csv", newline="") as f:
        return [{"frame": int(r["frame"]), "ms": float(r["cast_ms"]), "hits": int(r["hits"]), "rays": int(r["rays"])}
                for r in csv.DictReader(f) if r["method"] == "embree-packet16" and r["ray_type"] == "primary"]


def mrays(rows: list[dict], rays: int) -> list[float]:
    return [rays / (r["ms"] * 1e3) for r in rows if r["frame"] > 0]


def main(argv: list[str] | None = None, prog: str = "oqtools embree-overhead") -> int:
    ap = argparse.ArgumentParser(prog=prog, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("config", nargs="?", help="config file (default: the embedded default scene)")
    ap.add_argument("--frames", type=int, default=12, help="frames per run (default 12; the first is left out)")
    ap.add_argument("--pairs", type=int, default=3, help="bare/harness runs in turn (default 3)")
    ap.add_argument("--set", action="append", default=[], help="config override, as for oqbench (repeatable)")
    ap.add_argument("--oqbench", default=default_oqbench())
    ap.add_argument("--scenes", help="scene folder, as for oqbench")
    ap.add_argument("--work", help="folder for the harness runs (default: a temporary one)")
    ap.add_argument("--json", help="write the figures here")
    a = ap.parse_args(argv)
    if a.frames < 2 or a.pairs < 1:
        ap.error("--frames must be at least 2 and --pairs at least 1")
    config = [a.config] if a.config else []
    sets = [x for s in a.set for x in ("--set", s)]
    scenes = ["--scenes", a.scenes] if a.scenes else []
    work = pathlib.Path(a.work or tempfile.mkdtemp(prefix="embree-overhead-"))
    bare, wrapped, pairs = [], [], []
    for k in range(a.pairs):
        b = bare_loop(a.oqbench, config, a.frames, sets, scenes)
        h = harness(a.oqbench, config, a.frames, sets, scenes, work / f"harness-{k}")
        if [r["hits"] for r in b] != [r["hits"] for r in h]:
            print(f"{prog}: pair {k}: the bare loop and the harness hit different numbers of rays "
                  f"({[r['hits'] for r in b]} against {[r['hits'] for r in h]}): not the same rays", file=sys.stderr)
            return 1
        rays = h[0]["rays"]
        mb, mh = mrays(b, rays), mrays(h, rays)
        bare += mb
        wrapped += mh
        pairs.append({"bare_best": max(mb), "bare_median": statistics.median(mb),
                      "harness_best": max(mh), "harness_median": statistics.median(mh)})
    res = figures(pairs, bare, wrapped, a.frames, rays)
    report(res, len(bare))
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(res, indent=1) + "\n")
    return 0


def figures(pairs: list[dict], bare: list[float], wrapped: list[float], frames: int, rays: int) -> dict:
    """Best and median MRays/s over all frames, each pair's ratios, and the median of the pairs'."""
    res = {"pairs": pairs, "frames": frames, "rays_per_frame": rays,
           "bare_best": max(bare), "bare_median": statistics.median(bare),
           "harness_best": max(wrapped), "harness_median": statistics.median(wrapped)}
    res["ratio_best"] = res["harness_best"] / res["bare_best"]
    res["ratio_median"] = res["harness_median"] / res["bare_median"]
    for p in pairs:
        p["ratio_best"] = p["harness_best"] / p["bare_best"]
        p["ratio_median"] = p["harness_median"] / p["bare_median"]
    # A shared machine's load changes between runs more than within a pair run back to back: the
    # median of the pairs' own ratios is the robust figure.
    res["pair_ratio_best"] = statistics.median(p["ratio_best"] for p in pairs)
    res["pair_ratio_median"] = statistics.median(p["ratio_median"] for p in pairs)
    return res


def report(res: dict, frames: int) -> None:
    print(f"{'run':<8} {'bare best':>10} {'median':>8} {'harness best':>13} {'median':>8}   (MRays/s)"
          f"  {'ratio best':>10} {'median':>7}")
    for k, p in enumerate(res["pairs"]):
        print(f"{k:<8} {p['bare_best']:>10.2f} {p['bare_median']:>8.2f} {p['harness_best']:>13.2f} "
              f"{p['harness_median']:>8.2f}              {p['ratio_best']:>10.3f} {p['ratio_median']:>7.3f}")
    print(f"{'all':<8} {res['bare_best']:>10.2f} {res['bare_median']:>8.2f} {res['harness_best']:>13.2f} "
          f"{res['harness_median']:>8.2f}")
    print(f"harness / bare: best {res['ratio_best']:.3f}, median {res['ratio_median']:.3f} "
          f"({frames} frames each, first frame of each run left out; {res['rays_per_frame']} rays a frame)")
    print(f"median of the pairs' ratios: best {res['pair_ratio_best']:.3f}, median {res['pair_ratio_median']:.3f}")
