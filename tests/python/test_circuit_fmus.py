"""The hydraulic component FMUs (TlmLine, Tank, PumpedVolume, PumpedVolumeTlm), FMI 2.0 and 3.0:
fmpy's validation, SI units in the description, and a Co-Simulation run of each alone in fmpy
(inputs at their start values) that gives the physics' answer."""

import math

import fmpy
import pytest
from fmpy.validation import validate_fmu

from fmu import TARGET

NAMES = ["TlmLine", "Tank", "PumpedVolume", "PumpedVolumeTlm"]
FILES = [TARGET / "fmu" / f"{n}{suffix}.fmu" for n in NAMES for suffix in ("", "-fmi3")]


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_valid_with_si_units(path):
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path))
    units = {u.name for u in md.unitDefinitions}
    assert {"Pa", "m3/s"} <= units
    reals = [v for v in md.modelVariables if v.type in ("Real", "Float64") and v.causality != "independent"]
    assert all(v.unit for v in reals if v.name not in ("port1_sampling", "port2_sampling")), \
        [v.name for v in reals if not v.unit]


@pytest.mark.parametrize("suffix", ["", "-fmi3"])
def test_a_pumped_volume_alone_rises_at_e_q_over_v(suffix):
    path = TARGET / "fmu" / f"PumpedVolume{suffix}.fmu"
    r = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=0.01, output_interval=1e-3,
                          start_values={"pump_flow": 1e-4, "outflow": 2e-5, "volume": 5e-4,
                                        "bulk_modulus": 2e9}, output=["p"])
    assert math.isclose(r["p"][-1], 2e9 / 5e-4 * 8e-5 * 0.01, rel_tol=1e-12)


@pytest.mark.parametrize("suffix", ["", "-fmi3"])
def test_a_tank_alone_gives_the_port_flow(suffix):
    path = TARGET / "fmu" / f"Tank{suffix}.fmu"
    r = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=0.01, output_interval=1e-3,
                          start_values={"p_tank": 3e5, "c": 1e5, "zc": 4e9}, output=["q", "delivered"])
    assert math.isclose(r["q"][-1], 2e5 / 4e9, rel_tol=1e-12)
    assert math.isclose(r["delivered"][-1], 2e5 / 4e9 * 0.01, rel_tol=1e-9)


@pytest.mark.parametrize("suffix", ["", "-fmi3"])
def test_a_line_alone_refuses_a_step_longer_than_half_its_delay(suffix):
    path = TARGET / "fmu" / f"TlmLine{suffix}.fmu"
    # 5 m at 1250 m/s: T = 4 ms. A step of 2 ms runs; 3 ms is refused.
    r = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=0.02, output_interval=2e-3,
                          start_values={"initial_pressure": 1e5}, output=["c1", "c2", "delay"])
    assert r["delay"][-1] == pytest.approx(4e-3, rel=1e-15)
    # At rest at 1 bar; with both ends' inputs at their start (0 Pa, no flow), the waves that
    # leave after one delay are zero.
    assert r["c1"][0] == pytest.approx(1e5) and r["c2"][0] == pytest.approx(1e5)
    assert r["c1"][-1] == 0.0 and r["c2"][-1] == 0.0
    with pytest.raises(Exception, match="fmi[23]DoStep"):
        fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=0.02, output_interval=3e-3)


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_only_the_line_declares_a_fixed_communication_step(path):
    # The line's delay buffer is laid out for one step and it refuses a step that changes, so its
    # description must not claim canHandleVariableCommunicationStepSize; the other ends can.
    md = fmpy.read_model_description(str(path))
    assert md.coSimulation.canHandleVariableCommunicationStepSize == (md.modelName != "TlmLine")


@pytest.mark.parametrize("suffix", ["", "-fmi3"])
@pytest.mark.parametrize("name", ["p1", "q2", "initial_pressure"])
def test_a_line_refuses_a_non_finite_start_before_the_first_step(suffix, name):
    # A NaN port input or initial pressure is an error naming the variable, before any wave
    # is computed from it (no NaN output).
    path = TARGET / "fmu" / f"TlmLine{suffix}.fmu"
    with pytest.raises(Exception, match="fmi[23]"):
        fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=0.004, output_interval=1e-3,
                          start_values={name: float("nan")})
