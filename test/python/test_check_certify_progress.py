"""check and certify take progress= (called with the counts) and stop on Ctrl-C with
KeyboardInterrupt through the stop token, as the other long calls do."""

import _thread
import json

import pytest

import tausynth as ts

K1 = [[-3292.0, -6361.0, -10125.0, -20.0]]


def lines_file(tmp_path, count, copies=1):
    """A JSON Lines file of `count` certified designs (the delay-free BRL at gamma 8, 9, ...), each
    `copies` times as points of their own."""
    lines = []
    for k in range(count):
        d = ts.design(ts.Plant.quarter_car(), method="brl", gamma=8.0 + k, validate=False)
        assert d.certified
        for c in range(copies):
            line = d.to_dict()
            line.update({"mode": "design", "point": {"gamma": 8.0 + k, "copy": c}})  # a sweep's line names its point
            lines.append(json.dumps(line) + "\n")
    path = tmp_path / ("designs%d.jsonl" % (count * copies))
    path.write_text("".join(lines))
    return path


def test_check_progress_counts_and_interrupt(tmp_path):
    path = lines_file(tmp_path, 6)
    events = []
    r = ts.check(str(path), progress=events.append)
    assert r.passed and len(r.designs) == 6
    assert [e["done"] for e in events] == [1, 2, 3, 4, 5, 6]
    assert {e["total"] for e in events} == {6} and all(e["kind"] == "design" and e["certified"] for e in events)
    assert events[0]["detail"] == "%s:1" % path and events[-1]["elapsed_s"] >= events[0]["elapsed_s"]
    # Ctrl-C at the first design: no result is returned, and the check stops before the next
    # design (each re-validated in the simulator, validate=True): at most the design under way
    # when the stop arrived reports after the first, of the 60.
    many = lines_file(tmp_path, 6, copies=10)
    whole = ts.check(str(many), validate=True)
    assert whole.passed and len(whole.designs) == 60
    seen = []

    def ctrl_c(event):
        seen.append(event)
        _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt):
        ts.check(str(many), validate=True, progress=ctrl_c)
    assert 1 <= len(seen) <= 2, [e["done"] for e in seen]
    with pytest.raises(TypeError, match="progress: expected a callable"):
        ts.check(str(path), progress=3)


def test_certify_progress_and_interrupt():
    car = ts.Plant.quarter_car()
    events = []
    c = ts.certify(car, K1, gamma=11.0, tau_bar=0.026, progress=events.append)
    assert c.certified
    solves = [e for e in events if e["kind"] == "solve"]
    assert len(solves) == c.solver.solves >= 1
    assert [e["done"] for e in solves] == sorted(e["done"] for e in solves)
    # The Bessel-Legendre certificate of a given gain (order 6 over 3 pieces: seconds), stopped at
    # its first event: the solve returns within an iteration, a small part of the whole work.
    # Counted in progress events, not in seconds, so the machine's load does not enter.
    kw = dict(gamma=11.0, tau_bar=0.09, method="bessel_legendre", order=6, pieces=3)
    whole_events = []
    assert ts.certify(car, K1, progress=whole_events.append, **kw).certified
    seen = []

    def ctrl_c(event):
        seen.append(event)
        _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt):
        ts.certify(car, K1, progress=ctrl_c, **kw)
    assert seen and len(seen) < 0.5 * len(whole_events), (len(seen), len(whole_events))
    # The module is usable afterwards, with the same answer.
    again = ts.certify(car, K1, gamma=11.0, tau_bar=0.026)
    assert again.certified and again.certificate_margin == c.certificate_margin
