import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent))

from fmu import FMU, REFERENCE  # noqa: E402


def pytest_sessionstart(session):
    # A missing FMU or helper is a failure of the run, not a reason to skip.
    for path in (FMU, REFERENCE):
        if not path.is_file():
            raise pytest.UsageError(f"{path} is missing: build it with `cargo run --release -p fmu-build`")
