"""The chattering pressure-relief-valve model (Hős & Champneys, Fotsch) from Python.

A thin layer over the Rust library: the native event-accurate simulator with the chatter
bypass, the thesis's analyses (orbit, border orbit, Poincaré sections, bifurcation diagrams),
regime classification and regime maps that run on all local cores or on a Dask cluster, and
the path of the packaged FMUs. Results are NumPy arrays (structured, float64 unless said
otherwise) holding exactly the bits the library computed. Bad input raises ``ValueError``
with the message the ``valve`` command prints; a failed simulation raises ``RuntimeError``.
There is no global state: every call takes its parameters and options.

>>> import relief_valve as rv
>>> run = rv.simulate(rv.Params(q=0.01), t_end=5.0, dt=1e-3)
>>> run.samples["pressure"].dtype
dtype('float64')
"""

from . import _native
from ._analysis import (
    EVENT_KINDS,
    Bifurcation,
    Regime,
    Trajectory,
    bifurcation,
    border,
    orbit,
    poincare,
    regime,
    simulate,
)
from ._fmu import fmu_path
from ._maps import REGIME_KINDS, RegimeMap, regime_chunk, regime_map
from ._options import MAX_POINTS_UNFORCED, THESIS_SECTION, Params, RegimeOptions, Solver

__version__: str = _native.__version__

__all__ = [
    "__version__",
    "Params",
    "Solver",
    "RegimeOptions",
    "THESIS_SECTION",
    "MAX_POINTS_UNFORCED",
    "EVENT_KINDS",
    "REGIME_KINDS",
    "Trajectory",
    "Bifurcation",
    "Regime",
    "RegimeMap",
    "simulate",
    "orbit",
    "border",
    "poincare",
    "bifurcation",
    "regime",
    "regime_map",
    "regime_chunk",
    "fmu_path",
]
