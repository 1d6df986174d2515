"""Output feedback and plant sets: the controller a design finds or an analysis takes (a config's
[controller]) and the plant set of a robust design (a config's [robust]). Both go to the engine
as the tables of a config, read by the same code as `tausynth design -c` reads them
(cli/contract: problem_config.h), so that a design here is the one the command line makes."""

import numpy as np

from . import _checks as _c

_TYPES = ("state", "static_output", "dynamic_output")
_PARAMS = ("ms", "mu", "ks", "cs", "kt", "ct")
_VERTEX_KEYS = ("A", "B1", "B2", "C1", "D12", "C2")


def _opt_matrix(v, name):
    return None if v is None else _c.matrix(v, name)


class Controller:
    """The controller of u(t) = ... with the input delay tau (a config's [controller]):

    type="state": u = K x (the paper's case; structure= masks K, m x n);
    type="static_output": u = F y, y = C2 x (the plant's C2; structure= masks F, m x py);
    type="dynamic_output": x_c' = Ac x_c + Bc y, u = Cc x_c + Dc y of order= k >= 1 (structure=
    masks Dc, structure_Ac / _Bc / _Cc the others).

    Masks hold 1 (free) or 0 (held at zero). A given controller (F, or Ac, Bc, Cc, Dc) is what
    analyze and certify take; design finds one and refuses them. Design.controller gives a
    designed controller back as a Controller (matrices as ndarrays)."""

    def __init__(self, type="state", order=None, structure=None, structure_Ac=None, structure_Bc=None,
                 structure_Cc=None, F=None, Ac=None, Bc=None, Cc=None, Dc=None):
        self.type = _c.choice(type, _TYPES, "type")
        dynamic = self.type == "dynamic_output"
        if dynamic:
            if order is None:
                raise ValueError("order: a dynamic_output controller needs its order k >= 1")
            self.order = _c.integer(order, 1, 20, "order")
        elif order is not None:
            raise ValueError("order: is the order of a dynamic_output controller; type %r has none" % self.type)
        else:
            self.order = 0
        self.structure = _opt_matrix(structure, "structure")
        for name, v in (("structure_Ac", structure_Ac), ("structure_Bc", structure_Bc), ("structure_Cc", structure_Cc)):
            if v is not None and not dynamic:
                raise ValueError("%s: masks a dynamic_output controller's matrix; type %r has none" % (name, self.type))
        self.structure_Ac = _opt_matrix(structure_Ac, "structure_Ac")
        self.structure_Bc = _opt_matrix(structure_Bc, "structure_Bc")
        self.structure_Cc = _opt_matrix(structure_Cc, "structure_Cc")
        for name in ("structure", "structure_Ac", "structure_Bc", "structure_Cc"):
            m = getattr(self, name)
            if m is not None and not np.all((m == 0) | (m == 1)):
                raise ValueError("%s: a structure mask has entries 0 (held at zero) or 1 (free) only" % name)
        if F is not None and self.type != "static_output":
            raise ValueError("F: is the gain of a static_output controller; type %r has none" % self.type)
        self.F = _opt_matrix(F, "F")
        given = [v is not None for v in (Ac, Bc, Cc, Dc)]
        if any(given) and not dynamic:
            raise ValueError("Ac, Bc, Cc, Dc: are the matrices of a dynamic_output controller; type %r has none" % self.type)
        if any(given) and not all(given):
            raise ValueError("Ac, Bc, Cc, Dc: a given dynamic_output controller needs all four")
        self.Ac, self.Bc, self.Cc, self.Dc = (_opt_matrix(v, n) for v, n in ((Ac, "Ac"), (Bc, "Bc"), (Cc, "Cc"), (Dc, "Dc")))
        self.K = None  # set for a designed state feedback (Design.controller)

    @property
    def given(self):
        """The controller's matrices are given (F, or Ac, Bc, Cc, Dc)."""
        return self.F is not None or self.Ac is not None

    @classmethod
    def _from_json(cls, j):
        """A design file's controller object {type, order, matrices, structure}."""
        m, s = j.get("matrices") or {}, j.get("structure") or {}
        # An empty matrix is none (a design that found no controller).
        arr = lambda v: None if v is None or len(v) == 0 else np.array(v, dtype=float).reshape(len(v), -1)
        t = j["type"]
        c = cls(t, order=j.get("order") if t == "dynamic_output" else None,
                structure=arr(s.get({"state": "K", "static_output": "F"}.get(t, "Dc"))),
                structure_Ac=arr(s.get("Ac")), structure_Bc=arr(s.get("Bc")), structure_Cc=arr(s.get("Cc")),
                F=arr(m.get("F")), Ac=arr(m.get("Ac")), Bc=arr(m.get("Bc")), Cc=arr(m.get("Cc")), Dc=arr(m.get("Dc")))
        c.K = arr(m.get("K"))
        return c

    def _request(self, plant, designing):
        """The [controller] table, its shapes checked against the plant (n states, m inputs, py
        measured outputs)."""
        n, m = plant.n, plant.m
        if self.type != "state" and plant.C2 is None:
            raise ValueError("controller: a %s controller measures y = C2 x; the plant has no C2 (give C2= to "
                             "Plant, or measured= to Plant.from_statespace)" % self.type)
        py = plant.C2.shape[0] if plant.C2 is not None else n
        k = self.order

        def shaped(name, v, rows, cols, text):
            if v is not None and v.shape != (rows, cols):
                raise ValueError("%s: expected shape %s = (%d, %d), got (%d, %d)" % (name, text, rows, cols, v.shape[0],
                                                                                   v.shape[1]))
            return None if v is None else v.tolist()

        t = {"type": self.type}
        if self.type == "dynamic_output":
            t["order"] = k
        main = {"state": ("(m, n)", m, n), "static_output": ("(m, py)", m, py), "dynamic_output": ("(m, py)", m, py)}[self.type]
        for key, v, rows, cols, text in (("structure", self.structure, main[1], main[2], main[0]),
                                         ("structure_Ac", self.structure_Ac, k, k, "(k, k)"),
                                         ("structure_Bc", self.structure_Bc, k, py, "(k, py)"),
                                         ("structure_Cc", self.structure_Cc, m, k, "(m, k)"),
                                         ("F", self.F, m, py, "(m, py)"), ("Ac", self.Ac, k, k, "(k, k)"),
                                         ("Bc", self.Bc, k, py, "(k, py)"), ("Cc", self.Cc, m, k, "(m, k)"),
                                         ("Dc", self.Dc, m, py, "(m, py)")):
            v = shaped(key, v, rows, cols, text)
            if v is not None:
                t[key] = v
        if designing and self.given:
            raise ValueError("controller: a given controller (F, or Ac, Bc, Cc, Dc) is analysed by analyze and certified "
                             "by certify; design finds one (give its type, order and structure only)")
        return t

    def __repr__(self):
        mats = [k for k in ("K", "F", "Ac", "Bc", "Cc", "Dc") if getattr(self, k) is not None]
        return "Controller(%s%s%s)" % (self.type, ", order %d" % self.order if self.order else "",
                                       ", " + ", ".join(mats) if mats else "")


