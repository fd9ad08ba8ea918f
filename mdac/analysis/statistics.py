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
    out = {"n": int(len(ok)), "of": int(len(values)), "mean": np.nan, "low": np.nan, "high": np.nan}
    if len(ok) == 0:
        return out
    out["mean"] = float(ok.mean())
    if len(ok) == 1 or np.all(ok == ok[0]):
        out["low"] = out["high"] = out["mean"]
        return out
    res = bootstrap(
        (ok,),
        np.mean,
        confidence_level=0.95,
        n_resamples=5000,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    out["low"], out["high"] = (
        float(res.confidence_interval.low),
        float(res.confidence_interval.high),
    )
    return out


def mean_difference(a, b, seed: int = 0) -> dict:
    """mean(a) - mean(b) over two independent sets of seeds, with a 95% percentile-bootstrap
    CI (each set resampled on its own, scipy.stats.bootstrap)."""
    return stratified_difference([a], [b], seed)


def stratified_difference(a_strata, b_strata, seed: int = 0) -> dict:
    """The mean over strata of mean(a_k) - mean(b_k): two arms compared within each stratum
    (e.g. each number of training levels) and the differences averaged, so every stratum
    counts the same however many seeds it holds, and an arm short of seeds in one stratum
    does not mix the strata's own differences into the arms'. 95% percentile-bootstrap CI,
    every set resampled on its own (scipy.stats.bootstrap); one stratum: ``mean_difference``.
    """
    from scipy.stats import bootstrap

    a = [np.asarray(x, dtype=float) for x in a_strata]
    b = [np.asarray(x, dtype=float) for x in b_strata]
    k = len(a)
    if k == 0 or len(b) != k:
        raise ValueError(f"strata: {len(a)} of one arm, {len(b)} of the other")
    fewest = min(len(x) for x in (*a, *b))
    n = int(min(sum(map(len, a)), sum(map(len, b))))
    out = {"n": n, "of": n, "mean": np.nan, "low": np.nan, "high": np.nan}
    if fewest == 0:
        return out
    out["mean"] = float(sum(x.mean() - y.mean() for x, y in zip(a, b, strict=True)) / k)
    if fewest < 2:  # one seed has no spread to resample: a mean, no interval
        return out
    if all(np.all(x == x[0]) for x in (*a, *b)):
        out["low"] = out["high"] = out["mean"]
        return out

    def statistic(*samples, axis=-1):
        pairs = zip(samples[:k], samples[k:], strict=True)
        return sum(x.mean(axis) - y.mean(axis) for x, y in pairs) / k

    res = bootstrap(
        (*a, *b),
        statistic,
        confidence_level=0.95,
        n_resamples=5000,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    out["low"], out["high"] = (
        float(res.confidence_interval.low),
        float(res.confidence_interval.high),
    )
    return out


def welch_p(a_strata, b_strata) -> float:
    """Two-sided p of Welch's t-test for ``stratified_difference``'s mean: the variance of a
    mean over K strata of differences, sum(s_a^2/n_a + s_b^2/n_b) / K^2, with the
    Welch-Satterthwaite degrees of freedom over all 2K sets; one stratum is Welch's own test
    (``scipy.stats.ttest_ind(equal_var=False)``). With 5 seeds a percentile bootstrap is
    lenient, so the report gives this p beside its interval. NaN with fewer than 2 seeds in
    a set, or no spread at all."""
    from scipy.stats import t

    sets = [np.asarray(x, dtype=float) for x in (*a_strata, *b_strata)]
    k = len(a_strata)
    if k == 0 or len(sets) != 2 * k or min(len(x) for x in sets) < 2:
        return float("nan")
    parts = [x.var(ddof=1) / len(x) / k**2 for x in sets]  # each set's share of the variance
    variance = sum(parts)
    if variance == 0:
        return float("nan")
    mean = (sum(x.mean() for x in sets[:k]) - sum(x.mean() for x in sets[k:])) / k
    dof = variance**2 / sum(v**2 / (len(x) - 1) for v, x in zip(parts, sets, strict=True))
    return float(2 * t.sf(abs(mean) / np.sqrt(variance), dof))


def holm(p_values) -> list[float]:
    """Holm's step-down adjusted p-values (family-wise error over all of them), in the
    order given; NaN stays NaN and is not counted. A dozen lines, so written here rather
    than adding statsmodels (``multipletests(method="holm")``) for it."""
    p = np.asarray(p_values, dtype=float)
    out = np.full(len(p), np.nan)
    finite = np.flatnonzero(np.isfinite(p))
    order = finite[np.argsort(p[finite], kind="stable")]
    m, running = len(order), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        out[i] = running
    return out.tolist()


def moving_average(x: np.ndarray, window: int) -> np.ndarray:
    """Trailing moving average (shorter at the start), so episode t uses episodes <= t."""
    c = np.cumsum(np.insert(x, 0, 0.0))
    n = np.arange(1, len(x) + 1)
    lo = np.maximum(n - window, 0)
    return (c[n] - c[lo]) / (n - lo)


def bootstrap_band(curves: np.ndarray, seed: int = 0, resamples: int = 1000):
    """Mean over seeds (rows) and its 95% percentile-bootstrap band, per column."""
    rng = np.random.default_rng(seed)
    pick = rng.integers(0, len(curves), size=(resamples, len(curves)))
    means = np.nanmean(curves[pick], axis=1)
    return np.nanmean(curves, 0), np.nanpercentile(means, 2.5, 0), np.nanpercentile(means, 97.5, 0)
