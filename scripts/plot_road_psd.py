#!/usr/bin/env python3
"""Plot a road PSD fit: the Welch estimate over the fitted two-slope model of Eq. (31).

Reads the JSON written by `tausynth road fit profile.csv --json` and writes a PNG (log-log):
the estimated S_g(Omega) in m^3 over Omega in rad/m, the fitted model
S_g(Omega0) (Omega/Omega0)^-n1 below Omega0 and ^-n2 above, the fitted band shaded, Omega0 marked.

Fields used: Sg0, n1, n2, Omega0, band [lo, hi], psd {Omega_rad_per_m: [...], S_m3: [...]};
optional: stderr {Sg0, n1, n2}, iso8608_class.

Usage: scripts/plot_road_psd.py fit.json [-o out.png] [--title TEXT]
Exit codes: 0 ok, 2 bad input (the message names the file and the field).
Needs python3-matplotlib (Debian).
"""
import argparse
import json
import math
import os
import sys


def fail(msg):
    print("plot_road_psd: " + msg, file=sys.stderr)
    sys.exit(2)


def number(doc, key, path, positive=False):
    if key not in doc:
        fail("%s: missing field '%s'" % (path, key))
    v = doc[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        fail("%s: field '%s' must be a finite number, got %r" % (path, key, v))
    if positive and v <= 0:
        fail("%s: field '%s' must be > 0, got %r" % (path, key, v))
    return float(v)


def number_list(doc, key, where, path):
    if key not in doc:
        fail("%s: missing field '%s.%s'" % (path, where, key))
    v = doc[key]
    if not isinstance(v, list) or not v:
        fail("%s: field '%s.%s' must be a non-empty list of numbers" % (path, where, key))
    out = []
    for i, x in enumerate(v):
        if x is None:  # JSON null for a non-finite value
            out.append(float("nan"))
        elif isinstance(x, bool) or not isinstance(x, (int, float)):
            fail("%s: %s.%s[%d] is not a number: %r" % (path, where, key, i, x))
        else:
            out.append(float(x))
    return out


def load(path):
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        fail("%s: cannot read: %s" % (path, e.strerror))
    except json.JSONDecodeError as e:
        fail("%s:%d: not valid JSON: %s" % (path, e.lineno, e.msg))
    if not isinstance(doc, dict):
        fail("%s: the top level must be a JSON object" % path)
    fit = {
        "Sg0": number(doc, "Sg0", path, positive=True),
        "n1": number(doc, "n1", path),
        "n2": number(doc, "n2", path),
        "Omega0": number(doc, "Omega0", path, positive=True),
    }
    if "psd" not in doc or not isinstance(doc["psd"], dict):
        fail("%s: missing object 'psd' {Omega_rad_per_m: [...], S_m3: [...]}" % path)
    om = number_list(doc["psd"], "Omega_rad_per_m", "psd", path)
    s = number_list(doc["psd"], "S_m3", "psd", path)
    if len(om) != len(s):
        fail("%s: psd.Omega_rad_per_m has %d values but psd.S_m3 has %d" % (path, len(om), len(s)))
    band = doc.get("band")
    if band is None:
        fail("%s: missing field 'band' [lo, hi] (rad/m)" % path)
    if (not isinstance(band, list) or len(band) != 2
            or not all(isinstance(b, (int, float)) and not isinstance(b, bool) and math.isfinite(b) for b in band)
            or not 0 < band[0] < band[1]):
        fail("%s: field 'band' must be [lo, hi] with 0 < lo < hi, got %r" % (path, band))
    fit["band"] = (float(band[0]), float(band[1]))
    pts = [(o, v) for o, v in zip(om, s) if o > 0 and v > 0 and math.isfinite(o) and math.isfinite(v)]
    if not pts:
        fail("%s: psd holds no point with Omega > 0 and S > 0" % path)
    fit["points"] = pts
    se = doc.get("stderr")
    fit["stderr"] = se if isinstance(se, dict) else {}
    fit["iso"] = doc.get("iso8608_class")
    return fit


def model(fit, omega):
    n = fit["n1"] if omega <= fit["Omega0"] else fit["n2"]
    return fit["Sg0"] * (omega / fit["Omega0"]) ** (-n)


def fmt_pm(value, err, digits=3):
    if isinstance(err, (int, float)) and not isinstance(err, bool) and math.isfinite(err) and err > 0:
        return "%.*g ± %.2g" % (digits, value, err)
    return "%.*g" % (digits, value)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("json", help="output of `tausynth road fit --json`")
    ap.add_argument("-o", "--output", help="PNG to write (default: the JSON's name with .png)")
    ap.add_argument("--title", help="plot title")
    a = ap.parse_args()
    fit = load(a.json)
    out = a.output or os.path.splitext(a.json)[0] + ".png"

    try:
        import matplotlib
    except ImportError:
        # Another python3 may come first on PATH (pyenv, a venv); Debian's has python3-matplotlib.
        debian = "/usr/bin/python3"
        if os.path.exists(debian) and os.path.realpath(sys.executable) != os.path.realpath(debian):
            os.execv(debian, [debian] + sys.argv)
        fail("matplotlib is not installed (Debian: apt-get install python3-matplotlib)")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    om = [p[0] for p in fit["points"]]
    s = [p[1] for p in fit["points"]]
    lo, hi = min(om), max(om)
    grid = [lo * (hi / lo) ** (i / 399.0) for i in range(400)] if hi > lo else [lo]
    if lo < fit["Omega0"] < hi:
        grid = sorted(grid + [fit["Omega0"]])

    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    ax.axvspan(fit["band"][0], fit["band"][1], color="0.9", label="fitted band", zorder=0)
    ax.loglog(om, s, color="0.35", lw=0.6, label="Welch estimate", zorder=1)
    se = fit["stderr"]
    label = "fit: $S_g(\\Omega_0)$ = %s m$^3$, $n_1$ = %s, $n_2$ = %s" % (
        fmt_pm(fit["Sg0"], se.get("Sg0")), fmt_pm(fit["n1"], se.get("n1")), fmt_pm(fit["n2"], se.get("n2")))
    ax.loglog(grid, [model(fit, w) for w in grid], "r-", lw=1.8, label=label, zorder=2)
    ax.axvline(fit["Omega0"], color="b", ls="--", lw=0.8, label="$\\Omega_0$ = %.4g rad/m" % fit["Omega0"])
    ax.set_xlabel("spatial frequency $\\Omega$ (rad/m)")
    ax.set_ylabel("displacement PSD $S_g(\\Omega)$ (m$^3$)")
    title = a.title or "Road PSD" + (" (ISO 8608 class %s)" % fit["iso"] if fit["iso"] else "")
    ax.set_title(title)
    ax.grid(True, which="both", lw=0.3, alpha=0.6)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    tmp = out + ".tmp.%d.png" % os.getpid()
    try:
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, out)  # atomic: never a half-written PNG
    except OSError as e:
        fail("%s: cannot write: %s" % (out, e.strerror))
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    print(out)


if __name__ == "__main__":
    main()
