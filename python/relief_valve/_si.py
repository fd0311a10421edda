"""A valve in SI units: the parameter files of ``valve simulate --params`` (hydraulics.md §1,
§6), the dimensionless valve they run as, and a real valve's static characteristic."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _args, _native
from ._analysis import table
from ._options import Params

#: The keys of an SI parameter file, with their units (as the README's "A real valve" and
#: ``valve simulate --params`` document them); the last ten are optional.
SI_KEYS: Dict[str, str] = {
    "mass": "kg",
    "stiffness": "N/m",
    "damping": "N.s/m",
    "set_pressure": "Pa",
    "seat_diameter": "m",
    "discharge_coefficient": "1",
    "density": "kg/m3",
    "bulk_modulus": "Pa",
    "volume": "m3",
    "pump_flow": "m3/s",
    "restitution": "1",
    "bypass_tolerance": "1",
    "lift": "m",
    "velocity": "m/s",
    "pressure": "Pa",
    "max_lift": "m",
    "stop_restitution": "1",
    "area_coefficients": "1",
    "area_cap": "1",
    "discharge_coefficients": "1",
}

#: The most points of one characteristic (as ``valve characteristic``).
MAX_CHARACTERISTIC_POINTS = 100_000


@dataclass(frozen=True)
class SiValve:
    """An SI parameter file's valve: ``params``, the dimensionless :class:`Params` it runs as
    (its groups, ``max_lift`` being ``y1_max = x_max/x_ref``); ``scales`` (``x_ref`` m,
    ``t_ref`` s, ``p_ref`` Pa, ``q_ref`` m³/s, ``v_ref`` m/s); ``initial``, the file's
    initial state in model units (default: the release state); ``stop_flow``, the pump flow
    (m³/s) at which the plug reaches its stop (None without one). A run of ``params`` from
    ``initial`` is the run of ``valve simulate --params FILE``: its times times ``t_ref`` are
    the command's seconds."""

    params: Params
    scales: Dict[str, float]
    initial: Tuple[float, float, float]
    stop_flow: Optional[float]
    text: str
    is_json: bool


def si_valve(source: Union[str, "os.PathLike[str]", Mapping[str, Any]]) -> SiValve:
    """The valve of an SI parameter file (a path: TOML, or JSON by its ``.json`` name) or of
    a dict with the same keys (``SI_KEYS``). Every key is checked as ``valve`` checks it:
    an unknown or missing key, or a value outside its domain, raises ``ValueError`` naming
    the parameter, its value and its unit, before any run."""
    if isinstance(source, Mapping):
        unknown = [k for k in source if k not in SI_KEYS]
        if unknown:
            raise ValueError(
                f"unknown keys {', '.join(map(repr, unknown))}: the keys are {', '.join(SI_KEYS)}"
            )
        clean: Dict[str, Any] = {}
        for k, v in source.items():
            if k in ("area_coefficients", "discharge_coefficients"):
                n = 3 if k == "area_coefficients" else 2
                clean[k] = list(_args.pair(k, v, (_args.real,) * n))
            else:
                clean[k] = _args.real(k, v)
        # JSON has no NaN or infinity: such a value is refused here, in the library's form.
        for k, v in clean.items():
            for x in v if isinstance(v, list) else [v]:
                if not math.isfinite(x):
                    raise _args.outside(f"{k}", x, f"finite {k} ({SI_KEYS[k]})")
        text, is_json = json.dumps(clean), True
    else:
        path = _args.path("source", source, optional=False)
        assert path is not None
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise ValueError(f"cannot read {path}: {e}") from None
        is_json = path.endswith(".json")
    try:
        out = _native.si_valve(text, is_json)
    except ValueError as e:
        where = "" if isinstance(source, Mapping) else f"{os.fspath(source)}: "
        raise ValueError(f"{where}{e}") from None
    p = out["params"]
    params = Params(**p)
    return SiValve(
        params=params,
        scales=dict(out["scales"]),
        initial=tuple(out["initial"]),
        stop_flow=out["stop_flow"],
        text=text,
        is_json=is_json,
    )


def characteristic(
    valve: SiValve,
    *,
    flows: Optional[Sequence[float]] = None,
    start: float = 0.0,
    stop: Optional[float] = None,
    n: int = 101,
) -> np.ndarray:
    """The static characteristic of a real valve (hydraulics.md §6), as ``valve
    characteristic``: structured array ``flow`` (m³/s), ``lift`` (m), ``gauge_pressure``
    (Pa), ``on_stop`` (bool), ``eig1_re, eig1_im, … eig3_im`` (1/s; NaN on the stop, where
    the plug is held). At ``flows``, or at ``n`` flows evenly spaced from ``start`` to
    ``stop`` (default: 1.25 times the stop's flow; twice the file's pump flow without a
    stop), at most ``MAX_CHARACTERISTIC_POINTS``."""
    valve = _args.instance("valve", valve, SiValve, optional=False)
    if flows is not None:
        values = _args.reals("flows", flows, 1, MAX_CHARACTERISTIC_POINTS)
    else:
        n = _args.count("n", n, 1, MAX_CHARACTERISTIC_POINTS)
        lo = _args.finite("start", start)
        if stop is None:
            if valve.stop_flow is not None:
                hi = 1.25 * valve.stop_flow
            else:
                hi = 2.0 * valve.params.q * valve.scales["q_ref"]
                if hi == 0.0:
                    raise ValueError("stop is needed: the valve has no stop and its pump_flow is 0")
        else:
            hi = _args.finite("stop", stop)
        if hi < lo or (hi == lo and n > 1):
            raise _args.outside("stop", hi, f"stop > start = {_args.show(lo)} m3/s (or equal with n = 1)")
        values = [lo] if n == 1 else [lo + (hi - lo) * i / (n - 1) for i in range(n)]
    with _args.about("flows"):
        return table(_native.characteristic(valve.text, valve.is_json, values))
