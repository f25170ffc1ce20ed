"""The house rules that a linter does not check (issue 21): every runtime module states its public names in
``__all__``, and every function and class it defines at top level without a leading underscore is among them;
no module uses another module's private name."""

import ast
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MODULES = sorted(p for p in (ROOT / "hpmodel").rglob("*.py") if p.name != "__main__.py" and "generated" not in p.parts)


def _name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@pytest.mark.parametrize("path", MODULES, ids=_name)
def test_every_module_lists_its_public_names(path):
    tree = ast.parse(path.read_text())
    defined = [
        n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef)) and not n.name.startswith("_")
    ]
    module = importlib.import_module(_name(path))
    if not defined and not hasattr(module, "__all__"):
        return  # a package of subpackages, or a module of private helpers only
    listed = module.__all__
    assert [n for n in listed if not hasattr(module, n)] == []  # every listed name exists
    assert [n for n in defined if n not in listed] == []  # every public function and class is listed


def test_no_module_uses_another_modules_private_name():
    # ``module._name`` where ``module`` is one of hpmodel's or derive's own modules (imported under its name)
    own = {p.stem for p in MODULES} | {p.stem for p in (ROOT / "derive").glob("*.py")} | {"hm", "hc"}
    pattern = re.compile(r"\b(" + "|".join(sorted(own)) + r")\._[a-z]\w*")
    uses = [
        f"{p.relative_to(ROOT)}:{i}: {m.group(0)}"
        for p in [*MODULES, *(ROOT / "derive").glob("*.py")]
        for i, line in enumerate(p.read_text().splitlines(), 1)
        if not line.lstrip().startswith("#")
        for m in pattern.finditer(line.split("#")[0])
        if "`" not in line  # a docstring's reference (:func:`module._name`) is not a use
    ]
    assert uses == []


def _unannotated(body: list[ast.stmt], where: str) -> list[str]:
    """The public functions and methods of ``body`` (and of its public classes) with a parameter (not
    ``self``/``cls``) or a return without an annotation, as ``where:line name [parameters]``."""
    out = []
    for node in body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            a = node.args
            given = [*a.posonlyargs, *a.args, *a.kwonlyargs, *filter(None, (a.vararg, a.kwarg))]
            missing = [p.arg for p in given if p.arg not in ("self", "cls") and p.annotation is None]
            if missing or node.returns is None:
                out.append(f"{where}:{node.lineno} {node.name} {missing}{'' if node.returns else ' no return'}")
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            out += _unannotated(node.body, where)
    return out


def test_the_public_api_is_annotated():
    # every public function and method of the runtime package: each parameter (*args and **kwargs too) and
    # its return (issue 21)
    missing = [m for p in MODULES for m in _unannotated(ast.parse(p.read_text()).body, str(p.relative_to(ROOT)))]
    assert missing == []
