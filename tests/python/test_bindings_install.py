"""The installed wheel: imported from site-packages (not the source tree), abi3, typed, and its
stubs name everything the compiled module exports."""

import ast
from pathlib import Path

import switchblade
from switchblade import _core

PYTHON_SOURCE = Path(__file__).resolve().parents[2] / "crates" / "sb-py" / "python"


def test_imported_from_the_installed_wheel_not_the_source_tree():
    package = Path(switchblade.__file__).resolve().parent
    assert PYTHON_SOURCE not in package.parents, package
    assert "site-packages" in package.parts
    assert Path(_core.__file__).name.endswith(".abi3.so")


def test_typed_package_with_stubs():
    package = Path(switchblade.__file__).resolve().parent
    assert (package / "py.typed").is_file()
    assert (package / "_core.pyi").is_file()


def test_version_is_the_crate_version():
    assert switchblade.__version__ == _core.__version__
    assert switchblade.__version__.count(".") == 2


def test_stubs_cover_every_public_name_of_the_compiled_module():
    package = Path(switchblade.__file__).resolve().parent
    tree = ast.parse((package / "_core.pyi").read_text())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    stubbed |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target] if isinstance(t, ast.Name)}
    exported = {n for n in dir(_core) if not n.startswith("_")}
    assert exported - stubbed == set()
    # And the package re-exports all of it.
    assert exported - set(switchblade.__all__) == set()


def test_params_class_stub_lists_every_parameter():
    package = Path(switchblade.__file__).resolve().parent
    tree = ast.parse((package / "_core.pyi").read_text())
    params = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Params")
    fields = {n.target.id for n in params.body if isinstance(n, ast.AnnAssign)}
    assert fields == set(switchblade.Params.names())
