"""tausynth: delay-dependent H-infinity state feedback for an input delay tau in [0, tau_bar].

Designs, certifies and validates gains on numpy arrays through the same libraries as the
`tausynth` command line (synth, sim, roads and the design-file contract): a design saved here is
the file `tausynth design -o` writes, and `tausynth check` re-verifies it.

    import numpy as np, tausynth as ts
    p = ts.Plant.quarter_car()
    d = ts.design(p, gamma=11.0, tau_bar=0.026)
    d.certified, d.K, d.certificate_margin
    d.save("design.json")

Keyword arguments are plain and in SI units (tau_bar in s); to_dict() uses the JSON keys of the
file contract (tau_bar_s, ...). Bad input raises ValueError or TypeError naming the argument;
solver trouble is a status of the result (certified False, solver termination), never an
exception. Long calls release the GIL, stop on Ctrl-C with KeyboardInterrupt, honour
time_limit= and call progress= with a dict {kind, detail, done, total, certified, best,
elapsed_s}. Calls with solver="ipopt" take turns (Debian's MUMPS is not re-entrant).
"""

import json
import os
import tempfile

import numpy as np

from . import _checks as _c
from . import _core
from ._problem import Controller, Robust
from . import _problem as _pb
from ._results import (Analysis, CheckResult, Design, Frontier, RmsResult, Search, Simulation, SweepResult,
                       _call)
from . import road

__version__ = _core.__version__
__all__ = ["Plant", "Controller", "Robust", "Bump", "RandomRoad", "ProfileRoad", "design", "load", "check", "analyze", "certify", "search_max_tau_bar",
           "search_min_gamma", "frontier", "simulate", "rms", "sweep", "road", "versions", "Design", "Search",
           "Frontier", "CheckResult", "Analysis", "Simulation", "RmsResult", "SweepResult", "__version__"]

_QUARTER_CAR_KEYS = ("ms", "mu", "ks", "cs", "kt", "ct")
_METHODS = ("theorem1", "brl", "bessel_legendre")
_SEARCH_METHODS = ("theorem1", "bessel_legendre")


def versions():
    """The versions of tausynth and of its backends (as `tausynth --version`)."""
    return json.loads(_core.versions())


