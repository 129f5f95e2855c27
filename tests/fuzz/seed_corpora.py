#!/usr/bin/env python3
"""Writes the seed inputs of the fuzz targets into tests/fuzz/corpus/<target>/seed-*.

The seeds come from this repository only (no third-party scene data): the small test scenes of
tests/data/scene (their MTL files appended after a "%%mtl" line, the xz file as it is), the
shipped configs of configs/ (some with --set lines after "%%set"), and the Aila-Laine signatures
copied into tests/camera/aila_laine_signature_test.cpp. Run it again after changing those files;
inputs the fuzzer found and that are worth keeping are committed beside the seeds under other
names (crash-*: inputs of fixed crashes, kept as regression tests).
"""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "fuzz" / "corpus"


def write(target: str, name: str, data: bytes) -> None:
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / f"seed-{name}").write_bytes(data)


def obj_seeds() -> None:
    scenes = ROOT / "tests" / "data" / "scene"
    for obj in sorted(scenes.glob("*.obj")):
        text = obj.read_bytes()
        mtl = re.search(rb"^mtllib\s+(\S+)", text, re.M)
        if mtl and (scenes / mtl.group(1).decode()).is_file():
            mtl_text = (scenes / mtl.group(1).decode()).read_bytes()
            text = text.replace(b"mtllib " + mtl.group(1), b"mtllib s.mtl") + b"\n%%mtl\n" + mtl_text
        write("obj", obj.stem, text)
    write("obj", "small-xz", (scenes / "small.obj.xz").read_bytes())


def config_seeds() -> None:
    for cfg in sorted((ROOT / "configs").glob("*.toml")):
        write("config", cfg.stem, cfg.read_bytes())
    default = (ROOT / "configs" / "default.toml").read_bytes()
    write("config", "default-set", default + b"\n%%set\nrender.width=64\ncamera.frames=3\noq.query_wave=8\n")
    write("config", "orbit", b'[camera]\ntype = "orbit"\nframes = 4\nradius = 2.5\nheight = 0.5\n')
    write("config", "keyframes",
          b'[camera]\ntype = "keyframes"\nframes = 7\n[[camera.keyframes]]\ntime = 0\nposition = [0, 1, 3]\n'
          b'look_at = [0, 1, 0]\n[[camera.keyframes]]\ntime = 1\nposition = [1, 1, 2]\nfov = 50\n'
          b'[[camera.keyframes]]\ntime = 3\nposition = [2, 1.5, 1]\nforward = [-1, 0, -1]\n')
    sigs = signatures()[:2]
    write("config", "signature",
          f'[camera]\ntype = "signature"\nframes = 4\nsignatures = ["{sigs[0]}", "{sigs[1]}"]\n'
          f'axes = ["x", "z", "-y"]\nscale = 0.5\n'.encode())


def signatures() -> list[str]:
    test = (ROOT / "tests" / "camera" / "aila_laine_signature_test.cpp").read_text()
    return sorted(set(re.findall(r'^\s+"([/-:A-Za-z]{20,})",\s*$', test, re.M)))


def signature_seeds() -> None:
    sigs = signatures()
    for i, sig in enumerate(sigs):
        write("signature", f"{i:02d}", sig.encode())
    if sigs:
        write("signature", "quoted", b'  "' + sigs[0].encode() + b'",\n')


if __name__ == "__main__":
    obj_seeds()
    config_seeds()
    signature_seeds()
    for d in sorted(CORPUS.iterdir()):
        print(f"{d.name}: {len(list(d.iterdir()))} files")
