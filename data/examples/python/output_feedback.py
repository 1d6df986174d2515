#!/usr/bin/env python3
"""Static output feedback on the paper's quarter car, from Python.

Measures two of the four states, y = C2 x (the suspension deflection x1 and the tyre deflection
x3), designs u(t) = F y(t - tau) by the Bessel-Legendre method at gamma = 6, tau_bar = 26 ms,
saves the design file (which `tausynth check` re-verifies) and analyses the loop: its exact delay
margin and true H-inf norm against tau, beside the published state-feedback Controller I's.

Usage: PYTHONPATH=build/python python3 data/examples/python/output_feedback.py [--out DIR]
"""

import argparse
import os
import sys

import numpy as np

import tausynth as ts

CONTROLLER_I = [[-3292.0, -6361.0, -10125.0, -20.0]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=".", help="folder of output_feedback.json (default: .)")
    args = ap.parse_args()

    car = ts.Plant.quarter_car(C2=[[1, 0, 0, 0], [0, 0, 1, 0]])
    d = ts.design(car, gamma=6.0, tau_bar=0.026, controller=ts.Controller(type="static_output"), validate=False)
    print("design:", d)
    if not d.certified:
        print("output_feedback: the design is not certified: %s" % d.certificate_message, file=sys.stderr)
        return 1
    path = os.path.join(args.out, "output_feedback.json")
    d.save(path)
    print("F = %s (K = F C2 = %s), saved to %s; check: %s" % (np.array2string(d.controller.F, precision=1),
                                                             np.array2string(d.K, precision=1), path, ts.check(path)))
    taus = np.linspace(0.0, 0.026, 5)
    a = ts.analyze(car, d, taus=taus)
    ref = ts.analyze(ts.Plant.quarter_car(), CONTROLLER_I, taus=taus)
    print("output feedback: delay margin %.2f ms, worst true norm on [0, 26 ms] %.4f" %
          (1e3 * a.delay_margin, np.nanmax(a.hinf)))
    print("Controller I (state feedback): delay margin %.2f ms, worst true norm on [0, 26 ms] %.4f" %
          (1e3 * ref.delay_margin, np.nanmax(ref.hinf)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
