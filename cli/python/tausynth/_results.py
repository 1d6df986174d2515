"""The results of the tausynth module: plain Python objects with numpy arrays over the JSON of the
file contract (to_dict() gives that JSON back; attribute names drop the _s of seconds)."""

import json
import os
import tempfile

import numpy as np

from . import _core
from ._problem import Controller


def _call(command, request, progress=None):
    return json.loads(_core.call(command, json.dumps(request, allow_nan=False), progress))


def _arrays(v):
    """A JSON value with every rectangular list of numbers (or of rows of numbers) as an ndarray."""
    if isinstance(v, list):
        if v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            return np.array(v, dtype=float)
        if v and all(isinstance(r, list) for r in v) and all(
                r and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in r) for r in v) \
                and len({len(r) for r in v}) == 1:
            return np.array(v, dtype=float)
        return [_arrays(x) for x in v]
    if isinstance(v, dict):
        return Record(v)
    return v


def _matrix(v):
    """A JSON matrix (array of rows) as a 2-D array; an empty one as shape (0, 0)."""
    if v is None:
        return None
    a = np.array(v, dtype=float)
    return a.reshape(len(v), -1) if a.ndim != 2 else a


def _nan(v):
    return float("nan") if v is None else float(v)


def _attr(key):
    return key[:-2] if key.endswith("_s") else key


class Record:
    """A JSON object of the contract: r.key (or r.key without its trailing _s, seconds) and
    r["key"]; numbers lists are ndarrays; to_dict() is the JSON."""

    def __init__(self, j):
        object.__setattr__(self, "_j", j)

    def __getattr__(self, name):
        j = object.__getattribute__(self, "_j")
        for k in (name, name + "_s"):
            if k in j:
                return _arrays(j[k])
        raise AttributeError(name)

    def __getitem__(self, key):
        return _arrays(self._j[key])

    def __contains__(self, key):
        return key in self._j

    def keys(self):
        return [_attr(k) for k in self._j]

    def get(self, key, default=None):
        return _arrays(self._j[key]) if key in self._j else default

    def to_dict(self):
        return json.loads(json.dumps(self._j))

    def __dir__(self):
        return sorted(set(self.keys()) | {"to_dict", "keys", "get"})

    def __repr__(self):
        return "Record(%s)" % ", ".join("%s=%s" % (_attr(k), json.dumps(v)[:60]) for k, v in self._j.items())