class Plant:
    """The generalised plant of Eq. (4): x' = A x + B1 w + B2 u(t - tau), z = C1 x + D12 u(t - tau).

    Plant(A, B1, B2, C1, D12) takes any float array-likes (B1, C1, D12 may be None: no
    disturbance, no performance output = pure stability). C2= (py x n) is the measured output
    y = C2 x of an output feedback (controller=tausynth.Controller(type="static_output" or
    "dynamic_output")); without it every state is measured. p.A, p.B1, p.B2, p.C1, p.D12, p.C2
    read the matrices back as ndarrays (those of the design file's plant; C2 None without one)."""

    def __init__(self, A, B1=None, B2=None, C1=None, D12=None, C2=None):
        A = _c.matrix(A, "A")
        n = A.shape[0]
        if A.shape != (n, n):
            raise ValueError("A: expected shape (n, n), got (%d, %d)" % A.shape)
        if B2 is None:
            raise TypeError("B2: required (the n x m input matrix of the delayed control)")
        B2 = _c.matrix(B2, "B2", (n, None), "(n, m) = (%d, m)" % n)
        m = B2.shape[1]
        B1 = np.zeros((n, 1)) if B1 is None else _c.matrix(B1, "B1", (n, None), "(n, p) = (%d, p)" % n)
        if C1 is None:
            if D12 is not None:
                raise ValueError("D12: given without C1")
            C1, D12 = np.zeros((1, n)), np.zeros((1, m))
        else:
            C1 = _c.matrix(C1, "C1", (None, n), "(q, n) = (q, %d)" % n)
            q = C1.shape[0]
            D12 = np.zeros((q, m)) if D12 is None else _c.matrix(D12, "D12", (q, m), "(q, m) = (%d, %d)" % (q, m))
        req = {"kind": "matrices", "A": A.tolist(), "B1": B1.tolist(), "B2": B2.tolist(), "C1": C1.tolist(),
               "D12": D12.tolist()}
        if C2 is not None:
            req["C2"] = _c2(C2, n)
        self._init(_call("plant", req), None)

    def _init(self, answer, config_path):
        self._plant = answer["plant"]
        self._defaults = answer["design"]
        self._gain = None if answer["gain"] is None else np.array(answer["gain"], dtype=float)
        self._config_path = config_path
        self._problem = {"controller_type": answer.get("controller_type"), "robust": bool(answer.get("robust"))}
        self._fixed = ()
        self._C2 = None
        for k in ("A", "B1", "B2", "C1", "D12", "C2"):
            if k not in self._plant:
                continue
            a = np.array(self._plant[k], dtype=float).reshape(len(self._plant[k]), -1)
            a.setflags(write=False)
            setattr(self, "_" + k, a)

    A = property(lambda self: self._A)
    B1 = property(lambda self: self._B1)
    B2 = property(lambda self: self._B2)
    C1 = property(lambda self: self._C1)
    D12 = property(lambda self: self._D12)
    C2 = property(lambda self: self._C2, doc="the measured output y = C2 x of output feedback (py x n), or None")
    n = property(lambda self: self._A.shape[0], doc="number of states")
    m = property(lambda self: self._B2.shape[1], doc="number of control inputs")
    type = property(lambda self: self._plant["type"], doc='"quarter_car" or "matrices"')
    config_path = property(lambda self: self._config_path, doc="the config file of from_config, else None")
    gain = property(lambda self: self._gain, doc="the config's [gain] K, else None")

    @classmethod
    def _make(cls, answer, config_path=None):
        p = cls.__new__(cls)
        p._init(answer, config_path)
        return p

    @classmethod
    def quarter_car(cls, alpha=21.0, beta=42.0, C2=None, **params):
        """The paper's quarter car (Eq. 3) with the weights of Eq. (5); ms=, mu=, ks=, cs=, kt=, ct=
        (kg, N/m, N s/m) override its parameters; C2= (py x 4) its measured output for output
        feedback."""
        alpha = _c.positive(alpha, "alpha", "(Eq. 5)")
        beta = _c.positive(beta, "beta", "(Eq. 5)")
        for k, v in params.items():
            if k not in _QUARTER_CAR_KEYS:
                raise TypeError("quarter_car: unknown parameter %r (expected alpha, beta, %s)" % (k, ", ".join(_QUARTER_CAR_KEYS)))
            params[k] = _c.number(v, k)
            if k in ("ms", "mu", "ks", "kt") and not params[k] > 0:
                raise ValueError("%s: must be > 0 (SI units: kg, N/m), got %s" % (k, _c.fmt(params[k])))
            if k in ("cs", "ct") and not params[k] >= 0:
                raise ValueError("%s: must be >= 0 (N s/m), got %s" % (k, _c.fmt(params[k])))
        req = {"kind": "quarter_car", "quarter_car": params, "alpha": alpha, "beta": beta}
        if C2 is not None:
            req["C2"] = _c2(C2, 4)
        p = cls._make(_call("plant", req))
        p._fixed = tuple(params)  # fixed parameters: a plant set may not make them intervals
        return p

    @classmethod
    def from_config(cls, path):
        """The plant of a TOML config (data/quarter_car.toml); designs on it use the config's
        [design] values as defaults and its [gain] K as a seed, as `tausynth design -c` does."""
        path = os.fspath(path)
        return cls._make(_call("plant", {"kind": "config", "config_path": path}), path)

    @classmethod
    def from_statespace(cls, sys, disturbance, control, performance=None, measured=None):
        """From any object with A, B, C, D (python-control's StateSpace): B and D split by input
        index lists (disturbance -> B1, control -> B2), C by output (performance -> C1, D12;
        None = every output is z; measured -> C2, the measured output y = C2 x of output
        feedback, None = every state measured). y has no direct feedthrough (D21 = D22 = 0)."""
        for attr in ("A", "B", "C", "D"):
            if not hasattr(sys, attr):
                raise TypeError("sys: expected an object with A, B, C, D (a state-space model), it has no %s" % attr)
        A = _c.matrix(sys.A, "sys.A")
        B = _c.matrix(sys.B, "sys.B", (A.shape[0], None), "(n, inputs)")
        C = _c.matrix(sys.C, "sys.C", (None, A.shape[0]), "(outputs, n)")
        D = _c.matrix(sys.D, "sys.D", (C.shape[0], B.shape[1]), "(outputs, inputs) = (%d, %d)" % (C.shape[0], B.shape[1]))

        def index_list(v, count, name, allow_empty):
            v = [v] if isinstance(v, (int, np.integer)) else list(v)
            for i in v:
                if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < count:
                    raise ValueError("%s: expected indices in [0, %d), got %r" % (name, count, i))
            if len(set(v)) != len(v):
                raise ValueError("%s: an index is repeated" % name)
            if not v and not allow_empty:
                raise ValueError("%s: needs at least one index" % name)
            return v

        w = index_list(disturbance, B.shape[1], "disturbance", True)
        u = index_list(control, B.shape[1], "control", False)
        if set(w) & set(u):
            raise ValueError("disturbance, control: an input is in both")
        z = list(range(C.shape[0])) if performance is None else index_list(performance, C.shape[0], "performance", True)
        if any(abs(D[i, j]) > 0 for i in z for j in w):
            raise ValueError("sys.D: the plant of Eq. (4) has no direct feedthrough from w to z (D11 = 0)")
        C2 = None
        if measured is not None:
            y = index_list(measured, C.shape[0], "measured", False)
            if any(abs(D[i, j]) > 0 for i in y for j in range(D.shape[1])):
                raise ValueError("sys.D: a measured output has a direct feedthrough (D21, D22 = 0 is the only case any "
                                 "method certifies)")
            C2 = C[y, :]
        B1 = B[:, w] if w else None
        return cls(A, B1, B[:, u], C[z, :] if z else None, D[np.ix_(z, u)] if z else None, C2=C2)

    def to_dict(self):
        """The plant object of a design file ("type", "A", "B1", "B2", "C1", "D12", and for a quarter
        car "quarter_car" and "weights")."""
        return json.loads(json.dumps(self._plant))

    def _request(self):
        return {"config_path": self._config_path} if self._config_path else {"plant": self._plant}

    def __repr__(self):
        return "Plant(%s, n=%d, m=%d, p=%d, q=%d%s%s)" % (self.type, self.n, self.m, self._B1.shape[1], self._C1.shape[0],
                                                         ", py=%d" % self._C2.shape[0] if self._C2 is not None else "",
                                                         ", config=%r" % self._config_path if self._config_path else "")


