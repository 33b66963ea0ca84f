"""gridsph from Python: cases, simulations stepped from a script, particles and gauges as NumPy.

    import gridsph
    case = gridsph.Case.builtin()              # the 2D dam break; or Case("my.toml"), Case({...})
    case["physics.alpha"] = 0.05               # checked as `gridsph run --set` checks it
    sim = gridsph.Simulation(case, precision="grid", out=None)
    sim.run()                                  # to the case's time.t_end
    print(sim.time, sim.steps, sim.gauges()["Z/H"][-1])

The C++ core is the program's own (src/case, src/run): a case run here and through `gridsph run`
gives bit-identical output folders.
"""
import math
import os

import numpy as np

if os.environ.get("GRIDSPH_PYTHON_DEVICE") == "emulated":
    # A test configuration (python/CMakeLists.txt): the cuda backend on the emulated device.
    from ._gridsph_emulated import BackendUnavailable, CaseCore, InputError, SimCore, __version__
else:
    from ._gridsph import BackendUnavailable, CaseCore, InputError, SimCore, __version__

__all__ = ["Case", "Simulation", "InputError", "SimulationError", "BackendUnavailable", "__version__"]


class SimulationError(RuntimeError):
    """The simulation itself failed (instability, too many particles lost); the message says
    at which step and time, as the program's exit-3 line does."""


# ---- TOML text of Python values ----------------------------------------------------------------

def _toml_value(v, key):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)  # the shortest text that reads back to the same double
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(e, key) for e in v) + "]"
    raise InputError(f"<python>: {key} = {v!r}: a value of type {type(v).__name__} has no TOML form "
                     "(give a bool, int, float, str or a list of them)")


def _is_table_array(v):
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(e, dict) for e in v)


def _toml_text(d, prefix=""):
    """A dict of the case's sections as TOML: scalars and lists first, then [tables] and [[arrays of tables]]."""
    lines, later = [], []
    for k, v in d.items():
        if not isinstance(k, str):
            raise InputError(f"<dict>: {k!r}: keys must be strings")
        path = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            later.append(f"\n[{path}]\n" + _toml_text(v, path))
        elif _is_table_array(v):
            for e in v:
                later.append(f"\n[[{path}]]\n" + _toml_text(e, path))
        else:
            lines.append(f"{k} = {_toml_value(v, path)}")
    return "\n".join(lines) + ("\n" if lines else "") + "".join(later)


# ---- Case ---------------------------------------------------------------------------------------

class Case:
    """A validated case. Case(source) takes a path to a TOML file, TOML text, or a dict of its
    sections ({"resolution": {"dx": 0.01}, ...}, as the file would hold them); Case.builtin() is
    the program's built-in 2D dam break.

    case["section.key"] = value sets any key (dotted, with indices: "fluid[0].max") through the
    same path as `gridsph run --set KEY=VALUE`: the whole case is validated again, and a value it
    refuses raises InputError naming the key and the value, leaving the case unchanged.
    case["section.key"] reads the resolved value (defaults included)."""

    def __init__(self, source):
        if isinstance(source, CaseCore):
            self._core = source
        elif isinstance(source, dict):
            self._core = CaseCore.from_text(_toml_text(source), "<dict>")
        elif isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source
                                                  and source.endswith(".toml")):
            self._core = CaseCore.from_file(os.fspath(source))
        elif isinstance(source, str):
            self._core = CaseCore.from_text(source, "<string>")
        else:
            raise TypeError(f"Case() takes a path, TOML text or a dict, not {type(source).__name__}")

    @classmethod
    def builtin(cls):
        """The built-in 2D dam break (what `gridsph run` runs without a case file)."""
        return cls(CaseCore.builtin())

    @classmethod
    def from_string(cls, text, source="<string>"):
        """A case from TOML text; `source` names it in error messages."""
        return cls(CaseCore.from_text(text, source))

    def __setitem__(self, key, value):
        self._core.set(f"{key}={_toml_value(value, key)}")

    def __getitem__(self, key):
        return self._core.get(key)

    def set(self, **_):
        raise TypeError("use case['section.key'] = value")

    def copy(self):
        """An independent copy (keys set on it later leave this one unchanged)."""
        return Case(self._core.copy())

    def to_dict(self):
        """The resolved case (every key with its value) as nested dicts and lists."""
        return self._core.resolved()

    def toml(self):
        """The resolved case as TOML text (the case.toml of a run folder)."""
        return self._core.toml()

    @property
    def name(self):
        return self._core.name

    @property
    def dim(self):
        return self._core.dim

    @property
    def overrides(self):
        """The keys set since the case was read, as `--set` items."""
        return list(self._core.sets)

    def __repr__(self):
        return f"<gridsph.Case {self.name!r} from {self._core.source}, {len(self._core.sets)} keys set>"


