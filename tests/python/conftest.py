"""Shared pieces of the Python module's tests (pytest, run by ctest with PYTHONPATH=<build>/python,
GRIDSPH_BIN and GRIDSPH_SOURCE_DIR set)."""
import os

import pytest

import gridsph

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
SRC = os.path.abspath(os.environ.get("GRIDSPH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")))
A = 0.05715  # the dam break's length scale


def tiny_case(t_end=0.02):
    """The built-in dam break at dx = a/16 (512 fluid particles): a run of t_end takes milliseconds."""
    c = gridsph.Case.builtin()
    c["resolution.dx"] = A / 16
    c["time.t_end"] = t_end
    c["time.output_interval"] = 0.005
    c["run.threads"] = 1
    return c


@pytest.fixture
def tiny():
    return tiny_case()