class Robust:
    """A plant set (a config's [robust]): quarter-car parameter intervals, ms=(min, max), ...
    (SI: kg, N/m, N s/m; the box's corners are its vertices, grid= points per interval are
    searched for the true worst case, cells= splits the box for the certificate), or explicit
    vertices plants=[...] (Plants, or dicts of some of A, B1, B2, C1, D12, C2; the others are
    the design plant's), whose convex hull is certified when they share one C2."""

    def __init__(self, plants=None, grid=None, cells=None, **intervals):
        self.intervals = {}
        for key, v in intervals.items():
            if key not in _PARAMS:
                raise TypeError("Robust: unknown parameter %r (expected plants, grid, cells, %s)" % (key, ", ".join(_PARAMS)))
            try:
                lo, hi = v
            except (TypeError, ValueError):
                raise TypeError("%s: expected an interval (min, max), got %r" % (key, v)) from None
            lo, hi = _c.number(lo, key + " min"), _c.number(hi, key + " max")
            if not lo < hi:
                raise ValueError("%s: needs min < max (a single value belongs to the plant), got (%g, %g)" % (key, lo, hi))
            self.intervals[key] = (lo, hi)
        self.plants = None if plants is None else list(plants)
        if self.plants is not None and self.intervals:
            raise ValueError("plants: give either parameter intervals or explicit vertex plants, not both")
        if self.plants is not None and not self.plants:
            raise ValueError("plants: give at least one vertex plant")
        if self.plants is None and not self.intervals:
            raise ValueError("Robust: lists no plant: give parameter intervals (ms=(min, max), ...) or plants=[...]")
        for name, v, lo in (("grid", grid, 2), ("cells", cells, 1)):
            if v is not None and not self.intervals:
                raise ValueError("%s: applies to parameter intervals only" % name)
        self.grid = None if grid is None else _c.integer(grid, 2, 400, "grid")
        self.cells = None if cells is None else _c.integer(cells, 1, 64, "cells")

    def _request(self, plant):
        t = {}
        if self.intervals:
            if plant.type != "quarter_car":
                raise ValueError("robust: parameter intervals need a quarter-car plant (give a matrix plant's set as "
                                 "plants=[...])")
            for k, (lo, hi) in self.intervals.items():
                if k in plant._fixed:
                    raise ValueError("%s: is also given to Plant.quarter_car: a parameter is either fixed (the plant) or "
                                     "an interval (robust)" % k)
                t[k] = {"min": lo, "max": hi}
            if self.grid is not None:
                t["grid"] = self.grid
            if self.cells is not None:
                t["cells"] = self.cells
            return t
        vertices = []
        for i, v in enumerate(self.plants):
            name = "plants[%d]" % i
            if hasattr(v, "to_dict") and hasattr(v, "A") and hasattr(v, "C2"):
                d = {k: getattr(v, k) for k in _VERTEX_KEYS if getattr(v, k) is not None}
            elif isinstance(v, dict):
                d = dict(v)
            else:
                raise TypeError("%s: expected a tausynth.Plant or a dict of matrices, got %s" % (name, type(v).__name__))
            e = {}
            for k, M in d.items():
                if k not in _VERTEX_KEYS:
                    raise ValueError("%s: unknown matrix %r (expected %s)" % (name, k, ", ".join(_VERTEX_KEYS)))
                want = getattr(plant, k)
                if want is None:
                    raise ValueError("%s.%s: the design plant has no %s (a vertex's C2 needs the plant's C2)" % (name, k, k))
                M = _c.matrix(M, "%s.%s" % (name, k), want.shape, "(%d, %d) (the design plant's %s)" % (want.shape + (k,)))
                e[k] = M.tolist()
            if not e:
                raise ValueError("%s: a vertex gives at least one matrix (the others are the design plant's)" % name)
            vertices.append(e)
        t["plant"] = vertices
        return t

    def __repr__(self):
        if self.intervals:
            return "Robust(%s)" % ", ".join("%s in [%g, %g]" % (k, lo, hi) for k, (lo, hi) in self.intervals.items())
        return "Robust(%d vertex plants)" % len(self.plants)


