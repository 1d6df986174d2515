"""Roads, as `tausynth road`: generate a profile of the PSD of Eq. (31) (or an ISO 8608 class),
fit (S_g(Omega0), n1, n2) to a profile (Welch PSD + Ceres)."""

import numpy as np

from . import _checks as _c
from ._results import Record, _call

_ISO = tuple("ABCDEFGH")


class Profile:
    """A road profile: elevations z (m) at x = x0 + i dx (m)."""

    def __init__(self, z, dx, x0=0.0, psd=None, iso8608_class=None):
        self.z = np.asarray(z, dtype=float).reshape(-1)
        self.dx = _c.positive(dx, "dx", "m")
        self.x0 = _c.number(x0, "x0")
        self.psd = psd
        self.iso8608_class = iso8608_class

    @property
    def x(self):
        return self.x0 + self.dx * np.arange(self.z.size)

    @property
    def length(self):
        return self.dx * max(self.z.size - 1, 0)

    def __repr__(self):
        return "Profile(%d samples, dx = %g m, length %g m%s)" % (self.z.size, self.dx, self.length,
                                                                 ", ISO 8608 class %s" % self.iso8608_class
                                                                 if self.iso8608_class else "")


def generate(iso=None, length=1000.0, dx=0.05, seed=1, Sg0=None, n1=None, n2=None, Omega0=None):
    """A profile of an ISO 8608 class (iso="A".."H") or of the PSD of Eq. (31) (Sg0 in m^3 at
    Omega0 rad/m, slopes n1, n2; the paper's road A by default), length m sampled every dx m."""
    req = {"length": _c.positive(length, "length", "m"), "dx": _c.positive(dx, "dx", "m"),
           "seed": _c.integer(seed, 0, 2 ** 62, "seed")}
    if req["dx"] >= req["length"]:
        raise ValueError("dx: must be smaller than length (%g m), got %g m" % (req["length"], req["dx"]))
    if req["length"] / req["dx"] > 5e7:
        raise ValueError("length: %g m at dx = %g m is more than 5e7 samples" % (req["length"], req["dx"]))
    if iso is not None:
        if any(v is not None for v in (Sg0, n1, n2)):
            raise ValueError("Sg0, n1, n2: not with iso= (the class sets the PSD)")
        req["iso"] = _c.choice(iso, _ISO, "iso")
    for name, v in (("Sg0", Sg0), ("n1", n1), ("n2", n2), ("Omega0", Omega0)):
        if v is not None:
            req[name] = _c.positive(v, name)
    j = _call("road_generate", req)
    return Profile(j["z_m"], j["dx_m"], j["x0_m"], Record(j["psd"]), j["iso8608_class"])


def _elevations(profile, dx, name):
    """(z, dx, x0) of a Profile, or of an elevation array with its spacing dx (m); at least 2
    finite elevations. `name` is the argument's name in the messages."""
    if isinstance(profile, Profile):
        if dx is not None:
            raise ValueError("dx: not with a Profile (it has its own spacing)")
        z, dx, x0 = profile.z, profile.dx, profile.x0
    else:
        if dx is None:
            raise TypeError("dx: required with an elevation array (the sample spacing, m)")
        z, dx, x0 = np.asarray(profile, dtype=float).reshape(-1), _c.positive(dx, "dx", "m"), 0.0
    if z.size < 2 or not np.all(np.isfinite(z)):
        raise ValueError("%s: needs at least 2 finite elevations" % name)
    return z, dx, x0


def fit(road, dx=None, *, Omega0=None, band=None, loss="huber", segment=None, despike=None):
    """Fit (S_g(Omega0), n1, n2) of Eq. (31) to a Profile (or an elevation array with dx=), as
    `tausynth road fit`: Omega0 the reference frequency (rad/m, default 1/(2 pi)), band=(lo, hi)
    the fit band (rad/m, default from the length and spacing), loss "huber", "cauchy" or "none"
    (plain least squares), segment the Welch segment length (m, default length / 5), despike
    False to keep spikes (only with a robust loss). A profile shorter than the fit needs is
    refused, as the command line refuses it (without band=). Returns a Record with Sg0, n1, n2,
    Omega0, stderr, iso8608_class, termination, message, band, bins, residuals, despike, psd."""
    z, dx, x0 = _elevations(road, dx, "road")
    req = {"z_m": z.tolist(), "dx_m": dx, "x0_m": x0, "loss": _c.choice(loss, ("huber", "cauchy", "none"), "loss")}
    if Omega0 is not None:
        req["Omega0"] = _c.positive(Omega0, "Omega0", "rad/m")
    if band is not None:
        if not isinstance(band, (list, tuple, np.ndarray)) or len(band) != 2:
            raise TypeError("band: expected (lo, hi) in rad/m, got %r" % (band,))
        lo, hi = _c.number(band[0], "band"), _c.number(band[1], "band")
        if not 0 < lo < hi:
            raise ValueError("band: expected (lo, hi) in rad/m with 0 < lo < hi, got (%g, %g)" % (lo, hi))
        req["band"] = [lo, hi]
    if segment is not None:
        req["segment"] = _c.positive(segment, "segment", "m")
    if despike is not None:
        despike = _c.boolean(despike, "despike")
        if loss == "none":
            raise ValueError("despike: not with loss='none' (spikes are removed only with a robust loss)")
        req["despike"] = despike
    return Record(_call("road_fit", req))
