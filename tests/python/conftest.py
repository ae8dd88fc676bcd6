"""Shared fixtures of the binding tests: the CLI (build/bin/fgc, from $FGC_CLI) and the data.

Every binding is checked against the CLI's output on the same input (ctest sets FGC_CLI,
FGC_SOURCE_DIR and PYTHONPATH=build/python; tests/python/CMakeLists.txt).
"""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import fgc

SOURCE_DIR = pathlib.Path(os.environ.get("FGC_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
DATA = SOURCE_DIR / "data"
EF1 = str(DATA / "robots" / "ef1.yaml")
CLI = os.environ.get("FGC_CLI", str(SOURCE_DIR / "build" / "bin" / "fgc"))


class Cli:
    """Runs `fgc ARGS...`; .json() parses stdout, .error() is the one-line error message."""

    def __call__(self, *args, check=True):
        env = dict(os.environ, FGC_NO_PROGRESS="1")
        p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, env=env)
        if check and p.returncode != 0:
            raise AssertionError(f"fgc {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    def json(self, *args):
        return json.loads(self(*args).stdout)

    def error(self, *args):
        """The message of `fgc: error: MESSAGE` (the CLI must fail)."""
        p = self(*args, check=False)
        assert p.returncode != 0, p.stdout
        lines = [l for l in p.stderr.splitlines() if l.startswith("fgc: error: ")]
        assert lines, p.stderr
        return lines[0][len("fgc: error: "):]


@pytest.fixture(scope="session")
def cli():
    return Cli()


@pytest.fixture(scope="session")
def robot():
    return fgc.load_robot(EF1)


def assert_close(actual, expected, tol=1e-12, path="value"):
    """Recursive comparison of dicts / lists / numbers: |a - e| <= tol * max(1, |e|)."""
    if isinstance(expected, dict):
        for k, v in expected.items():
            assert k in actual, f"{path}: missing key {k!r}"
            assert_close(actual[k], v, tol, f"{path}.{k}")
    elif isinstance(expected, (list, tuple)) and any(
            isinstance(v, (dict, str, list)) or v is None for v in expected):
        assert len(actual) == len(expected), f"{path}: {len(actual)} != {len(expected)} items"
        for i, (a, e) in enumerate(zip(actual, expected)):
            assert_close(a, e, tol, f"{path}[{i}]")
    elif isinstance(expected, (list, tuple)) or isinstance(expected, np.ndarray):
        a = np.asarray(actual, dtype=float)
        e = np.asarray(expected, dtype=float)
        assert a.shape == e.shape, f"{path}: shape {a.shape} != {e.shape}"
        np.testing.assert_allclose(a, e, rtol=tol, atol=tol, err_msg=path, equal_nan=True)
    elif isinstance(expected, bool) or isinstance(expected, str) or expected is None:
        assert actual == expected, f"{path}: {actual!r} != {expected!r}"
    else:
        assert abs(actual - expected) <= tol * max(1.0, abs(expected)), \
            f"{path}: {actual!r} != {expected!r}"
