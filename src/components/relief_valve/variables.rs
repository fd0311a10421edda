//! The thesis valve FMU's variables (dimensionless, `model.md`): its one table and its
//! description. Defaults come from the physics and the solver, where they are written once.

use crate::components::units::{MODE, SWITCH, enumeration_parameter};
use crate::fmi::description::{Capabilities, Description, Experiment};
use crate::fmi::variables::{
    self, Variable, counter, derivative, enumeration, event_indicator, input, parameter, state,
    time,
};
use crate::model::ValveParams;
use crate::solver::Tolerances;

/// Which quantity of the valve a row is: the key the adapter binds to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    Time,
    Kappa,
    Beta,
    Delta,
    R,
    BypassTolerance,
    Rtol,
    Atol,
    Q,
    Lift,
    Velocity,
    Pressure,
    DerLift,
    DerVelocity,
    DerPressure,
    ValveFlow,
    Mode,
    ImpactCount,
    BypassCount,
    ReleaseCount,
    ImpactIndicator,
    ReleaseIndicator,
    // A real valve (hydraulics.md §6), dimensionless.
    LiftStop,
    Y1Max,
    StopRestitution,
    A1,
    A2,
    A3,
    AreaCapped,
    FMax,
    C1,
    C2,
    StopImpactCount,
    StopBypassCount,
    StopReleaseCount,
}

const P: ValveParams = ValveParams::DEFAULT;
const T: Tolerances = Tolerances::DEFAULT;

/// The table. Order is the order of `ModelVariables` (indices in dependencies are 1-based
/// positions in it).
pub const VARIABLES: &[Variable<Var>] = &[
    time(Var::Time, 0),
    parameter(
        Var::Kappa,
        "kappa",
        1,
        P.kappa,
        "viscous damping kappa (>= 0)",
    ),
    parameter(
        Var::Beta,
        "beta",
        2,
        P.beta,
        "system compliance to spring stiffness ratio beta (> 0)",
    ),
    parameter(
        Var::Delta,
        "delta",
        3,
        P.delta,
        "spring precompression when closed delta (> 0)",
    ),
    parameter(
        Var::R,
        "r",
        4,
        P.r,
        "coefficient of restitution at the seat r (0 < r < 1)",
    ),
    parameter(
        Var::BypassTolerance,
        "bypass_tolerance",
        5,
        P.bypass_tolerance,
        "tolerance epsilon of the chatter bypass test (> 0)",
    ),
    parameter(
        Var::Rtol,
        "rtol",
        6,
        T.rtol,
        "relative tolerance of the internal solver (Co-Simulation)",
    ),
    parameter(
        Var::Atol,
        "atol",
        7,
        T.atol,
        "absolute tolerance of the internal solver (Co-Simulation)",
    ),
    input(Var::Q, "q", 8, P.q, "pump flow rate q (>= 0)"),
    state(
        Var::Lift,
        "lift",
        9,
        0.0,
        0.01,
        "plug displacement above the seat y1 (>= 0)",
    ),
    state(Var::Velocity, "velocity", 10, 0.0, 0.1, "plug velocity y2"),
    state(
        Var::Pressure,
        "pressure",
        11,
        P.delta,
        10.0,
        "system pressure y3 (>= 0); follows delta unless set",
    ),
    derivative(
        Var::DerLift,
        Var::Lift,
        "der(lift)",
        12,
        0.1,
        &[Var::Velocity],
        "lift rate",
    ),
    derivative(
        Var::DerVelocity,
        Var::Velocity,
        "der(velocity)",
        13,
        1.0,
        &[Var::Lift, Var::Velocity, Var::Pressure],
        "plug acceleration",
    ),
    derivative(
        Var::DerPressure,
        Var::Pressure,
        "der(pressure)",
        14,
        1.0,
        &[Var::Q, Var::Lift, Var::Pressure],
        "pressure rate",
    ),
    Variable {
        nominal: Some(0.01),
        ..variables::output(
            Var::ValveFlow,
            "valve_flow",
            15,
            &[Var::Lift, Var::Pressure],
            "valve flow lift*sqrt(pressure)",
        )
    },
    enumeration(
        Var::Mode,
        "mode",
        16,
        MODE.name,
        "flight (off the seat and the stop), stick (resting on the seat) or at_stop (resting against the lift stop)",
    ),
    counter(
        Var::ImpactCount,
        "impact_count",
        17,
        "number of ordinary impacts so far",
    ),
    counter(
        Var::BypassCount,
        "bypass_count",
        18,
        "number of chatter bypasses so far",
    ),
    counter(
        Var::ReleaseCount,
        "release_count",
        19,
        "number of releases from the seat so far",
    ),
    event_indicator(
        Var::ImpactIndicator,
        "impact_indicator",
        20,
        "event indicator of impacts: the gap to the seat (or the stop, the nearer) over the last outgoing speed, crosses zero at an impact (flight; 1 in stick)",
    ),
    event_indicator(
        Var::ReleaseIndicator,
        "release_indicator",
        21,
        "event indicator of the release: the free acceleration away from the seat (or the stop), rises through zero at release (stick; -1 in flight)",
    ),
    // A real valve's shape (hydraulics.md §6), with s = y1/y1_max: the lift stop, the
    // effective-area factor f = min(f_max, 1 + a1*s + a2*s^2 + a3*s^3) of the pressure force and
    // the discharge factor g = 1 + c1*s + c2*s^2 of the flow. The defaults are the thesis valve.
    enumeration_parameter(
        Var::LiftStop,
        "lift_stop",
        30,
        SWITCH.name,
        0,
        "whether the plug has a lift stop at y1_max (off: the thesis valve, no stop)",
    ),
    parameter(
        Var::Y1Max,
        "y1_max",
        31,
        10.0,
        "lift stop y1_max (> 0), used with lift_stop = on; also the scale of s = y1/y1_max in f and g",
    ),
    parameter(
        Var::StopRestitution,
        "r_s",
        32,
        0.8,
        "coefficient of restitution r_s at the lift stop (0 < r_s < 1)",
    ),
    parameter(
        Var::A1,
        "a1",
        33,
        0.0,
        "a1 of the effective-area factor f = 1 + a1*s + a2*s^2 + a3*s^3 (needs lift_stop = on; f > 0 on [0, y1_max])",
    ),
    parameter(
        Var::A2,
        "a2",
        34,
        0.0,
        "a2 of the effective-area factor (needs lift_stop = on)",
    ),
    parameter(
        Var::A3,
        "a3",
        35,
        0.0,
        "a3 of the effective-area factor (needs lift_stop = on)",
    ),
    enumeration_parameter(
        Var::AreaCapped,
        "area_capped",
        36,
        SWITCH.name,
        0,
        "whether the effective-area factor is capped at f_max (off: no cap)",
    ),
    parameter(
        Var::FMax,
        "f_max",
        37,
        2.0,
        "cap f_max of the effective-area factor (>= 1), used with area_capped = on",
    ),
    parameter(
        Var::C1,
        "c1",
        38,
        0.0,
        "c1 = b1/b0 of the discharge factor g = 1 + c1*s + c2*s^2 (needs lift_stop = on; g > 0 on [0, y1_max])",
    ),
    parameter(
        Var::C2,
        "c2",
        39,
        0.0,
        "c2 = b2/b0 of the discharge factor (needs lift_stop = on)",
    ),
    counter(
        Var::StopImpactCount,
        "stop_impact_count",
        40,
        "number of ordinary impacts at the lift stop so far (impact_count counts the seat's)",
    ),
    counter(
        Var::StopBypassCount,
        "stop_bypass_count",
        41,
        "number of chatter bypasses at the lift stop (entering at_stop) so far",
    ),
    counter(
        Var::StopReleaseCount,
        "stop_release_count",
        42,
        "number of releases from the lift stop so far",
    ),
];

