"""The sailtraj.study package's layout: each module imports only the modules before it (task <-
spec <- results_file <- summary <- dask_runner <- cli), the package re-exports their public
names, and importing it does not import Dask (only running a study does)."""
import ast
import pathlib
import subprocess
import sys

from sailtraj import study as st

ORDER = ["task", "spec", "results_file", "summary", "dask_runner", "cli"]


def test_each_module_imports_only_the_modules_before_it():
    folder = pathlib.Path(st.__file__).parent
    for i, name in enumerate(ORDER):
        tree = ast.parse((folder / f"{name}.py").read_text())
        assert ast.get_docstring(tree), f"{name}.py has no docstring"
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                assert node.module in ORDER[:i], f"{name}.py imports .{node.module}"


def test_the_package_re_exports_the_public_functions_and_classes_of_its_modules():
    defined = {}
    for name in ORDER:
        module = getattr(st, name)
        for attr, value in vars(module).items():
            if not attr.startswith("_") and getattr(value, "__module__", None) == module.__name__:
                defined[attr] = value
    assert set(defined) <= set(st.__all__)
    for attr, value in defined.items():
        assert getattr(st, attr) is value, attr
    for attr in st.__all__:
        assert hasattr(st, attr), attr


def test_importing_the_package_does_not_import_dask():
    code = "import sys, sailtraj.study; print('distributed' in sys.modules, 'dask' in sys.modules)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.split() == ["False", "False"], r.stderr
