//! The regime of one parameter point: what the trajectory from release settles into, read off
//! its steady-state crossings of a Poincaré section (the machinery of [`super::poincare`]).
//!
//! The section is by default the falling plane through the free-flight equilibrium's pressure
//! `p* = y1* + δ`: every oscillation about the equilibrium crosses it, with or without impacts,
//! and a spiral into the equilibrium crosses it with shrinking amplitude. (The thesis's
//! `y3 = 9.7` is not crossed below q ≈ 0.0105 nor away from δ = 10, so a map over δ cannot use it.)
//! The answer depends only on the parameters and options: one serial simulation, no threads,
//! the same bits on any machine and thread count.

use serde::Serialize;

use super::equilibrium::equilibrium_lift;
use super::poincare::{
    AnalysisError, ReturnOptions, SectionPoint, detect_period, distinct_points, release_simulator,
    section_returns,
};
use crate::model::{LIFT, PRESSURE, VELOCITY, ValveParams};
use crate::sim::{Mode, SimOptions};

/// The kinds of steady state, in the order of their codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RegimeKind {
    /// Open and at rest: the trajectory settles on the free-flight equilibrium, no impacts.
    StableEquilibrium,
    /// Periodic, with a complete chatter sequence and stick in every period.
    CompleteChatter,
    /// Periodic, with impacts but no complete chatter (the chatter sequences break off).
    IncompleteChatter,
    /// Impacts, but no period found in the kept returns (chaos or a long transient).
    Impacting,
    /// Oscillation that never reaches the seat (periodic or not).
    Oscillation,
    /// The run failed or settled elsewhere (say, shut on the seat at q = 0); see the error.
    Unresolved,
}

impl RegimeKind {
    pub const ALL: [RegimeKind; 6] = [
        RegimeKind::StableEquilibrium,
        RegimeKind::CompleteChatter,
        RegimeKind::IncompleteChatter,
        RegimeKind::Impacting,
        RegimeKind::Oscillation,
        RegimeKind::Unresolved,
    ];

    /// The stable code of the kind (its index in [`RegimeKind::ALL`]), used in arrays and files.
    pub fn code(self) -> u8 {
        self as u8
    }

    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.get(usize::from(code)).copied()
    }

    pub fn name(self) -> &'static str {
        match self {
            RegimeKind::StableEquilibrium => "stable_equilibrium",
            RegimeKind::CompleteChatter => "complete_chatter",
            RegimeKind::IncompleteChatter => "incomplete_chatter",
            RegimeKind::Impacting => "impacting",
            RegimeKind::Oscillation => "oscillation",
            RegimeKind::Unresolved => "unresolved",
        }
    }

    /// A legend label for people.
    pub fn label(self) -> &'static str {
        match self {
            RegimeKind::StableEquilibrium => "stable equilibrium (open)",
            RegimeKind::CompleteChatter => "complete chatter (periodic, stick)",
            RegimeKind::IncompleteChatter => "incomplete chatter (periodic)",
            RegimeKind::Impacting => "impacting, no period found",
            RegimeKind::Oscillation => "oscillation without impacts",
            RegimeKind::Unresolved => "unresolved",
        }
    }
}

/// The regime of one point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Regime {
    pub kind: RegimeKind,
    /// Returns to the section per period, when periodic.
    pub period: Option<usize>,
    /// Impacts in one period (periodic kinds), or over all kept returns otherwise.
    pub impacts: u64,
    /// Distinct section points among the kept returns (to the tolerance); 0 if none were kept.
    pub distinct_points: usize,
    /// Why the point is unresolved.
    pub error: Option<String>,
}

/// How a point is classified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegimeOptions {
    /// The falling section `pressure = value`; `None` for the equilibrium pressure `p*`.
    pub section: Option<f64>,
    pub returns: ReturnOptions,
    /// Two section points closer than this in lift and velocity are the same point.
    pub tol: f64,
    /// Longest period looked for (at most `returns.samples / 2` can be confirmed).
    pub max_period: usize,
}

impl Default for RegimeOptions {
    fn default() -> Self {
        Self {
            section: None,
            returns: ReturnOptions {
                transient: 300,
                samples: 64,
                max_return_time: 50.0,
            },
            tol: 1e-6,
            max_period: 32,
        }
    }
}