def problem_request(plant, controller, robust, designing):
    """The controller and robust entries of a request (None: the config's, or state feedback on
    one plant); refuses a C2 plant without an output-feedback controller."""
    req = {}
    if controller is not None:
        if not isinstance(controller, Controller):
            raise TypeError("controller: expected a tausynth.Controller, got %s" % type(controller).__name__)
        config_type = plant._problem["controller_type"]
        if config_type is not None and (designing or not controller.given):
            raise ValueError("controller: the config %s has a [controller] already (give one of them)" % plant.config_path)
        if config_type is not None:
            # The matrices of a controller of the config's [controller] type (as `analyze --gain F`).
            if controller.type != config_type:
                raise ValueError("controller: the config %s has a %s [controller]; this one is %s" %
                                 (plant.config_path, config_type, controller.type))
            t = controller._request(plant, False)
            req["given"] = {k: t[k] for k in ("F", "Ac", "Bc", "Cc", "Dc") if k in t}
        else:
            req["controller"] = controller._request(plant, designing)
    if robust is not None:
        if not isinstance(robust, Robust):
            raise TypeError("robust: expected a tausynth.Robust, got %s" % type(robust).__name__)
        if plant._problem["robust"]:
            raise ValueError("robust: the config %s has a [robust] already (give one of them)" % plant.config_path)
        req["robust"] = robust._request(plant)
    ctype = controller.type if controller is not None else plant._problem["controller_type"]
    if plant.C2 is not None and ctype in (None, "state"):
        raise ValueError("controller: the plant has C2 (a measured output y = C2 x): give controller=tausynth.Controller("
                         "type='static_output' or 'dynamic_output', ...), or a plant without C2 for state feedback")
    return req


def has_problem(plant, controller, robust):
    return controller is not None or robust is not None or plant._problem["controller_type"] is not None \
        or plant._problem["robust"]


def state_only(plant, what):
    """Refuses output feedback and plant sets for a call that takes a state-feedback gain on one
    plant (as the command line's simulate, rms and search refuse [controller] and [robust])."""
    if plant.C2 is not None:
        raise ValueError("plant: has C2 (output feedback); %s takes a state-feedback gain K on a plant without C2 "
                         "(tausynth.Plant(p.A, p.B1, p.B2, p.C1, p.D12), with K = F @ C2 for a static output feedback)" % what)
    if plant._problem["controller_type"] is not None or plant._problem["robust"]:
        raise ValueError("plant: the config %s has [controller] or [robust]; %s does not take them" % (plant.config_path, what))