# ---- Simulation ---------------------------------------------------------------------------------

def _options(precision, backend, threads):
    extra = []
    if precision is not None:
        extra.append(f"run.precision={_toml_value(str(precision), 'run.precision')}")
    if backend is not None:
        extra.append(f"run.backend={_toml_value(str(backend), 'run.backend')}")
    if threads is not None:
        if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)):
            raise InputError(f"<python>: threads = {threads!r}: must be an integer (0: all cores)")
        extra.append(f"run.threads={int(threads)}")
    return extra


class Simulation:
    """One run of a case, stepped from Python.

    Simulation(case, precision=None, backend=None, threads=None, out=None, overwrite=False):
    precision, backend and threads override run.precision, run.backend and run.threads (as the
    program's -p, -b, -j do). out=None writes nothing (gauges and measures are kept in memory);
    out=DIR writes the same folder as `gridsph run --out DIR` (frames, gauges.csv, measure/,
    checkpoint.bin, run.json when the run ends).

    The GIL is released while the simulation steps, so other Python threads run meanwhile.
    Ctrl-C stops between two steps and raises KeyboardInterrupt with the state intact: call
    step() or run() again to go on (bit for bit as if uninterrupted), or checkpoint() it (with
    out=DIR its checkpoint.bin is written at once, for Simulation.resume or `gridsph run --resume`).
    """

    def __init__(self, case, precision=None, backend=None, threads=None, out=None, overwrite=False,
                 _resume_from=""):
        if not isinstance(case, Case):
            case = Case(case)
        self.case = case.copy()
        self._core = SimCore(self.case._core, _options(precision, backend, threads),
                             "" if out is None else os.fspath(out), bool(overwrite), _resume_from)

    @classmethod
    def resume(cls, path, case=None, out=None, precision=None, backend=None, threads=None, overwrite=False):
        """A simulation restored from a checkpoint file (Simulation.checkpoint, or a run folder's
        checkpoint.bin), continuing bit for bit. case: the case it was run with; None reads the
        case.toml beside the checkpoint (a run folder has one). out=DIR continues that folder's
        files (as `gridsph run --resume DIR`; it must be the run's folder). precision must be the
        checkpoint's (an InputError says which it is); backend and threads may differ."""
        path = os.fspath(path)
        if case is None:
            stored = os.path.join(os.path.dirname(os.path.abspath(path)), "case.toml")
            if not os.path.exists(stored):
                raise InputError(f"{path}: no case.toml beside the checkpoint: give case=")
            case = Case(stored)
        return cls(case, precision=precision, backend=backend, threads=threads, out=out, overwrite=overwrite,
                   _resume_from=path)

    def _check_result(self):
        r = self._core.result()
        if r["status"] == "failed":
            raise SimulationError(r["message"])

    def step(self, n=1):
        """Advances n time steps (fewer if the run reaches its end). Returns the steps taken."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise InputError(f"<python>: step(n) n = {n!r}: must be an integer >= 0")
        done = self._core.advance(max_steps=int(n))
        self._check_result()
        return done

    def run(self, t_end=None, every=None, callback=None):
        """Runs until time t_end (None: the case's time.t_end, where the run ends: its last
        outputs and run.json are written). Output times are landed on exactly; an earlier t_end
        stops at the first step at or after it. callback(sim) is called every `every` steps
        (default 1 when a callback is given) and once at the end; it returning False stops the run.
        Returns the steps taken."""
        t_end = math.inf if t_end is None else float(t_end)
        if t_end != math.inf and t_end > self._core.t_end:
            raise InputError(f"<python>: run(t_end) t_end = {t_end!r}: beyond the case's time.t_end = "
                             f"{self._core.t_end!r} (set case['time.t_end'] before creating the Simulation)")
        if every is not None and (isinstance(every, bool) or not isinstance(every, (int, np.integer)) or every < 1):
            raise InputError(f"<python>: run(every) every = {every!r}: must be an integer >= 1 (steps)")
        chunk = int(every) if every is not None else (1 if callback is not None else None)
        done = 0
        while True:
            if chunk is None:
                done += self._core.advance(t_end=t_end)
            else:
                done += self._core.advance(max_steps=chunk, t_end=t_end)
            self._check_result()
            finished = self._core.ended or (t_end < self._core.t_end and self._core.time >= t_end)
            if callback is not None and callback(self) is False:
                break
            if finished or chunk is None:
                break
        return done

    def _initial(self, name, a):
        if self._core.passes > 0 or self._core.steps > 0:
            raise InputError(f"<python>: {name}: initial conditions are set before the first step of a new run")
        if not isinstance(a, np.ndarray):
            a = np.asarray(a, dtype=np.float64)
        want = (self._core.n_fluid, self.case.dim)
        if a.dtype != np.float64:
            raise InputError(f"<python>: {name} dtype = {a.dtype}: must be float64 (an array of shape {want})")
        if a.shape != want:
            raise InputError(f"<python>: {name} shape = {a.shape}: must be (n_fluid, dim) = {want}")
        if not np.isfinite(a).all():
            raise InputError(f"<python>: {name}: holds values that are not finite")
        return np.ascontiguousarray(a)

    def set_positions(self, position):
        """Initial positions of the fluid particles, before the first step: a float64 array of
        shape (n_fluid, dim), in id order, absolute coordinates (as particles() gives them). The
        particles start at rho0 (the case's hydrostatic densities belong to its own layout).
        With out=DIR the folder's case.toml does not hold them: a run so started is reproduced
        by its checkpoints, not by `gridsph run` of its case."""
        self._core.set_initial(self._initial("position", position), None)

    def set_velocities(self, velocity):
        """Initial velocities of the fluid particles, before the first step: a float64 array of
        shape (n_fluid, dim), in id order."""
        self._core.set_initial(None, self._initial("velocity", velocity))

    def checkpoint(self, path):
        """Writes the exact state as a checkpoint file (the format of checkpoint.bin) to path."""
        self._core.checkpoint(os.fspath(path))

    def particles(self):
        """The particles now, fluid first then boundary, each ordered by id, as a dict of NumPy
        arrays: position and velocity (N, dim) float64 in every precision mode (absolute
        coordinates), density and pressure (N,) float64 (from the last density pass, at the time
        before the last step), id (N,) uint32, type (N,) uint8 (0 fluid, 1 boundary), and n_fluid.
        Always copies: the solvers keep particles in their own precision and cell order (a CUDA
        backend on the device), never in this layout; the arrays are yours to change."""
        return self._core.particles()

    def gauges(self):
        """The gauges (the columns of gauges.csv) measured so far, as {column: float64 array},
        one entry per output time."""
        return self._core.gauges()

    def measures(self):
        """The case's [[measure.*]] tables measured so far: {name: {column: float64 array}}."""
        return self._core.measures()

    @property
    def time(self):
        """Simulated time [s]."""
        return self._core.time

    @property
    def steps(self):
        """Time steps taken (since the start of the run, a resumed run's included)."""
        return self._core.steps

    @property
    def dt(self):
        """The last step's time step [s] (0 before the first)."""
        return self._core.dt

    @property
    def finished(self):
        """True once the run has reached the case's end (or failed)."""
        return self._core.ended

    @property
    def status(self):
        """running | completed | failed."""
        return self._core.result()["status"]

    backend = property(lambda self: self._core.backend, doc="cpu | cuda")
    precision = property(lambda self: self._core.precision, doc="the precision mode")
    threads = property(lambda self: self._core.threads, doc="OpenMP threads (0: the runtime default)")
    out = property(lambda self: self._core.out or None, doc="the output folder, or None")
    n_fluid = property(lambda self: self._core.n_fluid, doc="fluid particles now")
    n_boundary = property(lambda self: self._core.n_boundary, doc="boundary particles")

    def __repr__(self):
        return (f"<gridsph.Simulation {self.case.name!r} {self.backend}/{self.precision}: t = {self.time:.6g} s, "
                f"{self.steps} steps, {self.status}>")