def _write_atomic(path, text):
    """Write text to path through a temp file in the same folder, flushed, fsync'ed and renamed, so
    that an interrupted save never leaves a partial file."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tausynth_", dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


class Design:
    """A design (or a given gain's certificate) as the design file holds it."""

    def __init__(self, file, brief, plant):
        self._file = file
        self._brief = brief
        self.plant = plant

    certified = property(lambda self: bool(self._file["certified"]), doc="the certificate passed (from the matrices)")
    K = property(lambda self: _matrix(self._file["K"]) if self._file.get("K") else None, doc="the gain, m x n")
    gamma = property(lambda self: _nan(self._file.get("gamma")))
    tau_bar = property(lambda self: _nan(self._file.get("tau_bar_s")), doc="the delay bound, s")
    method = property(lambda self: self._file["method"])
    certificate_margin = property(lambda self: _nan((self._file.get("certificate_margin") or {}).get("scaled")),
                                  doc="the margin `check --min-margin` gates on, recomputed from the matrices")
    margin = property(lambda self: Record(self._file.get("margin") or {}), doc="the solver's margin {raw, relative}")
    matrices = property(lambda self: {k: _matrix(v) for k, v in (self._file.get("certificate") or {}).items()},
                        doc="the certificate's matrices (P, Q, R, ... or piece<i>.P ...), each an ndarray")
    validation = property(lambda self: Record(self._file["validation"]) if self._file.get("validation") else None,
                          doc="the validation in the simulator: delay_margin, max_hinf_norm, stable_on_grid, passed, ...")
    conservatism = property(lambda self: Record(self._file["conservatism"]) if self._file.get("conservatism") else None,
                            doc="the gain's true figures against the certified ones")
    solver = property(lambda self: Record(self._file.get("solver") or {}), doc="backend, termination, solves, wall_s, ...")
    termination = property(lambda self: (self._file.get("solver") or {}).get("termination"))
    warnings = property(lambda self: list(self._file.get("warnings") or []))
    diagnosis = property(lambda self: self._file.get("diagnosis"))
    certificate_message = property(lambda self: self._file.get("certificate_message", ""))
    controller = property(lambda self: Controller._from_json(self._file["controller"]) if self._file.get("controller")
                          else None, doc="the controller (type, order, K or F or Ac, Bc, Cc, Dc as ndarrays, structure); "
                                         "None for a design without [controller] / [robust]")
    worst_case = property(lambda self: Record(self._file["worst_case"]) if self._file.get("worst_case") else None,
                          doc="the true worst case: plant (its label), plant_index, tau (s), norm")
    robust = property(lambda self: Record(self._file["robust"]) if self._file.get("robust") else None,
                      doc="the plant set: claim, description, vertices, proved, cells")
    cells = property(lambda self: [Record(c) for c in self._file.get("cells") or []],
                     doc="the certificate's cells of a [robust] box split by cells= (index, certified, gamma, ...)")

    def to_dict(self):
        """The design file's JSON (the keys of the file contract: tau_bar_s, certificate, ...)."""
        return json.loads(json.dumps(self._file))

    def save(self, path):
        """Write the design file (the one `tausynth design -o` writes), atomically."""
        if "plant" not in self._file:
            raise ValueError("save: this design has no plant to embed")
        _write_atomic(path, json.dumps(self._file, indent=2) + "\n")

    def __repr__(self):
        return self._brief


class CheckResult:
    """What `tausynth check` found: passed (every design passed), certificate_margin (the worst),
    failures (the reasons), designs (one Record per design)."""

    def __init__(self, j):
        self._j = j

    passed = property(lambda self: self._j["failed_count"] == 0)
    failures = property(lambda self: [d.get("reason") or d.get("status") for d in self._j["designs"]
                                      if d.get("status") == "failed"])
    designs = property(lambda self: [Record(d) for d in self._j["designs"]])

    @property
    def certificate_margin(self):
        m = [d.get("certificate_margin") for d in self._j["designs"]]
        m = [x for x in m if isinstance(x, (int, float))]
        return min(m) if m else float("nan")

    def to_dict(self):
        return json.loads(json.dumps(self._j))

    def __repr__(self):
        return "%d passed, %d failed%s" % (self._j["passed_count"], self._j["failed_count"],
                                           "".join("; %s" % f for f in self.failures))


class Analysis(Record):
    """`tausynth analyze`: delay_margin (s, inf when stable for every delay), stable_intervals
    (k x 2, s), taus, hinf (the norms, NaN where unstable), poles at tau = 0."""

    @property
    def delay_margin(self):
        return _nan(self._j["delay_margin_s"]) if self._j["delay_margin_s"] is not None else float("inf")

    stable_intervals = property(lambda self: np.array(self._j["stable_intervals_s"], dtype=float).reshape(-1, 2))
    taus = property(lambda self: np.array([r["tau_s"] for r in self._j["hinf"]], dtype=float))
    hinf = property(lambda self: np.array([_nan(r["norm"]) for r in self._j["hinf"]], dtype=float))
    stable = property(lambda self: np.array([r["stable"] for r in self._j["hinf"]], dtype=bool))

    def __repr__(self):
        dm = self.delay_margin
        return "analysis: delay margin %s, %d stable interval(s), max H-inf norm %s over %d delays" % (
            "none (stable for every delay)" if dm == float("inf") else "%.3f ms" % (1e3 * dm),
            len(self._j["stable_intervals_s"]), "%g" % np.nanmax(self.hinf) if np.any(np.isfinite(self.hinf)) else "-",
            len(self._j["hinf"]))


class Search:
    """A max-tau_bar or min-gamma search: best_certified, not_found_beyond (None when open), design
    (the best certified Design, or None), probes (one Record each), termination."""

    def __init__(self, j, plant):
        self._j = j
        self.plant = plant

    best_certified = property(lambda self: self._j["best_certified"])
    not_found_beyond = property(lambda self: self._j["not_found_beyond"])
    termination = property(lambda self: self._j["termination"])
    quantity = property(lambda self: self._j["quantity"])
    solves = property(lambda self: self._j["solves"])
    probes = property(lambda self: [Record(p) for p in self._j["probes"]])
    conservatism = property(lambda self: Record(self._j["conservatism"]) if self._j.get("conservatism") else None)

    @property
    def design(self):
        d = self._j.get("design")
        if not d:
            return None
        f = dict(d)
        f["plant"] = self._j["plant"]
        for k in ("schema", "tausynth_version", "versions", "config", "config_hash", "seeds"):
            if k in self._j:
                f[k] = self._j[k]
        f["schema"] = "tausynth.design/1"
        return Design(f, _call("brief", {"design": d}), self.plant)

    def to_dict(self):
        return json.loads(json.dumps(self._j))

    def __repr__(self):
        return _call("brief", {"design": self._j})


class Frontier(Search):
    """gamma_min(tau_bar): tau_bar and gamma_min arrays (NaN where no point certified), certified
    (bools), points (one Record each)."""

    tau_bar = property(lambda self: np.array([p["tau_bar_s"] for p in self._j["points"]], dtype=float))
    gamma_min = property(lambda self: np.array([_nan(p["gamma_min"]) for p in self._j["points"]], dtype=float))
    certified = property(lambda self: np.array([p["certified"] for p in self._j["points"]], dtype=bool))
    points = property(lambda self: [Record(p) for p in self._j["points"]])
    design = property(lambda self: None)


class Simulation(Record):
    """`tausynth simulate`: t (K,), x (n x K), u (m x K, the delayed input u(t - tau)), z (q x K,
    z = C1 x + D12 u(t - tau)), y (the physical outputs, y_names), stable, and the command line's
    verdict: termination ("completed", "diverged", "diverging" or "unresolved"), message (why),
    exit_code (its exit status: 0, 1 diverged / diverging, 4 unresolved), response_growth,
    spectral_abscissa, delay_margin."""

    ok = property(lambda self: self._j["exit_code"] == 0, doc="the run completed and the loop does not diverge")

    t = property(lambda self: np.array(self._j["t"], dtype=float))
    x = property(lambda self: _matrix(self._j["x"]))
    u = property(lambda self: _matrix(self._j["u"]))
    z = property(lambda self: _matrix(self._j["z"]))
    y = property(lambda self: _matrix(self._j["y"]))

    def __repr__(self):
        return "simulation: %s road, tau = %g ms, %s, %d samples%s" % (self._j["road"], 1e3 * self._j["tau_s"],
                                                                     self._j["termination"], len(self._j["t"]),
                                                                     "" if self._j["stable"] else " (loop unstable)")


class RmsResult(Record):
    """`tausynth rms`: tau (s) and rms (a dict: output name -> array over tau)."""

    tau = property(lambda self: np.array([p["tau_s"] for p in self._j["points"]], dtype=float))
    open_loop = property(lambda self: {n: _nan(v) for n, v in self._j["open_loop"].items()},
                         doc="the passive (u = 0) RMS per output; NaN when the plant is unstable")
    open_loop_stable = property(lambda self: bool(self._j["open_loop_stable"]))

    @property
    def rms(self):
        names = list(self._j["points"][0]["rms"].keys()) if self._j["points"] else []
        return {n: np.array([_nan(p["rms"][n]) for p in self._j["points"]], dtype=float) for n in names}

    def __repr__(self):
        return "rms (%s) at %d delays: %s" % (self._j["method"], len(self._j["points"]), ", ".join(self.rms.keys()))


class SweepResult(Record):
    """A sweep: points (of the shard), run (this call), certified (resumed ones included), resumed,
    lines (the JSON lines of this run when there was no out=)."""

    def __repr__(self):
        return "sweep: %d of %d points certified (%d run, %d resumed)" % (self._j["certified"], self._j["points"],
                                                                        self._j["run"], self._j["resumed"])
