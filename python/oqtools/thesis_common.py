"""What the thesis's tables share (oqtools thesis, python/oqtools/thesis.py, and its Aila-Laine table,
python/oqtools/aila_laine.py): where a scene is, the sweeps' rows and run.json, the hardware, the
Embree tracers' and the GL kernels' labels, and the LaTeX of a table."""
from __future__ import annotations

import csv
import pathlib
import tomllib

from .common import ToolError, obj, safe_name, scenes_dir
from .runs import embree_packets, gl_description, packet_emulation, read_meta

EMBREE_LABELS = {"embree-single": "Embree 3, single rays (rtcIntersect1)",
                 "embree-packet4": "Embree 3, 4-wide packets (rtcIntersect4)",
                 "embree-packet8": "Embree 3, 8-wide packets (rtcIntersect8)",
                 "embree-packet16": "Embree 3, 16-wide packets (rtcIntersect16)"}
# Aila and Laine's traversal kernels as GLSL compute shaders (reference/gl_kernels/): they run on the
# GL device and clock of the OQ method, so they, not the Embree tracers, give the thesis's kind of
# ratio (its OQ method against Aila and Laine's CUDA kernels on one GTX 470).
GL_KERNEL_LABELS = {"gl-while-while": "While-while kernel, GLSL compute (this build, same GL device as OQ)",
                    "gl-speculative-while-while":
                        "Speculative while-while kernel, GLSL compute (this build, same GL device as OQ)"}


class ThesisError(ToolError):
    """Bad arguments or input: one line, exit status 2."""


def scene_missing(config: pathlib.Path | None, scenes_arg: str | None) -> str | None:
    """Why the scene of `config` cannot run here (None when it can)."""
    if config is None:
        return "not available here (no config; add one with --scene NAME=CONFIG)"
    if not config.is_file():
        return f"{config}: no such config"
    try:
        path = tomllib.loads(config.read_text()).get("scene", {}).get("path", "builtin:default-room")
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise ThesisError(f"{config}: {e}") from None
    if path.startswith("builtin:"):
        return None
    if path.startswith("scenes:"):
        # Where oqbench looks "scenes:" up: --scenes, $OQBENCH_SCENES, ../shared/scenes.
        rel, folder = path[len("scenes:"):], scenes_dir(scenes_arg)
        return None if (folder / rel).is_file() else f"{rel} not found in {folder}"
    return None if (config.parent / path).is_file() else f"{config.parent / path}: no such scene file"


def slug(name: str) -> str:
    return safe_name(name.lower().replace(" ", "-"))


def read_sweep_csv(sweep_dir: pathlib.Path) -> list[dict]:
    path = sweep_dir / "sweep.csv"
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("cast_ms_mean", "mrays_s", "rays_per_frame", "min_hit_agreement", "min_shadow_agreement"):
            r[k] = float(r[k]) if r.get(k) not in (None, "") else None
        for k in ("width", "height", "frames", "bounce"):
            r[k] = int(float(r[k])) if r.get(k) not in (None, "") else 0
    return [r for r in rows if r["bounce"] == 0 and r.get("clock") != "none"]


def first_run_json(sweep_dir: pathlib.Path) -> dict:
    """The run.json of the sweep's first point that has a readable one ({} when none has)."""
    return next(filter(None, (read_meta(p.parent) for p in sorted(sweep_dir.glob("*/run.json")))), {})


def point_run_json(sweep_dir: pathlib.Path, row: dict) -> dict:
    """The run.json of the sweep point a sweep.csv row came from ({} when unreadable)."""
    return read_meta(sweep_dir / row.get("point", "")) or {}


def embree_label(meta: dict, method: str) -> str:
    """The table's name of an Embree tracer; where run.json says its packet width had no native
    kernel on the device that ran it, with how it ran ("..., emulated as 2 x 8-wide (avx2)"): a row
    that says 16-wide packets on a machine that cast them as two 8-wide halves would mislead. Runs
    written before those fields get the plain name."""
    label = EMBREE_LABELS.get(method, method)
    emulation = packet_emulation(meta, method)
    if not emulation:
        return label
    isa = obj(meta.get("libraries")).get("embree_isa_used")
    text = emulation.text().removesuffix(" packets")
    return f"{label}, {text}" + (f" ({isa})" if isa else "")


def embree_device(meta: dict, method: str) -> dict:
    """The CSV's embree_isa and embree_packets cells of an Embree row (empty for older runs)."""
    return {"embree_isa": obj(meta.get("libraries")).get("embree_isa_used") or "",
            "embree_packets": embree_packets(meta, method) or ""}


def hardware(meta: dict, gl: bool) -> str:
    cpu = (meta.get("machine") or {}).get("cpu_model", "?")
    threads = (meta.get("machine") or {}).get("hardware_threads")
    year = (meta.get("started_utc") or "????")[:4]
    text = f"{cpu}, {threads} threads" if threads else cpu
    if gl:
        desc = gl_description(meta) or {}
        text = f"{desc.get('gl_renderer', 'GL ?')} on {text}"
    return f"{text}, {year}"


def short_hardware(text: str) -> str:
    """The table's Hardware cell: the renderer or CPU's first words and the year (the full text is in
    the CSV and the caption)."""
    head, _, year = text.rpartition(", ")
    if " on " in head:  # "<GL renderer> on <CPU>, N threads"
        head = head.split(" on ")[0].split(" (")[0]
    else:
        head = head.split(", ")[0].replace("(R)", "").replace(" Processor", "").replace("GeForce ", "")
    return f"{head} ({year})"


# A table cell: empty for a missing value, a number in `spec`, anything else as text.
def cell(v, spec: str = "") -> str:
    if v is None or v == "":
        return ""
    return format(v, spec) if spec and isinstance(v, (int, float)) else str(v)


LATEX_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "#": r"\#", "_": r"\_", "$": r"\$",
                 "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\^{}"}


def latex_escape(text: str) -> str:
    return "".join(LATEX_SPECIAL.get(ch, ch) for ch in text)


def latex_table(head: list[str], body: list[list[str]], title: str, label: str) -> str:
    align = "ll" + "p{4.2cm}" + "p{4.8cm}" + "r" * (len(head) - 4)
    lines = [r"\begin{table}[!htbp]", r"\centering", r"\scriptsize", r"\begin{tabular}{" + align + "}", r"\toprule",
             " & ".join(latex_escape(h) for h in head) + r" \\", r"\midrule"]
    previous = None
    for row in body:
        if previous is not None and row[0] != previous:
            lines.append(r"\midrule")
        cells = [latex_escape(c) for c in row]
        if row[0] == previous:
            cells[0] = ""
        previous = row[0]
        lines.append(" & ".join(cells) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", r"\caption{" + latex_escape(title) + "}", r"\label{" + label + "}",
              r"\end{table}", ""]
    return "\n".join(lines)
