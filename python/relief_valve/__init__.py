"""The chattering pressure-relief-valve model (Hős & Champneys, Fotsch) from Python.

A thin layer over the Rust library: the native event-accurate simulator with the chatter
bypass, the thesis's analyses (orbit, border orbit, Poincaré sections, bifurcation diagrams),
regime classification and regime maps that run on all local cores or on a Dask cluster, and
the path of the packaged FMUs. A real valve (hydraulics.md §6: a lift stop, flow force and
opening-dependent discharge) is a :class:`Params` with a shape, or the valve of an SI
parameter file (:func:`si_valve`); ``simulate``, ``equilibrium`` and ``characteristic``
take it, the thesis's analyses refuse it. Results are NumPy arrays (structured, float64 unless said
otherwise) holding exactly the bits the library computed. There is no global state: every
call takes its parameters and options.

Bad input raises ``ValueError`` naming the argument, before any work: a value outside its
domain with the message the ``valve`` command prints, an argument of the wrong type (a
string, None or a bool where a number goes, a float where a count goes: it is never
rounded) an ``ArgumentTypeError``, which is also a ``TypeError``. ``Params``, ``Solver`` and
``RegimeOptions`` are checked when built. A failed simulation raises ``RuntimeError``.

Every call that can run long is bounded, so that a mistaken size is refused instead of
running for days or filling the memory: ``MAX_TIME`` time units per run, ``MAX_RETURNS``
section returns per trajectory, ``MAX_ROWS`` rows per result table, ``MAX_MAP_POINTS``
points per map and ``MAX_RETURNS_ONE_MACHINE`` (``MAX_RETURNS_CLUSTER`` on Dask) section
returns per diagram or map. An exception raised by a progress callback ends the map and
propagates.

>>> import relief_valve as rv
>>> run = rv.simulate(rv.Params(q=0.01), t_end=5.0, dt=1e-3)
>>> run.samples["pressure"].dtype
dtype('float64')
"""

from . import _native
from ._args import (
    MAX_DPI,
    MAX_MAP_POINTS,
    MAX_REGIME_SAMPLES,
    MAX_RETURNS,
    MAX_RETURNS_CLUSTER,
    MAX_RETURNS_ONE_MACHINE,
    MAX_ROWS,
    MAX_TIME,
    ArgumentTypeError,
)
from ._analysis import (
    EVENT_KINDS,
    MODES,
    SURFACES,
    Bifurcation,
    Regime,
    Trajectory,
    bifurcation,
    border,
    equilibrium,
    orbit,
    poincare,
    regime,
    simulate,
)
from ._fmu import fmu_path
from ._si import MAX_CHARACTERISTIC_POINTS, SI_KEYS, SiValve, characteristic, si_valve
from ._chart import MAX_CHART_AXIS, StabilityChart, chart
from ._maps import REGIME_KINDS, SI_AXES, RegimeMap, SiRegimeMap, regime_chunk, regime_map, si_regime_map
from ._options import MAX_POINTS_UNFORCED, THESIS_SECTION, Params, RegimeOptions, Solver

__version__: str = _native.__version__

__all__ = [
    "__version__",
    "Params",
    "Solver",
    "RegimeOptions",
    "THESIS_SECTION",
    "MAX_POINTS_UNFORCED",
    "MAX_TIME",
    "MAX_ROWS",
    "MAX_RETURNS",
    "MAX_REGIME_SAMPLES",
    "MAX_RETURNS_ONE_MACHINE",
    "MAX_RETURNS_CLUSTER",
    "MAX_MAP_POINTS",
    "MAX_DPI",
    "ArgumentTypeError",
    "EVENT_KINDS",
    "MODES",
    "SURFACES",
    "SI_KEYS",
    "MAX_CHARACTERISTIC_POINTS",
    "SiValve",
    "REGIME_KINDS",
    "Trajectory",
    "Bifurcation",
    "Regime",
    "RegimeMap",
    "simulate",
    "equilibrium",
    "si_valve",
    "characteristic",
    "orbit",
    "border",
    "poincare",
    "bifurcation",
    "regime",
    "regime_map",
    "regime_chunk",
    "SiRegimeMap",
    "si_regime_map",
    "SI_AXES",
    "chart",
    "StabilityChart",
    "MAX_CHART_AXIS",
    "fmu_path",
]
