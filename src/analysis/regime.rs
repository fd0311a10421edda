//! The regime of one parameter point: what the trajectory from release settles into, read off
//! its steady-state crossings of a Poincaré section (the machinery of [`super::poincare`]).
//!
//! The section is by default the falling plane through the free-flight equilibrium's pressure
//! `p* = y1* + δ`: every oscillation about the equilibrium crosses it, with or without impacts,
//! and a spiral into the equilibrium crosses it with shrinking amplitude. (The thesis's
//! `y3 = 9.7` is not crossed below q ≈ 0.0105 nor away from δ = 10, so a map over δ cannot use it.)
//! The answer depends only on the parameters and options: one serial simulation, no threads,
//! the same bits on any machine and thread count.
//!
//! A real valve (`hydraulics.md` §6) is classified the same way ([`classify_valve`]): the section
//! is its shaped equilibrium's pressure, an orbit that strikes the lift stop counts those impacts
//! apart from the seat's (a feature of the itinerary, like a seat impact), and a plug that comes
//! to rest held against the stop is a class of its own. The thesis valve takes the same code
//! path as before and gives the same bits.

use serde::Serialize;

use super::equilibrium::{equilibrium_lift, shaped_equilibrium_point};
use super::poincare::{
    AnalysisError, ReturnOptions, SectionPoint, detect_period, distinct_points, with_section,
};
use crate::model::{LIFT, PRESSURE, ReliefValve, Side, State, VELOCITY, ValveParams};
use crate::sim::{Event, EventKind, Mode, Observer, SimOptions, Simulator};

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
    /// A real valve held against its lift stop, at rest (its equilibrium lies on the stop).
    RestingOnStop,
}

impl RegimeKind {
    /// In code order; a new kind is appended, so that the codes in files stay.
    pub const ALL: [RegimeKind; 7] = [
        RegimeKind::StableEquilibrium,
        RegimeKind::CompleteChatter,
        RegimeKind::IncompleteChatter,
        RegimeKind::Impacting,
        RegimeKind::Oscillation,
        RegimeKind::Unresolved,
        RegimeKind::RestingOnStop,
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
            RegimeKind::RestingOnStop => "resting_on_stop",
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
            RegimeKind::RestingOnStop => "resting on the stop",
        }
    }
}

/// The regime of one point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Regime {
    pub kind: RegimeKind,
    /// Returns to the section per period, when periodic.
    pub period: Option<usize>,
    /// Impacts on the seat in one period (periodic kinds), or over all kept returns otherwise.
    pub impacts: u64,
    /// Impacts on the lift stop, counted the same way (0 for a valve without a stop).
    pub stop_impacts: u64,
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

    /// The section used at `params` (the thesis valve).
    pub fn section_at(&self, params: &ValveParams) -> f64 {
        self.section
            .unwrap_or_else(|| equilibrium_lift(params) + params.delta)
    }

    /// The section used for `valve`: its (shaped) equilibrium's pressure unless one is given.
    pub fn section_of(&self, valve: &ReliefValve) -> f64 {
        self.section
            .unwrap_or_else(|| shaped_equilibrium_point(valve).pressure)
    }
}

/// Whether every point lies on the equilibrium's own section point `(y1*, 0)`.
fn on_equilibrium(points: &[SectionPoint], lift: f64, tol: f64) -> bool {
    points
        .iter()
        .all(|p| (p.lift - lift).abs() <= tol && p.velocity.abs() <= tol)
}

fn unresolved(e: &AnalysisError) -> Regime {
    Regime {
        kind: RegimeKind::Unresolved,
        period: None,
        impacts: 0,
        stop_impacts: 0,
        distinct_points: 0,
        error: Some(e.to_string()),
    }
}

/// Classifies the steady state reached from release at `params` (the thesis valve).
pub fn classify(params: &ValveParams, options: &SimOptions, regime: &RegimeOptions) -> Regime {
    let valve = regime
        .validate()
        .and_then(|()| Ok(ReliefValve::new(*params)?));
    match valve {
        Ok(valve) => classify_valve(&valve, options, regime),
        Err(e) => unresolved(&e),
    }
}

/// Classifies the steady state reached from release `(0, 0, δ)` of a valve, its shape
/// included.
pub fn classify_valve(valve: &ReliefValve, options: &SimOptions, regime: &RegimeOptions) -> Regime {
    try_classify(valve, options, regime).unwrap_or_else(|e| unresolved(&e))
}

/// The kept crossings of the section, with the impacts on the stop since the previous one
/// (the seat's are the points' own `impacts`).
struct SidedReturns {
    points: Vec<SectionPoint>,
    stop_impacts: Vec<u64>,
}

