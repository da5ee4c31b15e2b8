"""Shared fixtures: the CLI beside the package (for equality with `vkvol render`), a Renderer with
validation on (any message fails the session), and the process's memory as Linux reports it."""

import os

import numpy as np
import pytest

import vkvol


@pytest.fixture(scope="session")
def cli() -> str:
    path = os.environ.get("VKVOL_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("VKVOL_CLI must name the vkvol binary (tools/python.sh sets it)")
    return path


@pytest.fixture(scope="session")
def renderer():
    r = vkvol.Renderer(validate=True)
    yield r
    assert r.validation_message_count == 0, "validation layers reported messages"
    r.close()


@pytest.fixture(scope="session")
def cloud() -> np.ndarray:
    """The demo cloud at 64³ as a plain, writable numpy array (not the engine's memory)."""
    return np.array(vkvol.load("demo:cloud?n=64").array)


def memory_kib(field: str) -> int:
    """VmRSS (resident now) or VmHWM (peak since the last reset) of this process, in KiB."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError(field + " not in /proc/self/status")


def reset_peak() -> None:
    """Makes VmHWM the current RSS (Linux: writing 5 to clear_refs)."""
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