def _c2(C2, n):
    if np.ndim(C2) == 1:  # one measured output
        C2 = np.reshape(C2, (1, -1))
    return _c.matrix(C2, "C2", (None, n), "(py, n) = (py, %d)" % n).tolist()


class Bump:
    """The bump of Eq. (30): height (m), length (m), driven at speed (m/s)."""

    def __init__(self, height=0.1, length=2.0, speed=12.5):
        self.height = _c.positive(height, "height", "m")
        self.length = _c.positive(length, "length", "m")
        self.speed = _c.positive(speed, "speed", "m/s")

    def _request(self):
        return {"type": "bump", "height": self.height, "length": self.length, "speed": self.speed}

    def __repr__(self):
        return "Bump(height=%g, length=%g, speed=%g)" % (self.height, self.length, self.speed)


class RandomRoad:
    """The random road of Eq. (32) (the config's [road], else the paper's), seeded."""

    def __init__(self, seed=1):
        self.seed = _c.integer(seed, 0, 2 ** 62, "seed")

    def _request(self):
        return {"type": "random"}

    def __repr__(self):
        return "RandomRoad(seed=%d)" % self.seed


class ProfileRoad:
    """A measured road profile driven at speed (m/s), as the command line's [road] type = "profile":
    profile a tausynth.road.Profile (or an elevation array with dx=, m). z_r(t) = z(x0 + v0 t),
    linear between samples; the run lasts length / speed unless t_end is given."""

    def __init__(self, profile, speed=20.0, dx=None):
        z, dx, x0 = road._elevations(profile, dx, "profile")
        self.profile = road.Profile(z, dx, x0)
        self.speed = _c.positive(speed, "speed", "m/s")

    def _request(self):
        p = self.profile
        return {"type": "profile", "z_m": p.z.tolist(), "dx_m": p.dx, "x0_m": p.x0, "speed": self.speed}

    def __repr__(self):
        return "ProfileRoad(%r, speed=%g)" % (self.profile, self.speed)


