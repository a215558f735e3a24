# SPDX-License-Identifier: MIT
"""kcsteer from Python: suspension K&C and steering-system design (docs/python.md).

    import kcsteer
    d = kcsteer.load("designs/sedan.yaml")
    d["front.roll_steer"]            # SI: rad of steer per rad of roll
    d.budget(ay=0.3)                 # the understeer budget at 0.3 g, rows in deg/g
    d.evaluate({"front.roll_steer": x}, metrics=["K_deg_per_g"])   # many designs at once

Units: design fields are read and written in SI, as the library stores them (radians,
N/rad, m; Design.field_info(path) gives the unit); accelerations given to the analyses are
in g, as on the command line; speeds are in m/s, or text with a unit ("100 km/h"); every
result name ends with its unit. Every number comes from the C library: there is no physics
in this package.
"""

import os

import numpy as np

from . import _kcsteer
from ._kcsteer import Error
from ._results import Budget, EvalResult, ExploreResult, OptimiseResult

__all__ = ["load", "Design", "Error", "optimise", "explore", "metrics", "Budget", "EvalResult",
           "OptimiseResult", "ExploreResult"]
__version__ = _kcsteer.version

_G = _kcsteer.G_MPS2


def _mps2(g, what):
    try:
        return float(g) * _G
    except (TypeError, ValueError):
        raise TypeError("%s is an acceleration in g (a number), not %r" % (what, g)) from None


def load(source, name="<string>"):
    """A Design from a design file (a path) or from design YAML text (anything with a line
    break that is not a file). Raises kcsteer.Error with the diagnostics
    (FILE:LINE:COLUMN: error: ...) for a design `kcsteer check` refuses."""
    if isinstance(source, os.PathLike):
        return Design(_kcsteer.load_file(source))
    if not isinstance(source, str):
        raise TypeError("load takes a path or YAML text, not %s" % type(source).__name__)
    if "\n" in source and not os.path.exists(source):
        return Design(_kcsteer.parse(source, name))
    return Design(_kcsteer.load_file(source))


def metrics():
    """Every metric evaluate() and the specs know: a list of (name, unit, description)."""
    return _kcsteer.metrics()


class Design:
    """A loaded design. d[path] reads and writes a numeric field by its design path, in SI;
    the analyses use the values as edited (reset() restores the file's)."""

    def __init__(self, c):
        self._c = c

    name = property(lambda self: self._c.name, doc="the design's name")
    path = property(lambda self: self._c.path, doc="the file it came from")

    def __getitem__(self, path):
        return self._c[path]

    def __setitem__(self, path, value):
        self._c[path] = value

    def __repr__(self):
        return "kcsteer.Design(%r, %r)" % (self.name, self.path)

    def fields(self):
        """The paths of every numeric design field."""
        return self._c.fields()

    def field_info(self, path):
        """{path, si_unit, default_unit, default_scale, range} of one field: si = number in
        default_unit * default_scale."""
        return self._c.field_info(path)

    def warnings(self):
        """The values outside the ranges seen on production vehicles, as `kcsteer check`."""
        return self._c.warnings()

    def reset(self):
        """Undo every d[path] = value."""
        self._c.reset()

    def budget(self, ay=0.0, ax=0.0, speed=None):
        """The understeer budget at lateral acceleration ay and longitudinal acceleration ax
        (g; ax needs drive: or brakes: in the design) as a Budget (rows in deg/g)."""
        return Budget(self._c._budget(_mps2(ay, "ay"), _mps2(ax, "ax"), speed))

    def metric(self, name, ay=0.0, ax=0.0, speed=None):
        """One metric (kcsteer.metrics()) in the unit its name ends with; NaN where it does
        not exist (the critical speed of an understeering design)."""
        return self._c._metric(name, _mps2(ay, "ay"), _mps2(ax, "ax"), speed)

    def dynamics(self, speeds):
        """The 2-DOF model (effective axle stiffnesses of the 0 g budget) at each speed
        (m/s, or text with a unit): a dict of numpy arrays, the eigenvalues, natural and
        damped frequency, damping ratio and the steady-state gains per road-wheel steer."""
        if isinstance(speeds, (str, int, float)):
            speeds = [speeds]
        return self._c._dynamics(list(np.asarray(speeds, dtype=object).ravel()))

    def steering(self, speed=None, ay_max=1.0, ay_step=0.05):
        """The power-steering curves (`kcsteer steering`): "vs_ay" (torques, pressure,
        angles against ay from 0 to ay_max g), "valve" and "parking", dicts of numpy arrays."""
        return self._c._steering(speed, _mps2(ay_max, "ay_max"), _mps2(ay_step, "ay_step"))

    def sweep(self, test="constant-radius", radius_m=100.0, speed=None, steering_wheel_angle_rad=0.0,
              ay_max=None, ay_step=0.01):
        """The quasi-static steady-state sweep (`kcsteer sweep`, ISO 4138): a dict of numpy
        arrays, one value per ay step (SI, names with units), and "summary" (why it
        stopped, the limit). ay_max None: 0.8 g with linear tyres, 1.5 g with a saturating
        one. Ctrl-C stops it (KeyboardInterrupt)."""
        return self._c._sweep(test, radius_m, speed, steering_wheel_angle_rad,
                              0.0 if ay_max is None else _mps2(ay_max, "ay_max"),
                              _mps2(ay_step, "ay_step"))

    def evaluate(self, params, metrics, ay=0.0, ax=0.0, speed=None, path="auto", chunk=65536, out=None):
        """Evaluate many variants of this design at once.

        params   {field path: array (SI) or scalar}: one design per index; arrays of equal
                 length, scalars repeated. Contiguous float64 arrays are read in place.
        metrics  metric names (kcsteer.metrics()).
        path     "auto": the batch API where it covers the metrics and fields, else the
                 scalar path (the same values); "batch" or "scalar" to insist.
        out      None, or {metric: array} with one preallocated array per metric (writeable,
                 contiguous float64, one value per design, sharing no memory with an input
                 or another output): written in place and returned in the result, so a
                 loop that evaluates batch after batch allocates (and first-touches) no
                 output memory. TypeError for a non-dict, non-array or non-float64 entry,
                 ValueError for a wrong shape, a non-contiguous or read-only array, an
                 overlap, a missing metric or an extra key.
        Returns an EvalResult: metric -> numpy array, .status (0 = ok per design), .path.
        The GIL is released while it computes; Ctrl-C stops it between chunks."""
        if isinstance(metrics, str):
            metrics = [metrics]
        fields = tuple(params.keys())
        values, status, used = self._c._evaluate(fields, tuple(params[f] for f in fields),
                                                 tuple(metrics), _mps2(ay, "ay"), _mps2(ax, "ax"),
                                                 speed, chunk, path, out)
        return EvalResult(values, status, used)


def optimise(spec, starts=1, max_iter=100):
    """Optimise a target spec (docs/spec-format.md) as `kcsteer optimise` does: an
    OptimiseResult (met, values, violations, ...). kcsteer.Error for a spec or base design
    that is refused; Ctrl-C stops the solve (KeyboardInterrupt)."""
    return OptimiseResult(_kcsteer.optimise(os.fspath(spec), starts, max_iter))


def explore(spec, method="montecarlo", samples=1000, seed=1, distribution="normal"):
    """Sample a spec's free parameters (grid, sobol, lhs or montecarlo, as `kcsteer
    explore`) and evaluate its targets on every sample: an ExploreResult with the samples,
    the values, which samples meet every target and summary statistics. Ctrl-C stops it."""
    return ExploreResult(_kcsteer.explore(os.fspath(spec), method, samples, seed, distribution))
