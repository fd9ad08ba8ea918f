"""The report's statistics over seeds: a run is one sample, so every figure is a mean over
seeds with a bootstrap interval over seeds (percentile method, fixed resampling seed, so a
report rebuilt from the same runs is the same to the byte)."""

from __future__ import annotations

import numpy as np


def mean_ci(values, seed: int = 0) -> dict:
    """Mean over seeds with a 95% percentile-bootstrap CI (scipy.stats.bootstrap); NaNs
    (a seed that never got there) are left out and counted."""
    from scipy.stats import bootstrap

    values = np.asarray(values, dtype=float)
    ok = values[np.isfinite(values)]
    out = {"n": int(len(ok)), "of": int(len(values)), "mean": np.nan, "low": np.nan,
           "high": np.nan}  # fmt: skip
    if len(ok) == 0:
        return out
    out["mean"] = float(ok.mean())
    if len(ok) == 1 or np.all(ok == ok[0]):
        out["low"] = out["high"] = out["mean"]
        return out
    res = bootstrap((ok,), np.mean, confidence_level=0.95, n_resamples=5000,
                    method="percentile", rng=np.random.default_rng(seed))  # fmt: skip
    out["low"], out["high"] = (
        float(res.confidence_interval.low),
        float(res.confidence_interval.high),
    )
    return out


def mean_difference(a, b, seed: int = 0) -> dict:
    """mean(a) - mean(b) over two independent sets of seeds, with a 95% percentile-bootstrap
    CI (each set resampled on its own, scipy.stats.bootstrap)."""
    from scipy.stats import bootstrap

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    out = {"n": int(min(len(a), len(b))), "of": int(min(len(a), len(b))),
           "mean": float(a.mean() - b.mean())}  # fmt: skip
    if min(len(a), len(b)) < 2:  # one seed has no spread to resample: a mean, no interval
        out["low"] = out["high"] = np.nan
        return out
    if np.all(a == a[0]) and np.all(b == b[0]):
        out["low"] = out["high"] = out["mean"]
        return out
    res = bootstrap((a, b), lambda x, y, axis=-1: x.mean(axis) - y.mean(axis),
                    confidence_level=0.95, n_resamples=5000, method="percentile",
                    rng=np.random.default_rng(seed))  # fmt: skip
    out["low"], out["high"] = (
        float(res.confidence_interval.low),
        float(res.confidence_interval.high),
    )
    return out


def _smooth(x: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average (shorter at the start), so episode t uses episodes <= t."""
    c = np.cumsum(np.insert(x, 0, 0.0))
    n = np.arange(1, len(x) + 1)
    lo = np.maximum(n - window, 0)
    return (c[n] - c[lo]) / (n - lo)


def _band(curves: np.ndarray, seed: int = 0, resamples: int = 1000):
    """Mean over seeds (rows) and its 95% percentile-bootstrap band, per column."""
    rng = np.random.default_rng(seed)
    pick = rng.integers(0, len(curves), size=(resamples, len(curves)))
    means = np.nanmean(curves[pick], axis=1)
    return np.nanmean(curves, 0), np.nanpercentile(means, 2.5, 0), np.nanpercentile(means, 97.5, 0)