def _plant_arg(plant, name="plant"):
    if not isinstance(plant, Plant):
        raise TypeError("%s: expected a tausynth.Plant, got %s" % (name, type(plant).__name__))
    return plant


def _gain_arg(K, plant, name="K"):
    if isinstance(K, Design):
        K = K.K
    return _c.matrix(K, name, (plant.m, plant.n), "(m, n) = (%d, %d)" % (plant.m, plant.n))


def _solver(method, seed, random_starts, max_iter, time_limit, solver, order, pieces, paper_seeds, ipopt_print_level):
    s = {"seed": _c.integer(seed, 0, 2 ** 62, "seed"),
         "random_starts": _c.integer(random_starts, 0, 1000, "random_starts"),
         "max_iterations": _c.integer(max_iter, 1, 1000000, "max_iter"),
         "time_limit_s": _c.non_negative(time_limit, "time_limit", "s (0 = none)"),
         "solver": _c.choice(solver, ("auto", "barrier", "ipopt", "csdp", "dsdp", "sdpa"), "solver"),
         "paper_seeds": _c.boolean(paper_seeds, "paper_seeds"),
         "print_level": _c.integer(ipopt_print_level, 0, 12, "ipopt_print_level")}
    if s["print_level"] and solver != "ipopt":
        raise ValueError("ipopt_print_level: needs solver='ipopt' (the barrier solver prints nothing)")
    if order is not None or pieces is not None:
        if method != "bessel_legendre":
            raise ValueError("order, pieces: only with method='bessel_legendre' (the hierarchy's order and pieces), "
                             "got method=%r" % method)
    s["order"] = -1 if order is None else _c.integer(order, 0, 12, "order")
    s["pieces"] = -1 if pieces is None else _c.integer(pieces, 0, 64, "pieces")
    return s


def _progress_arg(progress):
    if progress is not None and not callable(progress):
        raise TypeError("progress: expected a callable taking a dict, got %s" % type(progress).__name__)
    return progress


def design(plant, gamma=None, tau_bar=None, method=None, *, min_gamma=False, min_margin=None, order=None, pieces=None,
           time_limit=0.0, seed=1, random_starts=2, max_iter=300, solver="auto", paper_seeds=True,
           ipopt_print_level=0, validate=True, progress=None, controller=None, robust=None):
    """Synthesise, certify and validate a gain, as `tausynth design`.

    method: "theorem1" (Eqs. 7-8), "brl" (delay ignored, tau_bar = 0) or "bessel_legendre"
    (order=, pieces=); gamma: the H-inf level (not with min_gamma=True, which minimises it);
    tau_bar: the delay bound in s. Defaults: the config's [design] (Plant.from_config), else the
    paper's (theorem1, gamma 11, tau_bar 0.026 s; tau_bar 0 for brl). min_margin: the
    certificate margin the design must reach (with min_gamma: the smallest gamma reaching it).
    time_limit: s, 0 = none (the design then ends with termination time_limit). Returns a
    Design; `certified` is the certificate's verdict, recomputed from the matrices.

    controller=tausynth.Controller(type="static_output" | "dynamic_output", order=, structure=)
    designs an output feedback on the plant's C2 (or a structured state feedback), robust=
    tausynth.Robust(...) one controller for a plant set, as a config's [controller] and [robust]
    (a config's own are used by Plant.from_config). Both need method "bessel_legendre" (the
    default with them when the plant has no config). The Design then has `controller` (its
    matrices), `worst_case` (the true worst plant and delay) and `robust` (what is proved)."""
    plant = _plant_arg(plant)
    problem = _pb.problem_request(plant, controller, robust, True)
    dflt = plant._defaults
    if method is None:
        method = "bessel_legendre" if problem and plant.config_path is None else dflt["method"]
    else:
        method = _c.choice(method, _METHODS, "method")
    if _pb.has_problem(plant, controller, robust) and method != "bessel_legendre":
        raise ValueError("method: %r designs state feedback on one plant; a controller= / robust= (or the config's "
                         "[controller] / [robust]) needs method='bessel_legendre'" % method)
    delay_free = method == "brl"
    min_gamma = _c.boolean(min_gamma, "min_gamma")
    if min_gamma and gamma is not None:
        raise ValueError("gamma: not with min_gamma=True (gamma is what it minimises)")
    gamma = dflt["gamma"] if gamma is None else _c.gamma(gamma)
    if tau_bar is None:
        tau_bar = 0.0 if delay_free else dflt["tau_bar_s"]
    else:
        tau_bar = _c.delay(tau_bar, "tau_bar", True)
        if delay_free and tau_bar > 0:
            raise ValueError("tau_bar: method 'brl' is delay-free (it certifies tau_bar = 0 only); for a delay bound "
                             "use method 'theorem1' or 'bessel_legendre'")
    if not delay_free and not tau_bar > 0:
        raise ValueError("tau_bar: %s needs tau_bar > 0 s (got %s); use method='brl' for no delay" % (method, _c.fmt(tau_bar)))
    req = plant._request()
    req.update(problem)
    req.update({"method": method, "gamma": gamma, "tau_bar": tau_bar, "min_gamma": min_gamma,
                "validate": _c.boolean(validate, "validate"),
                "solver": _solver(method, seed, random_starts, max_iter, time_limit, solver, order, pieces, paper_seeds,
                                  ipopt_print_level)})
    if min_margin is not None:
        req["min_margin"] = _c.non_negative(min_margin, "min_margin", "(the certificate margin)")
    answer = _call("design", req, _progress_arg(progress))
    return Design(answer["file"], answer["brief"], plant)


