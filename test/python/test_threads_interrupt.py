"""Long calls release the GIL (two threads' solves overlap in time), Ipopt solves take turns
(two threads on solver="ipopt" both finish, with the single-thread answer), progress= receives
the library's events, and Ctrl-C (KeyboardInterrupt) stops a long search and a sweep through the
stop token, leaving no partial file."""

import _thread
import json
import os
import threading
import time

import numpy as np
import pytest

import tausynth as ts
from conftest import run_cli


def test_two_threads_solves_overlap_in_time():
    car = ts.Plant.quarter_car()
    spans, results = {}, {}

    def work(name):
        t0 = time.monotonic()
        results[name] = ts.design(car, gamma=11.0, tau_bar=0.03, random_starts=2, validate=False,
                                  paper_seeds=False, seed=1 if name == "a" else 2)
        spans[name] = (t0, time.monotonic())

    threads = [threading.Thread(target=work, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = spans["a"], spans["b"]
    # With the GIL held for a whole call, the second call could start only after the first ended.
    assert max(a0, b0) < min(a1, b1)
    # And the answers are those of one thread at a time.
    alone = ts.design(car, gamma=11.0, tau_bar=0.03, random_starts=2, validate=False, paper_seeds=False, seed=1)
    np.testing.assert_array_equal(results["a"].K, alone.K)


def test_ipopt_solves_take_turns():
    car = ts.Plant.quarter_car()
    out = {}

    def work(name):
        out[name] = ts.design(car, method="brl", solver="ipopt", validate=False)

    threads = [threading.Thread(target=work, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out["a"].solver.backend == "ipopt" and out["a"].certified and out["b"].certified
    np.testing.assert_array_equal(out["a"].K, out["b"].K)


def test_progress_receives_events():
    events = []
    d = ts.design(ts.Plant.quarter_car(), gamma=11.0, tau_bar=0.026, validate=False, progress=events.append)
    solves = [e for e in events if e["kind"] == "solve"]
    # One "solve" event per backend solve: the summary's count.
    assert len(solves) == d.solver.solves and len(solves) >= 1
    assert set(events[0]) == {"kind", "detail", "done", "total", "certified", "best", "elapsed_s"}


def test_a_raising_progress_callable_stops_the_call():
    def boom(event):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        ts.search_min_gamma(ts.Plant.quarter_car(), tau_bar=0.03, method="bessel_legendre", progress=boom)


def interrupt_after(seconds):
    timer = threading.Timer(seconds, _thread.interrupt_main)
    timer.start()
    return timer


def test_interrupt_stops_a_long_search(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # A Bessel-Legendre min-gamma search takes tens of seconds on the quarter car; 0.5 s in, Ctrl-C.
    events = []
    timer = interrupt_after(0.5)
    try:
        with pytest.raises(KeyboardInterrupt):
            ts.search_min_gamma(ts.Plant.quarter_car(), tau_bar=0.04, method="bessel_legendre", progress=events.append)
    finally:
        timer.cancel()
    # It stopped while working (events arrived), and the module is usable afterwards.
    assert events and events[-1]["elapsed_s"] < 5.0
    # A long design (the Bessel-Legendre gain search) stops the same way, and save() never ran.
    timer = interrupt_after(0.5)
    try:
        with pytest.raises(KeyboardInterrupt):
            ts.design(ts.Plant.quarter_car(), method="bessel_legendre", gamma=11.0, tau_bar=0.04).save("never.json")
    finally:
        timer.cancel()
    assert not os.path.exists("never.json")
    assert ts.design(ts.Plant.quarter_car(), method="brl", validate=False).certified


SWEEP_TOML = """
[plant]
type = "quarter_car"
[design]
method = "theorem1"
[sweep]
gamma = [9.0, 11.0, 15.0]
tau_bar = [0.01, 0.02, 0.026, 0.03]
"""


def test_interrupt_leaves_whole_lines_and_resume_finishes(tmp_path):
    cfg = tmp_path / "sweep.toml"
    cfg.write_text(SWEEP_TOML)
    out = tmp_path / "sweep.jsonl"

    def ctrl_c_after_the_first_point(event):
        # Ctrl-C as soon as one point is finished (whatever the machine's speed): the signal is
        # seen by the module's next poll, while the other thread's point is still running.
        if event["kind"] == "point":
            _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt):
        ts.sweep(cfg, out=out, jobs=2, validate=False, progress=ctrl_c_after_the_first_point)
    text = out.read_text()
    lines = text.splitlines()
    assert text.endswith("\n")  # no partial last line
    assert 1 <= len(lines) < 12
    for line in lines:
        assert json.loads(line)["solver"]["termination"] == "converged"
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".")]  # no temp file left
    # Resumed, the sweep runs the rest: every point of the grid once, as `tausynth check -c` gates it.
    r = ts.sweep(cfg, out=out, jobs=2, resume=True, validate=False)
    assert r.resumed == len(lines) and r.run == 12 - len(lines) and r.points == 12
    run_cli("check", "-c", cfg, out, "-q", expect=(0, 1))
    j = json.loads(run_cli("check", "-c", cfg, out, "--json", "-q", expect=(0, 1)).stdout)
    assert j["complete"] is True and j["missing"] == [] and j["duplicated"] == []
