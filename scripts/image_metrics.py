#!/usr/bin/env python3
"""A perceptual error of a run's images: NVIDIA's FLIP (flip-evaluator, pinned in
scripts/requirements.txt; Andersson et al., "FLIP: A Difference Evaluator for Alternating Images",
HPG 2020), the mean FLIP error of each method's image against the run's reference.

    image_metrics.py RUN_DIR [--maps]

Needs a run with `run.images = true`. Each method's Whitted image `<scene>-<method>-f<frame>.png`
is compared with `<scene>-reference-f<frame>.png` where the run has a separate reference (see
docs/output.md, "The reference"), else with truth's `<scene>-groundtruth-f<frame>.png`; the OQ
method's frame `<scene>-oq-frame-f<frame>.png` with the `-reference-direct-` / `-groundtruth-direct-`
image. Images cast at a lower resolution (render.resolution_scale) are first brought to the
reference's size with the run's reconstruction (Pillow: bilinear or nearest). FLIP's LDR mode on the
8-bit sRGB PNGs, at its default viewing conditions (67 pixels per degree). Writes
RUN_DIR/image_metrics.csv (scene, method, image, frame, against, flip_mean) and, with --maps, the
FLIP error maps (magma) as `<image>-flip.png` beside the images. FLIP's mean is 0 for identical
images and grows towards 1 with the visible difference.
"""
from __future__ import annotations

import argparse
import csv
import json
import pathlib
import sys

FIELDS = ["scene", "method", "image", "frame", "against", "flip_mean"]


class ImageMetricsError(Exception):
    """Bad input: one line, exit status 2."""


def _imports():
    try:
        import flip_evaluator
        import numpy
        from PIL import Image
    except ImportError as e:  # pragma: no cover -- depends on the environment
        raise ImageMetricsError(f"{e.name} is missing: pip install -r "
                                f"{pathlib.Path(__file__).parent / 'requirements.txt'}") from None
    return flip_evaluator, numpy, Image


def read_meta(run_dir: pathlib.Path) -> dict:
    try:
        return json.loads((run_dir / "run.json").read_text())
    except (OSError, ValueError) as e:
        raise ImageMetricsError(f"{run_dir / 'run.json'}: cannot read it ({e})") from None


def pairs(run_dir: pathlib.Path, meta: dict) -> list[dict]:
    """The (test, reference) image pairs of a run (`meta`: its run.json): {"scene", "method",
    "image", "frame", "against", "test", "reference"}."""
    images = run_dir / "images"
    scene = (meta.get("scene") or {}).get("name") or ""
    methods = list(meta.get("methods") or {})
    out = []
    for method in methods:
        for kind, infix, ref_infix in (("whitted", "", ""), ("frame", "-frame", "-direct")):
            prefix = f"{scene}-{method}{infix}-f"
            for test in sorted(images.glob(f"{prefix}*.png")):
                frame = test.stem[len(prefix):]
                if not frame.isdigit():
                    continue  # -vs-groundtruth-, -errors-, -flip images
                for against in ("reference", "groundtruth"):
                    ref = images / f"{scene}-{against}{ref_infix}-f{frame}.png"
                    if ref.is_file():
                        out.append({"scene": scene, "method": method, "image": kind, "frame": int(frame),
                                    "against": against, "test": test, "reference": ref})
                        break
    return out


def evaluate(run_dir: pathlib.Path, maps: bool = False) -> list[dict]:
    flip, np, Image = _imports()
    if not (run_dir / "images").is_dir():
        raise ImageMetricsError(f"{run_dir}: no images/ (run it with --set run.images=true)")
    meta = read_meta(run_dir)
    nearest = ((meta.get("config") or {}).get("render") or {}).get("reconstruction") == "nearest"
    rows = []
    for p in pairs(run_dir, meta):
        ref = Image.open(p["reference"]).convert("RGB")
        test = Image.open(p["test"]).convert("RGB")
        if test.size != ref.size:
            test = test.resize(ref.size, Image.NEAREST if nearest else Image.BILINEAR)
        # FLIP's LDR inputs: sRGB values in [0, 1], height x width x 3.
        r = np.asarray(ref, dtype=np.float32) / 255.0
        t = np.asarray(test, dtype=np.float32) / 255.0
        error_map, mean, _ = flip.evaluate(r, t, "LDR")
        if maps:
            Image.fromarray((np.clip(error_map, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)).save(
                p["test"].with_name(p["test"].stem + "-flip.png"))
        rows.append({k: p[k] for k in ("scene", "method", "image", "frame", "against")} | {"flip_mean": float(mean)})
    return rows


def write_csv(path: pathlib.Path, rows: list[dict]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({**r, "flip_mean": f"{r['flip_mean']:.6g}"})


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="image_metrics.py", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", help="an oqbench --out folder run with run.images = true")
    parser.add_argument("--maps", action="store_true", help="also write the FLIP error maps (<image>-flip.png)")
    args = parser.parse_args(argv)
    run_dir = pathlib.Path(args.run_dir)
    try:
        rows = evaluate(run_dir, args.maps)
        if not rows:
            raise ImageMetricsError(f"{run_dir / 'images'}: no method image with a ground truth or reference beside it")
    except ImageMetricsError as e:
        print(f"image_metrics.py: error: {e}", file=sys.stderr)
        return 2
    write_csv(run_dir / "image_metrics.csv", rows)
    for r in rows:
        print(f"{r['scene']} {r['method']} {r['image']} frame {r['frame']} vs {r['against']}: FLIP {r['flip_mean']:.4f}")
    print(f"wrote {run_dir / 'image_metrics.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
