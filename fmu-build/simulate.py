"""Simulate the built FMU with fmpy and summarise the run (used by simulate.sh)."""

import argparse
import pathlib

import fmpy
import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("fmu", type=pathlib.Path)
    parser.add_argument("--fmi-type", default="CoSimulation", choices=["CoSimulation", "ModelExchange"])
    parser.add_argument("--stop-time", type=float, default=20.0)
    parser.add_argument("--output-interval", type=float, default=1e-3)
    parser.add_argument("--q", type=float, default=None, help="pump flow (the FMU's input)")
    args = parser.parse_args()

    start_values = {} if args.q is None else {"q": args.q}
    result = fmpy.simulate_fmu(
        str(args.fmu),
        fmi_type=args.fmi_type,
        stop_time=args.stop_time,
        output_interval=args.output_interval,
        relative_tolerance=1e-10,
        start_values=start_values,
        output=["lift", "velocity", "pressure", "valve_flow", "mode", "impact_count", "bypass_count"],
    )
    csv = args.fmu.with_name(f"{args.fmu.stem}-{args.fmi_type}.csv")
    fmpy.write_csv(str(csv), result)
    last = result[-1]
    print(f"FMU:    {args.fmu}")
    print(f"result: {csv} ({len(result)} rows, {args.fmi_type}, 0 -> {args.stop_time})")
    print(
        f"final:  lift {last['lift']:.6g}, velocity {last['velocity']:.6g}, pressure {last['pressure']:.9g}, "
        f"mode {'stick' if last['mode'] == 1 else 'flight'}"
    )
    print(f"events: {last['impact_count']} impacts, {last['bypass_count']} bypasses")
    lift, pressure = result["lift"], result["pressure"]
    print(
        f"range:  lift [{np.min(lift):.4g}, {np.max(lift):.4g}], "
        f"pressure [{np.min(pressure):.5g}, {np.max(pressure):.5g}]"
    )


if __name__ == "__main__":
    main()
