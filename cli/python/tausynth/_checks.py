"""Checks of the arguments of the tausynth module: a value is used as given or refused with a
ValueError (or TypeError) naming the argument and the accepted range, as the command line names
its flag (cli/contract/include/tausynth/contract/value_checks.h)."""

import math
import numbers

import numpy as np

MAX_GAMMA = 1e12  # synth::kMaxGamma (design.h)


def fmt(v):
    return "%g" % v if isinstance(v, float) else repr(v)


def number(v, name):
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise TypeError("%s: expected a number, got %s" % (name, type(v).__name__))
    v = float(v)
    if not math.isfinite(v):
        raise ValueError("%s: must be finite, got %s" % (name, fmt(v)))
    return v


def positive(v, name, unit=""):
    v = number(v, name)
    if not v > 0:
        raise ValueError("%s: must be > 0%s, got %s" % (name, " " + unit if unit else "", fmt(v)))
    return v


def non_negative(v, name, unit=""):
    v = number(v, name)
    if not v >= 0:
        raise ValueError("%s: must be >= 0%s, got %s" % (name, " " + unit if unit else "", fmt(v)))
    return v


def in_range(v, lo_exclusive, hi_inclusive, name, unit=""):
    v = number(v, name)
    if not (lo_exclusive < v <= hi_inclusive):
        raise ValueError("%s: must be in (%s, %s]%s, got %s" % (name, fmt(lo_exclusive), fmt(hi_inclusive),
                                                              " " + unit if unit else "", fmt(v)))
    return v


def integer(v, lo, hi, name):
    if isinstance(v, bool) or not isinstance(v, numbers.Integral):
        raise TypeError("%s: expected an integer, got %s" % (name, type(v).__name__))
    v = int(v)
    if not lo <= v <= hi:
        raise ValueError("%s: must be an integer in [%d, %d], got %d" % (name, lo, hi, v))
    return v


def gamma(v, name="gamma"):
    v = number(v, name)
    if not (0 < v <= MAX_GAMMA):
        raise ValueError("%s: must be in (0, %g] (an H-inf level), got %s" % (name, MAX_GAMMA, fmt(v)))
    return v


def delay(v, name, allow_zero):
    v = number(v, name)
    if v < 0 or (v == 0 and not allow_zero) or v > 10:
        raise ValueError("%s: must be a delay in %s0, 10] s, got %s" % (name, "[" if allow_zero else "(", fmt(v)))
    return v


def choice(v, choices, name):
    if not isinstance(v, str):
        raise TypeError("%s: expected a string (%s), got %s" % (name, ", ".join(choices), type(v).__name__))
    if v not in choices:
        raise ValueError("%s: expected %s, got %r" % (name, " or ".join(repr(c) for c in choices), v))
    return v


def boolean(v, name):
    if not isinstance(v, (bool, np.bool_)):
        raise TypeError("%s: expected True or False, got %s" % (name, type(v).__name__))
    return bool(v)


def matrix(v, name, shape=None, shape_text=None):
    """A finite 2-D float array; shape: (rows or None, cols or None)."""
    try:
        a = np.array(v, dtype=float)
    except (TypeError, ValueError) as e:
        raise TypeError("%s: expected a float array, got %s (%s)" % (name, type(v).__name__, e)) from None
    if a.ndim == 1 and shape is not None:
        # A vector is a single column, or a single row where that is the expected shape.
        if shape[0] == 1:
            a = a.reshape(1, -1)
        else:
            a = a.reshape(-1, 1)
    elif a.ndim == 0 and shape is not None and shape == (1, 1):
        a = a.reshape(1, 1)
    if a.ndim != 2:
        raise ValueError("%s: expected a 2-D array%s, got %d-D" % (name, " of shape " + shape_text if shape_text else "", a.ndim))
    if shape is not None:
        rows, cols = shape
        if (rows is not None and a.shape[0] != rows) or (cols is not None and a.shape[1] != cols):
            raise ValueError("%s: expected shape %s, got %s" % (name, shape_text, "(%d, %d)" % a.shape))
    if not np.all(np.isfinite(a)):
        raise ValueError("%s: every entry must be finite" % name)
    return a


def delays(v, name):
    try:
        a = np.array(v, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise TypeError("%s: expected a list of delays (s)" % name) from None
    for t in a:
        if not (math.isfinite(t) and 0 <= t <= 10):
            raise ValueError("%s: every delay must be in [0, 10] s, got %s" % (name, fmt(float(t))))
    return [float(t) for t in a]
