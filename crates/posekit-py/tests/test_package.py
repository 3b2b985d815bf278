"""The package itself: cheap import, docstring examples, stubs, threads."""

import ast
import doctest
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np

import posekit


def test_import_loads_neither_scipy_nor_groups():
    code = "import posekit, sys; print('scipy' in sys.modules, 'posekit._groups' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


STUBS = ["_posekit.pyi", "so3.pyi", "se3.pyi", "camera.pyi", "pgo.pyi"]


def test_docstring_examples():
    # the examples of the package's and submodules' docstrings and of every docstring of
    # the stubs run as written
    here = Path(posekit.__file__).parent
    docs = [posekit.__doc__, posekit.so3.__doc__, posekit.se3.__doc__, posekit.camera.__doc__]
    for name in STUBS:
        tree = ast.parse((here / name).read_text())
        docs.append(ast.get_docstring(tree) or "")
        docs += [
            ast.get_docstring(n) or ""
            for n in ast.walk(tree)
            if isinstance(n, (ast.ClassDef, ast.FunctionDef))
        ]
    tries = 0
    for i, text in enumerate(docs):
        test = doctest.DocTestParser().get_doctest(text, {"np": np, "R": posekit.Rotation}, f"doc{i}", None, 0)
        runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
        runner.run(test)
        assert runner.failures == 0
        tries += runner.tries
    assert tries >= 60


def test_stubs_cover_the_public_api():
    stub = Path(posekit.__file__).with_name("_posekit.pyi").read_text()
    for cls in (posekit.Rotation, posekit.Slerp, posekit.RotationSpline, posekit.RigidTransform):
        assert f"class {cls.__name__}" in stub
        for name in dir(cls):
            if not name.startswith("_"):
                assert f" {name}" in stub, f"{cls.__name__}.{name} missing from the stubs"


def test_batches_release_the_gil():
    # four threads converting large batches at once give the same results as one
    q = np.random.default_rng(3).normal(size=(200_000, 4))
    r = posekit.Rotation.from_quat(q)
    expected = r.as_euler("xyz")
    results = [None] * 4

    def work(i):
        results[i] = posekit.Rotation.from_quat(q).as_euler("xyz")

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for x in results:
        assert np.array_equal(x, expected)


def test_submodules_import_both_ways_and_stubs_cover_them():
    import importlib

    here = Path(posekit.__file__).parent
    for name in ("so3", "se3", "camera", "pgo"):
        mod = importlib.import_module(f"posekit.{name}")
        assert getattr(posekit, name) is mod
        stub = (here / f"{name}.pyi").read_text()
        for attr in mod.__all__:
            obj = getattr(mod, attr)
            kind = "class" if isinstance(obj, type) else "def"
            assert f"{kind} {attr}" in stub, f"posekit.{name}.{attr} missing from {name}.pyi"
            if isinstance(obj, type):
                for member in dir(obj):
                    if not member.startswith("_"):
                        assert f" {member}" in stub, f"{attr}.{member} missing from {name}.pyi"


def test_runs_against_the_installed_wheel():
    # run_tests.sh installs the built wheel into a fresh venv and says so: the package
    # imported must be that installed one, not the sources under python/
    import os

    venv = os.environ.get("POSEKIT_EXPECT_INSTALLED")
    if venv is None:
        import pytest

        pytest.skip("not run by run_tests.sh")
    here = Path(posekit.__file__).resolve()
    assert Path(venv).resolve() in here.parents, here
    assert "site-packages" in here.parts
    assert Path(posekit._posekit.__file__).suffix == ".so"
