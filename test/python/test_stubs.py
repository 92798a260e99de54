"""The type stubs (python/arbiter/_arbiter.pyi) stay in step with the module: every name and every
public method the module defines is declared, and the stub file parses."""

import ast
from pathlib import Path

import arbiter
from arbiter import _arbiter


def stub_tree():
    return ast.parse((Path(arbiter.__file__).parent / "_arbiter.pyi").read_text())


def test_every_name_of_the_module_is_in_the_stubs():
    tree = stub_tree()
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    public = {name for name in dir(_arbiter) if not name.startswith("__")}
    assert public - declared == set()


def test_every_method_of_the_classes_is_in_the_stubs():
    tree = stub_tree()
    for node in tree.body:
        if not isinstance(node, ast.ClassDef) or not hasattr(_arbiter, node.name):
            continue
        cls = getattr(_arbiter, node.name)
        declared = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        declared |= {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        inherited = {name for base in cls.__mro__[1:] for name in vars(base)}
        own = {name for name in vars(cls) if not name.startswith("_")} - inherited
        assert own - declared == set(), node.name


def test_the_package_is_typed():
    assert (Path(arbiter.__file__).parent / "py.typed").exists()
