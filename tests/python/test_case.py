"""gridsph.Case: from a file, TOML text and a dict; keys set and read; bad input raising
InputError naming the key and the value, with the case reader's own messages."""
import os

import pytest

import gridsph
from conftest import SRC, A


def test_builtin_and_file_are_the_same_case():
    f = gridsph.Case(os.path.join(SRC, "cases", "dam_break_2d.toml"))
    b = gridsph.Case.builtin()
    assert f.name == b.name == "dam_break_2d" and f.dim == 2
    assert f.toml() == b.toml()


def test_string_and_dict_read_alike():
    text = gridsph.Case.builtin().toml()
    s = gridsph.Case(text)
    d = gridsph.Case(s.to_dict())
    assert s.toml() == d.toml() == text
    assert gridsph.Case.from_string(text, "mine").toml() == text


def test_set_and_get_every_kind_of_key():
    c = gridsph.Case.builtin()
    c["physics.alpha"] = 0.1
    c["run.precision"] = "grid"
    c["physics.gravity"] = [0.0, -9.0]
    c["physics.wall_viscosity"] = True
    c["time.frame_every"] = 2
    c["fluid[0].max"] = [A, 1.5 * A]
    assert c["physics.alpha"] == 0.1 and c["run.precision"] == "grid"
    assert c["physics.gravity"] == [0.0, -9.0] and c["physics.wall_viscosity"] is True
    assert c["time.frame_every"] == 2 and c["fluid[0].max"] == [A, 1.5 * A]
    assert c.overrides[0] == "physics.alpha=0.1"
    # A copy is independent.
    d = c.copy()
    d["physics.alpha"] = 0.2
    assert c["physics.alpha"] == 0.1


def test_bad_value_raises_input_error_naming_key_and_value():
    c = gridsph.Case.builtin()
    with pytest.raises(gridsph.InputError) as e:
        c["physics.alpha"] = -1
    assert e.value.key == "physics.alpha" and e.value.value == "-1"
    assert "physics.alpha = -1: must be >= 0" in str(e.value)
    assert isinstance(e.value, ValueError)
    assert c["physics.alpha"] == 1.0 and c.overrides == []  # unchanged


def test_unknown_key_suggests_the_near_one():
    c = gridsph.Case.builtin()
    with pytest.raises(gridsph.InputError, match="did you mean 'physics.alpha'"):
        c["physics.alhpa"] = 1
    with pytest.raises(gridsph.InputError, match="no such key"):
        c["physics.nothing"]


def test_bad_choice_and_bad_type():
    c = gridsph.Case.builtin()
    with pytest.raises(gridsph.InputError) as e:
        c["run.precision"] = "quad"
    assert e.value.key == "run.precision" and "quad" in e.value.value
    with pytest.raises(gridsph.InputError):
        c["resolution.dx"] = "fine"
    with pytest.raises(gridsph.InputError, match="no TOML form"):
        c["physics.alpha"] = {1: 2}


def test_bad_sources():
    with pytest.raises(gridsph.InputError, match="cannot open the case file"):
        gridsph.Case("/nonexistent/case.toml")
    with pytest.raises(gridsph.InputError) as e:
        gridsph.Case("[case\nname = 1\n")
    assert e.value.file == "<string>" and e.value.line == 1
    d = gridsph.Case.builtin().to_dict()
    d["resolution"]["dx"] = -1.0
    with pytest.raises(gridsph.InputError) as e:
        gridsph.Case(d)
    assert e.value.key == "resolution.dx" and e.value.value == "-1.0" and e.value.file == "<dict>"
    with pytest.raises(gridsph.InputError, match="domain"):
        gridsph.Case({"case": {"name": "x", "dimension": 2}, "resolution": {"dx": 0.01}})
    with pytest.raises(TypeError):
        gridsph.Case(42)


def test_simulation_options_are_validated(tiny):
    with pytest.raises(gridsph.InputError, match="run.precision"):
        gridsph.Simulation(tiny, precision="quad")
    with pytest.raises(gridsph.InputError, match="run.backend"):
        gridsph.Simulation(tiny, backend="opencl")
    with pytest.raises(gridsph.InputError, match="threads"):
        gridsph.Simulation(tiny, threads="many")
    sim = gridsph.Simulation(tiny)
    with pytest.raises(gridsph.InputError, match="step"):
        sim.step(-1)
    with pytest.raises(gridsph.InputError, match="beyond the case's time.t_end"):
        sim.run(t_end=1.0)
    with pytest.raises(gridsph.InputError, match="every"):
        sim.run(every=0)


def test_cuda_without_a_device_is_backend_unavailable(tiny):
    try:
        sim = gridsph.Simulation(tiny, backend="cuda")
    except gridsph.BackendUnavailable as e:
        assert "cuda" in str(e).lower()
        return
    assert sim.backend == "cuda"  # a build with the CUDA backend, on a machine with a device


def test_existing_folder_is_refused(tiny, tmp_path):
    gridsph.Simulation(tiny, out=tmp_path / "x").run()
    with pytest.raises(gridsph.InputError) as e:
        gridsph.Simulation(tiny, out=tmp_path / "x")
    assert e.value.key == "--out" and "--overwrite" in str(e.value)
    gridsph.Simulation(tiny, out=tmp_path / "x", overwrite=True).run()
