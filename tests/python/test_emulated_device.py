"""The CUDA backend behind the same API, on the emulated device (a build with
GRIDSPH_CUDA_EMULATION has the module _gridsph_emulated): what the cpu backend computes, to the
tolerance tests/cli/test_measures.py allows between the backends."""
import json
import os
import subprocess
import sys

import pytest

import gridsph

HERE = os.path.dirname(os.path.abspath(__file__))
EMULATED = any(f.startswith("_gridsph_emulated") for f in os.listdir(os.path.dirname(gridsph.__file__)))

SCRIPT = r"""
import json, sys
import gridsph
from conftest import tiny_case
out = {}
for backend in ("cpu", "cuda"):
    sim = gridsph.Simulation(tiny_case(t_end=0.01), backend=backend, precision=sys.argv[1])
    sim.step(10)
    sim.run()
    p = sim.particles()
    out[backend] = {"backend": sim.backend, "steps": sim.steps, "time": sim.time,
                    "gauges": {k: v.tolist() for k, v in sim.gauges().items()},
                    "n": int(p["position"].shape[0]), "x": p["position"][:, 0].tolist()}
print(json.dumps(out))
"""


@pytest.mark.skipif(not EMULATED, reason="this build has no emulated CUDA device (GRIDSPH_CUDA_EMULATION=OFF)")
@pytest.mark.parametrize("precision", ["double", "grid"])
def test_cuda_backend_on_the_emulated_device(precision):
    package_parent = os.path.dirname(os.path.dirname(os.path.abspath(gridsph.__file__)))
    env = dict(os.environ, GRIDSPH_PYTHON_DEVICE="emulated", PYTHONPATH=os.pathsep.join([package_parent, HERE]))
    r = subprocess.run([sys.executable, "-c", SCRIPT, precision], capture_output=True, text=True, env=env, cwd=HERE)
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    cpu, cuda = res["cpu"], res["cuda"]
    assert cpu["backend"] == "cpu" and cuda["backend"] == "cuda"
    assert cuda["time"] == cpu["time"] == 0.01 and cuda["n"] == cpu["n"]
    assert abs(cuda["steps"] - cpu["steps"]) <= 2
    for col, a in cpu["gauges"].items():
        b = cuda["gauges"][col]
        assert len(a) == len(b)
        for x, y in zip(a, b):
            assert (x != x and y != y) or abs(x - y) <= 1e-4 * max(1.0, abs(x)), (col, x, y)
    assert max(abs(x - y) for x, y in zip(cpu["x"], cuda["x"])) < 1e-5
