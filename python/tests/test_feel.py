"""Every public function and class of the package has a docstring, and the extension's stub
names every object the extension exports."""

import ast
import importlib
import inspect
from pathlib import Path

import ttas
from ttas import _ttas


def test_every_public_object_has_a_docstring():
    missing = []
    for name in ttas.__all__:
        obj = getattr(ttas, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            if not (obj.__doc__ or "").strip():
                missing.append(name)
            if inspect.isclass(obj):
                for m, f in vars(obj).items():
                    if not m.startswith("_") and callable(f) and not (f.__doc__ or "").strip():
                        missing.append(f"{name}.{m}")
    for mod in map(importlib.import_module, ["ttas.statics", "ttas.sweep", "ttas.sea", "ttas.vessel"]):
        for name in getattr(mod, "__all__", []):
            if not (getattr(mod, name).__doc__ or "").strip():
                missing.append(f"{mod.__name__}.{name}")
    assert not missing, missing


def test_the_stub_names_every_extension_object():
    stub = ast.parse((Path(ttas.__file__).parent / "_ttas.pyi").read_text())
    named = {n.name for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    named |= {t.id for n in stub.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    exported = {n for n in dir(_ttas) if not n.startswith("_")} | {"__version__"}
    assert exported - named == set(), exported - named
