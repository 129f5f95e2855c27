"""A perceptual error of a run's images: NVIDIA's FLIP (flip-evaluator, pinned in
python/requirements.txt; Andersson et al., "FLIP: A Difference Evaluator for Alternating Images",
HPG 2020), the mean FLIP error of each method's image against the run's reference.

    oqtools images RUN_DIR [--maps]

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
import pathlib

from .common import ToolError, require, run_command
from .runs import read_meta

FIELDS = ["scene", "method", "image", "frame", "against", "flip_mean"]


class ImagesError(ToolError):
    """Bad input, or flip-evaluator, numpy or Pillow missing: one line, exit status 2."""


def _imports():
    return (require("flip_evaluator", ImagesError), require("numpy", ImagesError),
            require("PIL.Image", ImagesError))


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
        raise ImagesError(f"{run_dir}: no images/ (run it with --set run.images=true)")
    meta = read_meta(run_dir)
    if meta is None:
        raise ImagesError(f"{run_dir / 'run.json'}: cannot read it as a JSON object")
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


def main(argv: list[str] | None = None, prog: str = "oqtools images") -> int:
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", help="an oqbench --out folder run with run.images = true")
    parser.add_argument("--maps", action="store_true", help="also write the FLIP error maps (<image>-flip.png)")
    args = parser.parse_args(argv)
    return run_command(prog, lambda: images(pathlib.Path(args.run_dir), args.maps))


def images(run_dir: pathlib.Path, maps: bool) -> int:
    rows = evaluate(run_dir, maps)
    if not rows:
        raise ImagesError(f"{run_dir / 'images'}: no method image with a ground truth or reference beside it")
    write_csv(run_dir / "image_metrics.csv", rows)
    for r in rows:
        print(f"{r['scene']} {r['method']} {r['image']} frame {r['frame']} vs {r['against']}: FLIP {r['flip_mean']:.4f}")
    print(f"wrote {run_dir / 'image_metrics.csv'}")
    return 0