def load(path):
    """A design file (written by `tausynth design -o` or Design.save) as a Design."""
    path = os.fspath(path)
    try:
        with open(path) as f:
            d = json.load(f)
    except OSError as e:
        raise ValueError("path: cannot read %s: %s" % (path, e.strerror)) from None
    except json.JSONDecodeError as e:
        raise ValueError("%s:%d: not JSON: %s" % (path, e.lineno, e.msg)) from None
    if not isinstance(d, dict) or "K" not in d or "method" not in d:
        raise ValueError("%s: not a design file (no 'K' or 'method')" % path)
    plant = None
    if isinstance(d.get("plant"), dict):
        plant = Plant._make(_call("plant", {"kind": "design_file", "plant": d["plant"], "where": path}))
    return Design(d, _call("brief", {"design": d}), plant)


def check(design, min_margin=0.0, eps=1e-7, validate=False, config=None, *, progress=None):
    """Re-verify a design from its stored matrices alone, as `tausynth check`: a path (a design
    file or a sweep's .jsonl) or a Design. Returns a CheckResult (passed, certificate_margin,
    failures). progress= is called after each design ({kind: "design", detail: file:line, done,
    total, certified, elapsed_s}); Ctrl-C stops before the next design (KeyboardInterrupt)."""
    progress = _progress_arg(progress)
    req = {"min_margin": _c.non_negative(min_margin, "min_margin", "(the certificate margin)"),
           "eps": _c.in_range(eps, 0.0, 0.1, "eps"), "validate": _c.boolean(validate, "validate")}
    if config is not None:
        req["config_path"] = os.fspath(config)
    if isinstance(design, Design):
        with tempfile.TemporaryDirectory(prefix="tausynth_check_") as tmp:
            path = os.path.join(tmp, "design.json")
            design.save(path)
            req["path"] = path
            return CheckResult(_call("check", req, progress))
    if not isinstance(design, (str, os.PathLike)):
        raise TypeError("design: expected a path or a tausynth.Design, got %s" % type(design).__name__)
    req["path"] = os.fspath(design)
    return CheckResult(_call("check", req, progress))


