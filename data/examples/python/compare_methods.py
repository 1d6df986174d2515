#!/usr/bin/env python3
"""Theorem 1 against the Bessel-Legendre hierarchy on the paper's quarter car, from Python.

Designs a Controller-I-like gain by Theorem 1 (gamma = 11 at tau_bar = 26 ms, Eqs. 7-8), then asks
both certificates how far in tau_bar they certify that same gain at gamma = 11 (Theorem 1 with K
fixed, Eqs. 27 and 19; the hierarchy of order N), and compares both with the gain's true H-inf
norm of the delayed loop against tau (sim's exact norm): the delay where the true norm reaches
gamma is what an exact certificate would give. With --design-bessel-legendre, also designs a gain
by bessel_legendre (minutes on a busy machine) and plots its norm.

Writes norm_vs_tau.png (matplotlib, Agg backend) and prints one line per method.
Usage: PYTHONPATH=build/python python3 data/examples/python/compare_methods.py [--out DIR] [--order N]
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tausynth as ts  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="folder of norm_vs_tau.png (default: .)")
    ap.add_argument("--order", type=int, default=2, help="order N of the Bessel-Legendre hierarchy (default 2)")
    ap.add_argument("--design-bessel-legendre", action="store_true", help="also design a gain by bessel_legendre")
    args = ap.parse_args()

    car = ts.Plant.quarter_car()
    gamma = 11.0
    d = ts.design(car, gamma=gamma, tau_bar=0.026, method="theorem1")
    print("design:", d)
    if not d.certified:
        print("compare_methods: the Theorem 1 design is not certified", file=sys.stderr)
        return 1

    # How far each certificate certifies this gain at gamma (an LMI each: a true bracket).
    t1 = ts.search_max_tau_bar(car, gamma=gamma, gain=d.K, method="theorem1", validate=False)
    bl = ts.search_max_tau_bar(car, gamma=gamma, gain=d.K, method="bessel_legendre", order=args.order, validate=False)

    # The gain's true norm against tau, up to 95 % of its delay margin.
    margin = ts.analyze(car, d.K, points=2).delay_margin
    taus = np.linspace(0.0, 0.95 * min(margin, 0.2), 60)
    norm = ts.analyze(car, d.K, taus=taus).hinf
    reaches = taus[np.argmax(norm >= gamma)] if np.any(norm >= gamma) else float("nan")

    print("theorem1 certifies K up to tau_bar = %.2f ms" % (1e3 * t1.best_certified))
    print("bessel_legendre (order %d) certifies K up to tau_bar = %.2f ms" % (args.order, 1e3 * bl.best_certified))
    print("true norm reaches gamma = %g at tau = %.2f ms (grid); delay margin %.2f ms" % (gamma, 1e3 * reaches, 1e3 * margin))

    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(1e3 * taus, norm, label="true H-inf norm of the Theorem 1 gain")
    if args.design_bessel_legendre:
        b = ts.design(car, gamma=gamma, tau_bar=bl.best_certified, method="bessel_legendre", order=args.order)
        print("bessel_legendre design:", b)
        ax.plot(1e3 * taus, ts.analyze(car, b.K, taus=taus).hinf, label="true norm of the bessel_legendre gain")
    ax.axhline(gamma, color="k", lw=0.8, ls=":", label="gamma = %g" % gamma)
    ax.axvline(1e3 * t1.best_certified, color="C1", ls="--", label="theorem1 certifies up to %.1f ms" % (1e3 * t1.best_certified))
    ax.axvline(1e3 * bl.best_certified, color="C2", ls="--",
               label="bessel_legendre (N = %d) up to %.1f ms" % (args.order, 1e3 * bl.best_certified))
    ax.set_xlabel("input delay tau (ms)")
    ax.set_ylabel("H-inf norm w -> z")
    ax.set_ylim(0, 3 * gamma)
    ax.legend(fontsize=8)
    ax.set_title("Quarter car: certified delay bounds of one gain at gamma = %g" % gamma)
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "norm_vs_tau.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
