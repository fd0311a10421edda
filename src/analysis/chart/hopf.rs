//! Hopf criticality at `L_c(Q)` from the oscillation just past it.
//!
//! Runs from the equilibrium start at `L = L_c·(1 + ε)` for the offsets [`OFFSETS`], each long
//! enough for the linear growth rate σ(L) there to lift the kick to saturation
//! (`cycles` slow periods plus `GROWTH_E_FOLDS/σ`). A supercritical bifurcation gives a small
//! flutter cycle whose amplitude grows as `√(L − L_c)`: the exponent
//! `n = ln(a₂/a₁)/ln(ε₂/ε₁)` of two offsets is ½. A subcritical one jumps: to
//! chatter, or to a flutter cycle of finite amplitude at once (a fold of the branch), so n is
//! near 0. The decision, with every run's evidence kept:
//! - chatter at the smallest offset → subcritical;
//! - else n from the two smallest offsets whose flutter has saturated (trend steady):
//!   `n ≥ 0.35` → supercritical, `n ≤ 0.2` → subcritical;
//! - anything else (fewer than two saturated, n between) → undetermined.

use serde::Serialize;

use super::ChartSpec;
use super::linear::{FlowCritical, quarter_wave};
use super::run::{Outcome, RegimeClass, Start, Trend, run_for};
use crate::hydraulics::stability::Root;

/// The relative offsets past `L_c` that are run.
pub const OFFSETS: [f64; 3] = [0.01, 0.02, 0.04];
/// e-folds of linear growth a Hopf run is given on top of the chart's duration.
pub const GROWTH_E_FOLDS: f64 = 20.0;
/// Exponents at or above this are √ growth; at or below the lower one a jump.
pub const SUPERCRITICAL_EXPONENT: f64 = 0.35;
pub const SUBCRITICAL_EXPONENT: f64 = 0.2;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criticality {
    Supercritical,
    Subcritical,
    Undetermined,
}

impl Criticality {
    pub fn name(self) -> &'static str {
        match self {
            Criticality::Supercritical => "supercritical",
            Criticality::Subcritical => "subcritical",
            Criticality::Undetermined => "undetermined",
        }
    }
}

/// One run past `L_c`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfSample {
    /// ε of `L = L_c·(1 + ε)`.
    pub offset: f64,
    pub length: f64,
    /// The linear growth rate there (1/s).
    pub growth_rate: f64,
    pub outcome: Outcome,
    /// The amplitude over the equilibrium lift.
    pub relative_amplitude: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hopf {
    pub criticality: Criticality,
    /// `ln(a₂/a₁)/ln(ε₂/ε₁)` of the two smallest saturated offsets (NaN without two).
    pub exponent: f64,
    pub samples: Vec<HopfSample>,
}

/// The criticality at one flow, `None` without `L_c`.
pub fn criticality(spec: &ChartSpec, linear: &FlowCritical) -> Option<Hopf> {
    let l_c = linear.critical_length?;
    let frequency = linear.critical_frequency?;
    let qw = quarter_wave(spec, linear.flow).ok()?;
    let root = Root {
        rate: 0.0,
        angular_frequency: std::f64::consts::TAU * frequency,
    };
    let base = super::run::duration(spec, linear.flow, l_c);
    let samples: Vec<HopfSample> = OFFSETS
        .iter()
        .map(|&offset| {
            let length = l_c * (1.0 + offset);
            let growth_rate = qw.track(root, l_c, length).map_or(f64::NAN, |r| r.rate);
            let extra = if growth_rate > 0.0 {
                GROWTH_E_FOLDS / growth_rate
            } else {
                0.0
            };
            let outcome = run_for(
                spec,
                linear.flow,
                length,
                Start::Equilibrium,
                spec.run.kick,
                Some(base + extra),
            );
            HopfSample {
                offset,
                length,
                growth_rate,
                relative_amplitude: outcome.amplitude / linear.lift,
                outcome,
            }
        })
        .collect();
    let flutter = |s: &HopfSample| s.outcome.class == RegimeClass::Flutter;
    // The two smallest offsets whose flutter has saturated.
    let saturated: Vec<&HopfSample> = samples
        .iter()
        .filter(|s| flutter(s) && s.outcome.trend == Trend::Steady)
        .take(2)
        .collect();
    let exponent = match saturated[..] {
        [a, b] => (b.outcome.amplitude / a.outcome.amplitude).ln() / (b.offset / a.offset).ln(),
        _ => f64::NAN,
    };
    let criticality = if samples[0].outcome.class == RegimeClass::Chatter {
        Criticality::Subcritical
    } else if exponent >= SUPERCRITICAL_EXPONENT {
        Criticality::Supercritical
    } else if exponent <= SUBCRITICAL_EXPONENT {
        Criticality::Subcritical
    } else {
        Criticality::Undetermined
    };
    Some(Hopf {
        criticality,
        exponent,
        samples,
    })
}