def _controller_args(plant, K, controller, robust, name="K"):
    """The request entries of a given controller: K (state feedback) and/or the controller and
    robust tables. A Design of an output feedback gives its controller."""
    if isinstance(K, Design) and K.controller is not None and K.controller.type != "state":
        if controller is not None:
            raise ValueError("controller: not with a Design of an output feedback (it gives the controller)")
        d = K.controller
        controller, K = Controller(d.type, order=d.order or None, structure=d.structure, structure_Ac=d.structure_Ac,
                                   structure_Bc=d.structure_Bc, structure_Cc=d.structure_Cc, F=d.F, Ac=d.Ac, Bc=d.Bc,
                                   Cc=d.Cc, Dc=d.Dc), None
    req = _pb.problem_request(plant, controller, robust, False)
    ctype = controller.type if controller is not None else plant._problem["controller_type"]
    if ctype in (None, "state"):
        if K is None:
            raise TypeError("%s: required (the state-feedback gain, m x n)" % name)
        req["K"] = _gain_arg(K, plant, name).tolist()
    else:
        if K is not None:
            raise ValueError("%s: is a state-feedback gain; a %s controller is given in controller= (F, or Ac, Bc, Cc, "
                             "Dc)" % (name, ctype))
        if controller is not None and not controller.given:
            raise ValueError("controller: give the %s controller's matrices (%s)" %
                             (ctype, "F" if ctype == "static_output" else "Ac, Bc, Cc, Dc"))
    return req


def analyze(plant, K=None, taus=None, tau_max=None, points=None, *, controller=None, robust=None, tau_bar=None):
    """What a gain does under delay, as `tausynth analyze`: the exact delay margin, the stable
    intervals of tau, the true H-inf norm of the delayed loop at each tau (taus, s; or `points`
    points up to the margin, default 11). controller= a given output feedback (Controller with F,
    or Ac, Bc, Cc, Dc; K is then None) or an output-feedback Design as K; robust= a plant set,
    whose true worst case over [0, tau_bar] (s; default the plant's [design] tau_bar) is
    `worst_case`."""
    plant = _plant_arg(plant)
    req = plant._request()
    req.update(_controller_args(plant, K, controller, robust))
    if taus is not None:
        req["taus"] = _c.delays(taus, "taus")
        if len(req["taus"]) == 0:
            raise ValueError("taus: give at least one delay (or None for the default grid)")
        if points is not None:
            raise ValueError("points: not with taus (the delays are listed)")
    else:
        req["points"] = 11 if points is None else _c.integer(points, 1, 10000, "points")
    if tau_max is not None:
        req["tau_max"] = _c.delay(tau_max, "tau_max", False)
    if tau_bar is not None:
        if robust is None and not plant._problem["robust"]:
            raise ValueError("tau_bar: only with robust= (the worst case over the plant set is over [0, tau_bar])")
        req["tau_bar"] = _c.delay(tau_bar, "tau_bar", False)
    return Analysis(_call("analyze", req))


def certify(plant, K=None, gamma=None, tau_bar=None, method="theorem1", order=None, pieces=None, solver="auto",
            max_iter=300, *, controller=None, robust=None, progress=None):
    """The certificate of a given gain at (gamma, tau_bar), as `tausynth analyze --certify`:
    Theorem 1 with K fixed (Eqs. 27, 19) or the Bessel-Legendre hierarchy (order=, pieces=).
    controller= a given output feedback (F, or Ac, Bc, Cc, Dc) and robust= a plant set are
    certified by method "bessel_legendre". progress= receives the solves' events; Ctrl-C stops
    the solve (KeyboardInterrupt). Returns a Design (K the given gain)."""
    plant = _plant_arg(plant)
    if gamma is None or tau_bar is None:
        raise TypeError("gamma, tau_bar: required (the H-inf level and the delay bound, s)")
    method = _c.choice(method, _SEARCH_METHODS, "method")
    req = plant._request()
    req.update(_controller_args(plant, K, controller, robust))
    if (set(req) & {"controller", "robust"} or plant._problem["controller_type"] or plant._problem["robust"]) \
            and method != "bessel_legendre":
        raise ValueError("method: %r certifies state feedback on one plant; a controller= / robust= needs "
                         "method='bessel_legendre'" % method)
    req.update({"gamma": _c.gamma(gamma), "tau_bar": _c.delay(tau_bar, "tau_bar", False), "method": method,
                "solver": _solver(method, 1, 2, max_iter, 0.0, solver, order, pieces, True, 0)})
    j = _call("certify", req, _progress_arg(progress))
    d = dict(j["certify"])
    d["plant"] = plant._plant
    for k in ("schema", "tausynth_version", "versions", "config", "config_hash", "seeds"):
        d[k] = j[k]
    return Design(d, _call("brief", {"design": d}), plant)