/// [`super::poincare`]'s section recorder, with the impacts counted per surface.
#[derive(Default)]
struct SidedRecorder {
    crossings: usize,
    last_crossing_time: Option<f64>,
    seat: u64,
    stop: u64,
    complete: bool,
    keep_from: usize,
    wanted: usize,
    kept: Vec<(SectionPoint, u64)>,
}

impl Observer<3> for SidedRecorder {
    fn on_event(&mut self, event: &Event<3>) {
        match (event.kind, event.side) {
            (EventKind::Impact, Side::Lower) => self.seat += 1,
            (EventKind::Impact, Side::Upper) => self.stop += 1,
            (EventKind::Bypass | EventKind::Settle, _) => self.complete = true,
            (EventKind::Release, _) => {}
        }
    }

    fn on_section(&mut self, time: f64, y: &State<3>, _mode: Mode) {
        if self.crossings >= self.keep_from {
            let point = SectionPoint {
                index: self.crossings,
                time,
                lift: y[LIFT],
                velocity: y[VELOCITY],
                impacts: self.seat,
                complete_chatter: self.complete,
            };
            self.kept.push((point, self.stop));
        }
        self.crossings += 1;
        self.last_crossing_time = Some(time);
        (self.seat, self.stop, self.complete) = (0, 0, false);
    }

    fn done(&self) -> bool {
        self.crossings >= self.wanted
    }
}

/// Runs `sim` through `transient + samples` crossings, keeping the last `samples`: the loop of
/// [`super::poincare::section_returns`] (the same calls, so the same trajectory).
fn sided_returns(
    sim: &mut Simulator<ReliefValve, 3>,
    returns: &ReturnOptions,
) -> Result<SidedReturns, AnalysisError> {
    let wanted = returns.transient + returns.samples;
    let mut rec = SidedRecorder {
        keep_from: returns.transient,
        wanted,
        ..Default::default()
    };
    let mut last = sim.time();
    while rec.crossings < wanted {
        let seen = rec.crossings;
        sim.advance_to((last + returns.max_return_time).max(sim.time()), &mut rec)?;
        match rec.last_crossing_time {
            Some(time) if rec.crossings > seen => last = time,
            _ => {
                return Err(AnalysisError::NoReturn {
                    time: last,
                    max_time: returns.max_return_time,
                });
            }
        }
    }
    rec.kept.truncate(returns.samples);
    let (points, stop_impacts) = rec.kept.into_iter().unzip();
    Ok(SidedReturns {
        points,
        stop_impacts,
    })
}

/// How a run that no longer crosses its section has come to rest, if it has: open at the
/// equilibrium `(y1*, 0, p*)` is the stable equilibrium; held on the stop with the equilibrium
/// there is resting on the stop (in stick the pressure relaxes monotonically to the stop's,
/// which keeps the plug pressed on). Anything else (shut at q = 0, where the equilibrium is
/// the seat itself) is not at rest.
fn rest_kind(
    sim: &Simulator<ReliefValve, 3>,
    y_eq: f64,
    p_eq: f64,
    eq_at_stop: bool,
    tol: f64,
) -> Option<RegimeKind> {
    let y = sim.state();
    let held = sim.mode() == Mode::Stick && sim.contact() == Side::Upper;
    let still = sim.mode() == Mode::Flight
        && y_eq > tol
        && (y[LIFT] - y_eq).abs() <= tol
        && y[VELOCITY].abs() <= tol
        && (y[PRESSURE] - p_eq).abs() <= tol;
    if eq_at_stop && (held || still) {
        Some(RegimeKind::RestingOnStop)
    } else if still {
        Some(RegimeKind::StableEquilibrium)
    } else {
        None
    }
}

/// Pressure samples per return time when a section is placed in the swept range.
const SWEEP_SAMPLES: f64 = 4096.0;

/// The pressure midway in the range the run sweeps over the next return time (sampled), or
/// `None` when it sweeps none (to the tolerance): nothing moves, no section would be crossed.
fn swept_pressure(
    sim: &mut Simulator<ReliefValve, 3>,
    regime: &RegimeOptions,
) -> Result<Option<f64>, AnalysisError> {
    #[derive(Default)]
    struct Range(Option<(f64, f64)>);
    impl Observer<3> for Range {
        fn on_sample(&mut self, _time: f64, y: &State<3>, _mode: Mode) {
            let p = y[PRESSURE];
            let (lo, hi) = self.0.get_or_insert((p, p));
            (*lo, *hi) = (lo.min(p), hi.max(p));
        }
    }
    let span = regime.returns.max_return_time;
    let mut range = Range::default();
    sim.advance_sampled(sim.time() + span, span / SWEEP_SAMPLES, &mut range)?;
    Ok(range
        .0
        .filter(|(lo, hi)| hi - lo > regime.tol)
        .map(|(lo, hi)| 0.5 * (lo + hi)))
}

