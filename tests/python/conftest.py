"""Fixtures: the tool's binary and a helper that runs it."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def binary() -> Path:
    path = Path(os.environ.get("TISSUEGROWTH_BIN", ROOT / "target" / "release" / "tissuegrowth"))
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo build --release` (make test does)")
    return path


@pytest.fixture
def tool(binary, tmp_path):
    """Run `tissuegrowth ARGS…` in tmp_path; return the completed process."""

    def run(*args, check=True):
        proc = subprocess.run([str(binary), *map(str, args)], cwd=tmp_path, capture_output=True, text=True)
        if check and proc.returncode != 0:
            raise AssertionError(f"exit {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}")
        return proc

    return run


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """With `CI` set (`.ci/run` sets it), a test that skips fails instead: a guarantee
    whose test cannot set up its condition there is a guarantee CI never checked."""
    outcome = yield
    report = outcome.get_result()
    if os.environ.get("CI") and report.skipped and not hasattr(report, "wasxfail"):
        report.outcome = "failed"
        report.longrepr = f"skipped under CI (a test may not skip silently): {report.longrepr}"