def _search(kind, plant, method, gain, time_limit, seed, random_starts, max_iter, solver, order, pieces, paper_seeds,
            validate, progress, algorithm, extra):
    plant = _plant_arg(plant)
    _pb.state_only(plant, "search")
    method = plant._defaults["method"] if method is None else _c.choice(method, _SEARCH_METHODS, "method")
    if method not in _SEARCH_METHODS:
        raise ValueError("method: the plant's config says %r (delay-free); give method='theorem1' or 'bessel_legendre'" % method)
    req = plant._request()
    req.update(extra)
    req.update({"method": method, "K": None if gain is None else _gain_arg(gain, plant, "gain").tolist(),
                "algorithm": _c.choice(algorithm, ("nlopt", "bisection"), "algorithm"),
                "validate": _c.boolean(validate, "validate"),
                "solver": _solver(method, seed, random_starts, max_iter, time_limit, solver, order, pieces, paper_seeds, 0)})
    return _call(kind, req, _progress_arg(progress)), plant


def search_max_tau_bar(plant, gamma=None, method=None, gain=None, tol=1e-4, *, algorithm="nlopt", time_limit=0.0, seed=1,
                       random_starts=2, max_iter=300, solver="auto", order=None, pieces=None, paper_seeds=True,
                       validate=True, progress=None):
    """The largest tau_bar certified at gamma, as `tausynth search --max-tau-bar` (gain=K: that
    gain's certificate, a true bracket). Returns a Search (best_certified, not_found_beyond, design,
    probes)."""
    gamma = _plant_arg(plant)._defaults["gamma"] if gamma is None else _c.gamma(gamma)
    j, plant = _search("search_max_tau_bar", plant, method, gain, time_limit, seed, random_starts, max_iter, solver, order,
                       pieces, paper_seeds, validate, progress, algorithm,
                       {"gamma": gamma, "tol": _c.in_range(tol, 0.0, 1.0, "tol", "s")})
    return Search(j, plant)


def search_min_gamma(plant, tau_bar=None, method=None, gain=None, rel_tol=1e-3, *, algorithm="nlopt", time_limit=0.0,
                     seed=1, random_starts=2, max_iter=300, solver="auto", order=None, pieces=None, paper_seeds=True,
                     validate=True, progress=None):
    """The smallest gamma certified at tau_bar (s; 0 = the delay-free optimum), as `tausynth search
    --min-gamma`. Returns a Search."""
    tau_bar = _plant_arg(plant)._defaults["tau_bar_s"] if tau_bar is None else _c.delay(tau_bar, "tau_bar", True)
    j, plant = _search("search_min_gamma", plant, method, gain, time_limit, seed, random_starts, max_iter, solver, order,
                       pieces, paper_seeds, validate, progress, algorithm,
                       {"tau_bar": tau_bar, "rel_tol": _c.in_range(rel_tol, 0.0, 1.0, "rel_tol")})
    return Search(j, plant)


def frontier(plant, tau_bar_max=None, points=20, method=None, gain=None, *, time_limit=0.0, seed=1, random_starts=2,
             max_iter=300, solver="auto", order=None, pieces=None, paper_seeds=True, validate=True, progress=None):
    """gamma_min(tau_bar) at `points` points on [0, tau_bar_max] (s; default 2 x the plant's
    tau_bar), as `tausynth search --frontier`. Returns a Frontier (tau_bar, gamma_min arrays)."""
    if tau_bar_max is None:
        tau_bar_max = 2.0 * _plant_arg(plant)._defaults["tau_bar_s"]
    j, plant = _search("frontier", plant, method, gain, time_limit, seed, random_starts, max_iter, solver, order, pieces,
                       paper_seeds, validate, progress, "nlopt",
                       {"tau_bar_max": _c.delay(tau_bar_max, "tau_bar_max", False),
                        "points": _c.integer(points, 2, 1000, "points")})
    return Frontier(j, plant)


