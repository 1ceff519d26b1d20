"""The table numbers: the mean of per-seed values with its percentile bootstrap interval over
seeds (scripts/report's docstring has the method)."""

import math
import statistics

import numpy as np

BOOTSTRAP_RESAMPLES = 10000
BOOTSTRAP_SEED = 12345
CONFIDENCE = 0.95


def _interval(replicates):
    tail = 100.0 * (1.0 - CONFIDENCE) / 2.0
    lo, hi = np.percentile(replicates, [tail, 100.0 - tail])
    return float(lo), float(hi)


def stat(seeds, values, **extra):
    """The mean of per-seed values with its bootstrap interval; None when there are none.

    `seeds` and `values` are parallel; NaN values (a seed without the metric) are dropped."""
    pairs = [(s, v) for s, v in zip(seeds, values) if not math.isnan(v)]
    if not pairs:
        return None
    v = np.array([p[1] for p in pairs], dtype=float)
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    idx = rng.integers(0, len(v), size=(BOOTSTRAP_RESAMPLES, len(v)))
    lo, hi = _interval(v[idx].mean(axis=1))
    return {"mean": statistics.fmean(v.tolist()), "lo": lo, "hi": hi, "n": len(v),
            "std": statistics.stdev(v.tolist()) if len(v) > 1 else 0.0,
            "seeds": [p[0] for p in pairs], "values": v.tolist(), **extra}


def ratio_of_means_stat(x, r):
    """100 * mean(x) / mean(r), x and r resampled independently (first x, then r)."""
    x, r = np.array(x, dtype=float), np.array(r, dtype=float)
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    ix = rng.integers(0, len(x), size=(BOOTSTRAP_RESAMPLES, len(x)))
    ir = rng.integers(0, len(r), size=(BOOTSTRAP_RESAMPLES, len(r)))
    lo, hi = _interval(100.0 * x[ix].mean(axis=1) / r[ir].mean(axis=1))
    return {"mean": 100.0 * statistics.fmean(x.tolist()) / statistics.fmean(r.tolist()),
            "lo": lo, "hi": hi, "n": len(x), "n_always_right": len(r),
            "method": "ratio_of_means"}
