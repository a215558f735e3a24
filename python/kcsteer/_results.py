# SPDX-License-Identifier: MIT
"""Result objects of the kcsteer package: plain containers of what the C library returned."""

import math

import numpy as np


class Budget(dict):
    """The understeer budget: a dict of rows, name -> {"front_deg_per_g", "rear_deg_per_g",
    "K_share_deg_per_g"}, in the order of `kcsteer budget` (the traction rows follow when
    ax != 0), and "total" (Df, Dr and K). `.summary` holds the scalars under the names of
    `kcsteer budget --format json` (K_deg_per_g, characteristic_speed_mps, ...; None where a
    speed does not exist)."""

    def __init__(self, raw):
        super().__init__()
        terms = raw.pop("terms") + raw.pop("traction_terms")
        for t in terms:
            self[t["name"]] = {"front_deg_per_g": t["front_deg_per_g"],
                               "rear_deg_per_g": t["rear_deg_per_g"],
                               "K_share_deg_per_g": t["front_deg_per_g"] - t["rear_deg_per_g"]}
        self["total"] = {"front_deg_per_g": raw["Df_deg_per_g"],
                         "rear_deg_per_g": raw["Dr_deg_per_g"],
                         "K_share_deg_per_g": raw["K_deg_per_g"]}
        self.summary = raw

    @property
    def K_deg_per_g(self):
        """The understeer gradient K = Df - Dr, deg/g (> 0 understeer)."""
        return self.summary["K_deg_per_g"]

    def records(self):
        """The rows as a list of flat dicts (pandas.DataFrame(b.records()) makes a table)."""
        return [dict(contribution=name, **row) for name, row in self.items()]


class EvalResult(dict):
    """What Design.evaluate returns: metric name -> numpy array (one value per design, in the
    unit of the metric's name, NaN where the metric does not exist or the design failed).
    `.status` holds each design's library status (0 = ok) and `.path` says which path ran
    ("batch" or "scalar")."""

    def __init__(self, values, status, path):
        super().__init__(values)
        self.status = status
        self.path = path


class OptimiseResult:
    """The outcome of kcsteer.optimise.

    met         True when every target is met
    values      free parameter path -> optimum, SI (the field's unit, Design.field_info)
    params      per free parameter: base, optimum, lower, upper (SI), active_bound
    targets     per target: metric, wanted, base, achieved, margin, violation (metric's
                unit; None where a speed does not exist), met, limited_by
    violations  metric -> violation of each target not met (metric's unit)
    message     the library's plain-English outcome; elastic: the targets conflict
    """

    def __init__(self, raw):
        self.__dict__.update(raw)
        self.values = {p["path"]: p["optimum"] for p in raw["params"]}
        self.violations = {t["metric"]: t["violation"] for t in raw["targets"] if not t["met"]}

    def __repr__(self):
        return "OptimiseResult(met=%r, values=%r, violations=%r)" % (self.met, self.values,
                                                                     self.violations)


def _quantiles(v, ps):
    return {"p%g" % (100 * p): float(np.quantile(v, p)) for p in ps} if v.size else \
        {"p%g" % (100 * p): None for p in ps}


class ExploreResult:
    """The outcome of kcsteer.explore: every sample and every target's metric.

    params, metrics   names of the free parameters and of the targets' metrics
    samples           array (n, params), SI
    values            array (n, metrics), each metric's unit; NaN where it does not exist
    met               bool array (n,): the sample meets every target
    yield_fraction    met.mean()
    stats             metric -> {n, n_nan, mean, std, min, max, p5, p50, p95}; the
                      statistics of the finite values (None when there are none)
    column(name)      the samples or values of one parameter or metric
    """

    def __init__(self, raw):
        self.__dict__.update(raw)
        self.yield_fraction = float(self.met.mean()) if self.met.size else math.nan
        self.stats = {}
        for k, name in enumerate(self.metrics):
            col = self.values[:, k]
            v = col[np.isfinite(col)]
            s = {"n": int(v.size), "n_nan": int(col.size - v.size)}
            if v.size:
                s.update(mean=float(v.mean()), std=float(v.std(ddof=1)) if v.size > 1 else None,
                         min=float(v.min()), max=float(v.max()))
            else:
                s.update(mean=None, std=None, min=None, max=None)
            s.update(_quantiles(v, (0.05, 0.5, 0.95)))
            self.stats[name] = s

    def column(self, name):
        if name in self.params:
            return self.samples[:, self.params.index(name)]
        if name in self.metrics:
            return self.values[:, self.metrics.index(name)]
        raise KeyError("no parameter or metric %r in this study (parameters: %s; metrics: %s)"
                       % (name, ", ".join(self.params), ", ".join(self.metrics)))

    def __repr__(self):
        return "ExploreResult(%d samples, yield %.4g)" % (len(self.met), self.yield_fraction)