/// The FMU's description: everything of `modelDescription.xml` that is not a variable.
pub const DESCRIPTION: Description = Description {
    model_name: "ReliefValve",
    model_identifier: "ReliefValve",
    description: "Hybrid pressure relief valve (impacting, chattering) with the Nordmark-Piiroinen chatter bypass",
    capabilities: Capabilities::ALL,
    // Issue 3: 0 → 20 with a step of 1e-3.
    default_experiment: Experiment {
        start_time: 0.0,
        stop_time: 20.0,
        tolerance: 1e-10,
        step_size: 1e-3,
    },
    units: &[],
    enumerations: &[MODE, SWITCH],
};

/// The row of a key.
pub fn row(key: Var) -> Option<&'static Variable<Var>> {
    variables::row(VARIABLES, key)
}

/// The value reference of a key.
pub fn vr(key: Var) -> Option<u32> {
    variables::vr(VARIABLES, key)
}

/// The 1-based index of a key in `ModelVariables`.
pub fn index(key: Var) -> Option<usize> {
    variables::index(VARIABLES, key)
}

/// The start value of a key.
pub fn start(key: Var) -> f64 {
    variables::start(VARIABLES, key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_consistent_and_its_states_are_the_valve_s() {
        assert_eq!(variables::check_table(VARIABLES), Ok(()));
        let states: Vec<Var> = variables::states(VARIABLES).map(|v| v.key).collect();
        assert_eq!(states, [Var::Lift, Var::Velocity, Var::Pressure]);
    }
}