def simulate(plant, K, tau=0.0, road=None, t_end=None, dt=1e-3):
    """A time-domain run of the delayed loop u(t) = K x(t - tau), as `tausynth simulate`, on
    road= Bump() (default), RandomRoad(seed=) or ProfileRoad(profile, speed=). Returns a
    Simulation (t, x, u, z, y) with the command line's verdict: termination "completed",
    "diverged" (a value overflowed), "diverging" (it reached the end, but the loop is unstable at
    this delay or the response grows), or "unresolved" (the step dt does not resolve the loop),
    and message saying why."""
    plant = _plant_arg(plant)
    _pb.state_only(plant, "simulate")
    road = Bump() if road is None else road
    if not isinstance(road, (Bump, RandomRoad, ProfileRoad)):
        raise TypeError("road: expected tausynth.Bump(), tausynth.RandomRoad() or tausynth.ProfileRoad(), got %s" %
                        type(road).__name__)
    req = plant._request()
    req.update({"K": _gain_arg(K, plant).tolist(), "tau": _c.delay(tau, "tau", True), "road": road._request(),
                "dt": _c.in_range(dt, 0.0, 0.1, "dt", "s")})
    if isinstance(road, RandomRoad):
        req["seed"] = road.seed
    if isinstance(road, ProfileRoad) and t_end is None and road.profile.length / road.speed / req["dt"] > 2e7:
        raise ValueError("dt: the profile's %g s at dt = %g s is more than 2e7 steps; give a larger dt or a t_end" %
                         (road.profile.length / road.speed, req["dt"]))
    if t_end is not None:
        req["t_end"] = _c.positive(t_end, "t_end", "s")
        if req["t_end"] / req["dt"] > 2e7:
            raise ValueError("t_end: %g s at dt = %g s is more than 2e7 steps; give a larger dt or a shorter t_end" %
                             (req["t_end"], req["dt"]))
    return Simulation(_call("simulate", req))


def rms(plant, K, taus, method="exact", runs=None, seed=None):
    """The RMS of the physical outputs on the random road of Eq. (32), as `tausynth rms`:
    method "exact" (the steady state at the road's harmonics) or "monte_carlo" (runs= draws).
    Returns an RmsResult (tau, rms dict of arrays per output, open_loop dict of the passive
    u = 0 figures, None where the plant is unstable, open_loop_stable)."""
    plant = _plant_arg(plant)
    _pb.state_only(plant, "rms")
    method = _c.choice(method, ("exact", "monte_carlo"), "method")
    req = plant._request()
    req.update({"K": _gain_arg(K, plant).tolist(), "taus": _c.delays(taus, "taus"), "method": method})
    if not req["taus"]:
        raise ValueError("taus: give at least one delay")
    if method == "exact" and (runs is not None or seed is not None):
        raise ValueError("runs, seed: only with method='monte_carlo' (the exact steady state has no draws)")
    if runs is not None:
        req["runs"] = _c.integer(runs, 1, 100000, "runs")
    if seed is not None:
        req["seed"] = _c.integer(seed, 0, 2 ** 62, "seed")
    return RmsResult(_call("rms", req))


def sweep(config, out=None, jobs=1, resume=False, method=None, shard="0/1", *, seed=1, random_starts=2, max_iter=300,
          solver="auto", time_limit=0.0, paper_seeds=True, validate=True, progress=None):
    """The command line's sweep engine on the config's [sweep] grid, as `tausynth sweep`: each
    finished point one JSON line appended (and fsync'ed) to out=, or kept in the result without
    out; resume=True continues out=. An interrupt (Ctrl-C) drops the running points and keeps every
    finished line whole."""
    config = os.fspath(config)
    if not isinstance(shard, str):
        raise TypeError("shard: expected a string 'I/N', got %s" % type(shard).__name__)
    req = {"config_path": config, "jobs": _c.integer(jobs, 1, 1024, "jobs"), "resume": _c.boolean(resume, "resume"),
           "shard": shard,
           "validate": _c.boolean(validate, "validate"),
           "solver": _solver(method or "theorem1", seed, random_starts, max_iter, time_limit, solver, None, None, paper_seeds, 0)}
    if method is not None:
        req["method"] = _c.choice(method, _METHODS, "method")
    if out is not None:
        out = os.fspath(out)
        req["out"] = out
        if os.path.exists(out) and os.path.getsize(out) > 0 and not resume:
            raise ValueError("out: %s exists; give resume=True to continue that sweep, or remove the file" % out)
    elif resume:
        raise ValueError("resume: needs out= (the JSON Lines file of the sweep to continue)")
    return SweepResult(_call("sweep", req, _progress_arg(progress)))
