"""The package as a whole (python/oqtools): its console entry (oqtools.cli) with a subcommand and a
help text per command, `python -m oqtools`, the layers its modules import along (only downwards,
no cycle), and no function over 80 lines."""
import ast
import pathlib
import subprocess
import sys

import pytest

from conftest import CONSOLE_SCRIPT, OQTOOLS, ROOT, oqtools
from oqtools import cli

PACKAGE = ROOT / "python" / "oqtools"
# Each module's layer: a module imports the package's modules of lower layers only.
LAYERS = {
    "oqtools": 0, "oqtools.common": 0,
    "oqtools.runs": 1,
    "oqtools.points": 2, "oqtools.images": 2,
    "oqtools.slurm": 3, "oqtools.thesis_common": 3,
    "oqtools.summarize": 4, "oqtools.sweep": 4, "oqtools.aila_laine": 4, "oqtools.tradeoff": 4, "oqtools.plot": 4,
    "oqtools.embree_overhead": 4, "oqtools.perf.gate": 4, "oqtools.perf.timing": 4, "oqtools.perf.history": 4,
    "oqtools.perf.check": 4,
    "oqtools.perf": 5, "oqtools.thesis": 5,
    "oqtools.cli": 6,
    "oqtools.__main__": 7,
}


def module_name(path: pathlib.Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def package_imports(path: pathlib.Path) -> set[str]:
    """The package modules a module imports (relative imports resolved)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = package.split(".")[:len(package.split(".")) - (node.level - 1)] if node.level else []
            target = ".".join(base + ([node.module] if node.module else []))
            if not target.startswith("oqtools"):
                continue
            for alias in node.names:  # `from . import slurm` names a module; `from .common import x` does not
                found.add(f"{target}.{alias.name}" if f"{target}.{alias.name}" in LAYERS else target)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("oqtools")}
    return found


def test_the_console_script_is_installed():
    """scripts/bootstrap.sh installs the package (editable) into .venv: the tests run its script."""
    assert CONSOLE_SCRIPT.is_file(), f"{CONSOLE_SCRIPT}: not installed (run scripts/bootstrap.sh --test-deps)"
    assert OQTOOLS == [str(CONSOLE_SCRIPT)]


def test_help_lists_every_command():
    p = oqtools("--help")
    assert p.returncode == 0 and p.stdout.startswith("usage: oqtools"), p.stderr
    for name, (_, text) in cli.COMMANDS.items():
        assert name in p.stdout and text.split()[0] in p.stdout, name
    assert set(cli.COMMANDS) == {"summarize", "sweep", "thesis", "tradeoff", "perf", "plot", "images",
                                 "embree-overhead"}


@pytest.mark.parametrize("args", [[name, "--help"] for name in cli.COMMANDS]
                         + [["perf", sub, "--help"] for sub in ("gate", "time", "record", "export", "html", "check")]
                         + [["plot", sub, "--help"] for sub in ("sweep", "run")], ids=" ".join)
def test_every_command_has_its_help(args):
    p = oqtools(*args, timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith(f"usage: oqtools {' '.join(args[:-1])}"), p.stdout[:200]
    assert "options:" in p.stdout


@pytest.mark.parametrize("args,message", [
    ([], "the following arguments are required: COMMAND"),
    (["nosuch"], "argument COMMAND: invalid choice: 'nosuch'"),
    (["perf"], "the following arguments are required: COMMAND"),
    (["perf", "nosuch"], "invalid choice: 'nosuch'"),
    (["summarize"], "the following arguments are required: RUN_DIR"),
])
def test_a_missing_or_unknown_command_is_exit_2(args, message):
    p = oqtools(*args, timeout=60)
    assert p.returncode == 2 and message in p.stderr.splitlines()[-1], p.stderr


def test_python_dash_m_is_the_same_entry(tmp_path):
    p = subprocess.run([sys.executable, "-m", "oqtools", "summarize", tmp_path / "nothere"], capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 2 and p.stderr == f"oqtools summarize: error: {tmp_path}/nothere: not a run folder " \
                                            "(no such directory)\n", p.stderr


def test_the_standard_library_commands_import_no_plotting_package():
    """summarize, sweep and the perf group run where oqbench runs, with Python alone."""
    code = ("import sys, oqtools.summarize, oqtools.sweep, oqtools.perf, oqtools.thesis, oqtools.tradeoff, "
            "oqtools.plot, oqtools.images; "
            "print(sorted(m for m in ('matplotlib', 'pandas', 'numpy', 'PIL', 'flip_evaluator') if m in sys.modules))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr


def test_modules_import_only_lower_layers():
    modules = sorted(PACKAGE.rglob("*.py"))
    assert {module_name(p) for p in modules} == set(LAYERS), "a module without a layer in LAYERS"
    for path in modules:
        name = module_name(path)
        text = path.read_text()
        assert "sys.modules" not in text and "sys.path" not in text, name
        for target in package_imports(path) - {name}:
            assert LAYERS[target] < LAYERS[name], f"{name} (layer {LAYERS[name]}) imports {target} " \
                                                 f"(layer {LAYERS[target]})"
    for module, _ in cli.COMMANDS.values():  # imported by name when the command runs
        assert LAYERS[module] < LAYERS["oqtools.cli"], module


def test_no_function_is_longer_than_80_lines():
    for path in sorted(PACKAGE.rglob("*.py")) + sorted((ROOT / "tests" / "python").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                length = node.end_lineno - node.lineno + 1
                assert length <= 80, f"{path.relative_to(ROOT)}:{node.lineno}: {node.name} has {length} lines"


def test_scripts_holds_only_shell_scripts():
    assert not list((ROOT / "scripts").glob("*.py")), "the Python code lives in python/oqtools"
