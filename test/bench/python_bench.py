#!/usr/bin/env python3
"""Benchmark of the Python module (not a test: figures depend on the machine).

  1. Two threads against one: the same N Theorem 1 designs of the quarter car run one after the
     other on one thread, then split over two threads (the GIL is released during a call); the
     ratio of the wall times, median over --repeats. On 2 idle cores it should be >= 1.6.
  2. Interrupt latency: a Bessel-Legendre min-gamma search (tens of seconds) is interrupted by
     Ctrl-C (_thread.interrupt_main) after 0.5 s; the time from the interrupt to the
     KeyboardInterrupt in the caller, median over --repeats. Should be well under 1 s.

Usage: PYTHONPATH=build/python /usr/bin/python3 test/bench/python_bench.py [--designs 8] [--repeats 5]
"""

import _thread
import argparse
import os
import statistics
import threading
import time

import tausynth as ts


def designs(car, seeds):
    for s in seeds:
        ts.design(car, gamma=11.0, tau_bar=0.03, seed=s, random_starts=2, paper_seeds=False, validate=False)


def thread_ratio(car, n):
    seeds = list(range(1, n + 1))
    t0 = time.perf_counter()
    designs(car, seeds)
    one = time.perf_counter() - t0
    halves = [seeds[0::2], seeds[1::2]]
    threads = [threading.Thread(target=designs, args=(car, h)) for h in halves]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    two = time.perf_counter() - t0
    return one, two


def interrupt_latency(car, after_s):
    sent = {}

    def fire():
        sent["t"] = time.perf_counter()
        _thread.interrupt_main()

    timer = threading.Timer(after_s, fire)
    timer.start()
    try:
        ts.search_min_gamma(car, tau_bar=0.04, method="bessel_legendre", validate=False)
    except KeyboardInterrupt:
        return time.perf_counter() - sent["t"]
    finally:
        timer.cancel()
    raise RuntimeError("the search ended before the interrupt; raise --after")


def main():
    ap = argparse.ArgumentParser(description="tausynth Python module benchmark")
    ap.add_argument("--designs", type=int, default=8)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--after", type=float, default=0.5, help="seconds before the interrupt")
    a = ap.parse_args()
    car = ts.Plant.quarter_car()
    print("tausynth %s, %d cores available" % (ts.__version__, len(os.sched_getaffinity(0))))
    ratios = []
    for _ in range(a.repeats):
        one, two = thread_ratio(car, a.designs)
        ratios.append(one / two)
        print("  %d designs: one thread %.2f s, two threads %.2f s, ratio %.2f" % (a.designs, one, two, one / two))
    print("two threads / one thread speed ratio: median %.2f (min %.2f, max %.2f) over %d repeats"
          % (statistics.median(ratios), min(ratios), max(ratios), a.repeats))
    lat = [interrupt_latency(car, a.after) for _ in range(a.repeats)]
    print("interrupt latency: median %.0f ms (min %.0f, max %.0f) over %d repeats"
          % (1e3 * statistics.median(lat), 1e3 * min(lat), 1e3 * max(lat), a.repeats))


if __name__ == "__main__":
    main()
