"""The Python module's tests (ctest python_module and python_module_slow): the package from
the build tree (PYTHONPATH), the executable (REVISIT_EXE) and the sources (REVISIT_SOURCE)."""
import os
import pathlib
import subprocess

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: more than a few seconds (ctest label slow)")


@pytest.fixture(scope="session")
def source() -> pathlib.Path:
    return pathlib.Path(os.environ.get("REVISIT_SOURCE", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def revisit_exe() -> str:
    return os.environ.get("REVISIT_EXE", "revisit")


@pytest.fixture(scope="session")
def cli(revisit_exe, source):
    """Runs the executable in the source folder; returns the CompletedProcess."""
    def run(*args, check=True):
        r = subprocess.run([revisit_exe, *map(str, args)], cwd=source, capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"revisit {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r
    return run