fn try_classify(
    valve: &ReliefValve,
    options: &SimOptions,
    regime: &RegimeOptions,
) -> Result<Regime, AnalysisError> {
    regime.validate()?;
    let shape = valve.shape();
    let eq = shaped_equilibrium_point(valve);
    let section = regime.section.unwrap_or(eq.pressure);
    let y_eq = eq.lift;
    // The equilibrium is the plug held on the stop (or, at the flow where the open branch
    // ends, touching it): coming to rest there is resting on the stop.
    let eq_at_stop =
        shape.has_stop() && (eq.on_stop || (shape.max_lift - y_eq).abs() <= regime.tol);
    let start = State::<3>::from(valve.params.release_state());
    let mut sim = Simulator::new(*valve, 0.0, start, with_section(options, section))?;
    let at_rest = |kind| Regime {
        kind,
        period: None,
        impacts: 0,
        stop_impacts: 0,
        distinct_points: 0,
        error: None,
    };
    let rest = |sim: &Simulator<ReliefValve, 3>| {
        rest_kind(sim, eq.lift, eq.pressure, eq_at_stop, regime.tol).map(at_rest)
    };
    let returns = match sided_returns(&mut sim, &regime.returns) {
        Ok(returns) => returns,
        // No more crossings: the trajectory came to rest ([`rest_kind`]), or it moves on
        // without crossing the equilibrium's pressure. Impacts on one surface shift an
        // orbit's mean pressure off the equilibrium's (seat impacts push the plug open, so
        // less pressure holds it; stop impacts push it shut): with a slowly varying pressure
        // (small β) the whole orbit lies on one side. It is then sectioned midway in the
        // pressure range it sweeps; a section given in the options is kept.
        Err(e @ AnalysisError::NoReturn { .. }) => {
            if let Some(r) = rest(&sim) {
                return Ok(r);
            }
            let Some(mid) = regime
                .section
                .is_none()
                .then(|| swept_pressure(&mut sim, regime))
                .transpose()?
                .flatten()
            else {
                return Err(e);
            };
            let (time, state) = (sim.time(), *sim.state());
            sim = Simulator::new(*valve, time, state, with_section(options, mid))?;
            match sided_returns(&mut sim, &regime.returns) {
                Ok(returns) => returns,
                Err(e @ AnalysisError::NoReturn { .. }) => return rest(&sim).ok_or(e),
                Err(e) => return Err(e),
            }
        }
        Err(e) => return Err(e),
    };
    let points = &returns.points;
    let distinct = distinct_points(points, regime.tol);
    let seat_all: u64 = points.iter().map(|p| p.impacts).sum();
    let stop_all: u64 = returns.stop_impacts.iter().sum();
    if seat_all + stop_all == 0 && y_eq > regime.tol && on_equilibrium(points, y_eq, regime.tol) {
        let kind = if eq_at_stop {
            RegimeKind::RestingOnStop
        } else {
            RegimeKind::StableEquilibrium
        };
        return Ok(Regime {
            distinct_points: distinct,
            ..at_rest(kind)
        });
    }
    let Some(period) = detect_period(points, regime.tol, regime.max_period) else {
        let kind = if seat_all + stop_all > 0 {
            RegimeKind::Impacting
        } else {
            RegimeKind::Oscillation
        };
        return Ok(Regime {
            kind,
            period: None,
            impacts: seat_all,
            stop_impacts: stop_all,
            distinct_points: distinct,
            error: None,
        });
    };
    // The last full period of the kept returns.
    let from = points.len() - period;
    let cycle = &points[from..];
    let impacts: u64 = cycle.iter().map(|p| p.impacts).sum();
    let stop_impacts: u64 = returns.stop_impacts[from..].iter().sum();
    let kind = if cycle.iter().any(|p| p.complete_chatter) {
        RegimeKind::CompleteChatter
    } else if impacts + stop_impacts > 0 {
        RegimeKind::IncompleteChatter
    } else {
        RegimeKind::Oscillation
    };
    Ok(Regime {
        kind,
        period: Some(period),
        impacts,
        stop_impacts,
        distinct_points: distinct,
        error: None,
    })
}