impl RegimeOptions {
    /// Refuses options that cannot classify anything, before any simulation.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        let bad = |m: String| Err(AnalysisError::Invalid(m));
        if let Some(s) = self.section
            && !s.is_finite()
        {
            return bad(format!("section {s} must be finite"));
        }
        if !(self.tol.is_finite() && self.tol >= 0.0) {
            return bad(format!("tolerance {} must be finite and >= 0", self.tol));
        }
        if self.returns.samples < 2 {
            return bad("at least 2 returns must be kept to look for a period".into());
        }
        if self.max_period == 0 {
            return bad("the longest period looked for must be at least 1".into());
        }
        if !(self.returns.max_return_time.is_finite() && self.returns.max_return_time > 0.0) {
            return bad(format!(
                "max return time {} must be positive and finite",
                self.returns.max_return_time
            ));
        }
        Ok(())
    }

    /// The section used at `params`.
    pub fn section_at(&self, params: &ValveParams) -> f64 {
        self.section
            .unwrap_or_else(|| equilibrium_lift(params) + params.delta)
    }
}

/// Whether every point lies on the equilibrium's own section point `(y1*, 0)`.
fn on_equilibrium(points: &[SectionPoint], lift: f64, tol: f64) -> bool {
    points
        .iter()
        .all(|p| (p.lift - lift).abs() <= tol && p.velocity.abs() <= tol)
}

/// Classifies the steady state reached from release at `params`.
pub fn classify(params: &ValveParams, options: &SimOptions, regime: &RegimeOptions) -> Regime {
    match try_classify(params, options, regime) {
        Ok(r) => r,
        Err(e) => Regime {
            kind: RegimeKind::Unresolved,
            period: None,
            impacts: 0,
            distinct_points: 0,
            error: Some(e.to_string()),
        },
    }
}

fn try_classify(
    params: &ValveParams,
    options: &SimOptions,
    regime: &RegimeOptions,
) -> Result<Regime, AnalysisError> {
    regime.validate()?;
    let section = regime.section_at(params);
    let y_eq = equilibrium_lift(params);
    let mut sim = release_simulator(params, options, section)?;
    let points = match section_returns(&mut sim, &regime.returns) {
        Ok(points) => points,
        // No more crossings: the trajectory came to rest. Open (off the seat) at the
        // equilibrium is the stable equilibrium; anything else (shut at q = 0, where the
        // equilibrium is the seat itself) is left unresolved.
        Err(e @ AnalysisError::NoReturn { .. }) => {
            let y = sim.state();
            let at_rest = sim.mode() == Mode::Flight
                && y_eq > regime.tol
                && (y[LIFT] - y_eq).abs() <= regime.tol
                && y[VELOCITY].abs() <= regime.tol
                && (y[PRESSURE] - (y_eq + params.delta)).abs() <= regime.tol;
            if at_rest {
                return Ok(Regime {
                    kind: RegimeKind::StableEquilibrium,
                    period: None,
                    impacts: 0,
                    distinct_points: 0,
                    error: None,
                });
            }
            return Err(e);
        }
        Err(e) => return Err(e),
    };
    let distinct = distinct_points(&points, regime.tol);
    let all_impacts: u64 = points.iter().map(|p| p.impacts).sum();
    if all_impacts == 0 && y_eq > regime.tol && on_equilibrium(&points, y_eq, regime.tol) {
        return Ok(Regime {
            kind: RegimeKind::StableEquilibrium,
            period: None,
            impacts: 0,
            distinct_points: distinct,
            error: None,
        });
    }
    let Some(period) = detect_period(&points, regime.tol, regime.max_period) else {
        let kind = if all_impacts > 0 {
            RegimeKind::Impacting
        } else {
            RegimeKind::Oscillation
        };
        return Ok(Regime {
            kind,
            period: None,
            impacts: all_impacts,
            distinct_points: distinct,
            error: None,
        });
    };
    // The last full period of the kept returns.
    let cycle = &points[points.len() - period..];
    let impacts: u64 = cycle.iter().map(|p| p.impacts).sum();
    let kind = if cycle.iter().any(|p| p.complete_chatter) {
        RegimeKind::CompleteChatter
    } else if impacts > 0 {
        RegimeKind::IncompleteChatter
    } else {
        RegimeKind::Oscillation
    };
    Ok(Regime {
        kind,
        period: Some(period),
        impacts,
        distinct_points: distinct,
        error: None,
    })
}
