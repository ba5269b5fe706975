"""Running the built graspmap CLI from the Python tests: GRASPMAP_CLI (set by CTest) names it;
a test that needs it is skipped, with the reason, when it is not set."""

import os
import subprocess

import pytest


def cli_path():
    """The graspmap executable, or pytest.skip when GRASPMAP_CLI does not name one."""
    path = os.environ.get("GRASPMAP_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("GRASPMAP_CLI is not set to the built graspmap executable")
    return path


def run(*args, timeout=300):
    """`graspmap ARGS...` with stdout and stderr captured as text."""
    return subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, timeout=timeout)
