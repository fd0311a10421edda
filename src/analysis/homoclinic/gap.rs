//! The homoclinic test on the global stable manifold.
//!
//! Each branch of the 1-D stable manifold is run backwards from `E ± ε·v_s`, through the seat
//! by the inverse impact law ([`Reversed`]). Backwards the 2-D unstable manifold attracts and
//! `v_s` repels: after some backward impacts the branch may come back near E along the
//! unstable manifold, and it then leaves again along `+v_s` (away from the seat, for good) or
//! along `−v_s` (towards the seat: more impacts follow), unless it lies in the unstable
//! manifold, and then the orbit is homoclinic. So in the eigen-coordinates
//! `y − E = c_s·v_s + c_a·a + c_b·b` the sign of `c_s` at the end of a backward flight is the
//! side of the unstable manifold the branch passes on, and it changes sign at a homoclinic
//! parameter, where the least distance to E on that flight goes to zero. Near E the flow is
//! linear, where `c_s·|c_u|^{|λ|/σ}` is constant along orbits: that gives a continuous signed
//! gap, the branch's `c_s` carried by the linear flow to the cylinder `|c_u| = lift`.

use serde::Serialize;

use super::eigen::Eigenbasis;
use super::lifted::{Form, Reversed};
use crate::analysis::bifurcation::Param;
use crate::analysis::poincare::AnalysisError;
use crate::model::{ReliefValve, State, ValveParams};
use crate::sim::{Event, EventKind, ImpactPolicy, Mode, Observer, SimError, SimOptions, Simulator};
use crate::solver::SolverError;

/// How the backward branches are run; lengths in units of the equilibrium's lift (its
/// distance from the seat), so one setup serves every parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GapSetup {
    /// The start `ε / lift` on the stable eigenvector.
    pub start: f64,
    /// Backward time allowed.
    pub max_time: f64,
    /// Backward impacts allowed.
    pub max_impacts: u32,
    pub sim: SimOptions,
}

impl Default for GapSetup {
    fn default() -> Self {
        Self {
            start: 1e-6,
            max_time: 30.0,
            max_impacts: 8,
            sim: SimOptions::default(),
        }
    }
}

/// The branch of the stable manifold: `E − ε·v_s` (towards the seat) or `E + ε·v_s`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Branch {
    #[serde(rename = "s-")]
    Seat,
    #[serde(rename = "s+")]
    Away,
}

impl Branch {
    pub fn sign(self) -> f64 {
        match self {
            Branch::Seat => -1.0,
            Branch::Away => 1.0,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Branch::Seat => "s-",
            Branch::Away => "s+",
        }
    }
}

/// The far end of the backward stable branch: it leaves every neighbourhood of E.
pub const ESCAPE: f64 = 1e4;

/// One backward flight of the stable branch, between two backward impacts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Segment {
    /// Backward impacts before it.
    pub impacts: u32,
    /// The least distance `|y − E| / lift` on it (on the sampling grid) and the backward time
    /// and eigen-coordinates `(c_s, |c_u|) / lift` there.
    pub min_distance: f64,
    pub time: f64,
    pub stable_coordinate: f64,
    pub unstable_amplitude: f64,
    /// The angle `atan2(c_b, c_a)` there.
    pub unstable_phase: f64,
    /// `(c_s, |c_u|) / lift` where it ends (at the next backward impact, or on escape).
    pub end: [f64; 2],
}

/// The backward stable branch, flight by flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StableBranch {
    pub branch: Branch,
    pub segments: Vec<Segment>,
    /// It left for good (`|y − E| > ESCAPE·lift`, the backward flow blew up, or it left the
    /// domain).
    pub escaped: bool,
    /// It left the domain (a pressure below 0 backwards): no orbit of the valve comes from
    /// there, so the branch has no further flights.
    pub left_domain: bool,
    pub time: f64,
}

struct Tracker {
    basis: Eigenbasis,
    lift: f64,
    segments: Vec<Segment>,
    escaped: bool,
    /// `(c_s, |c_u|) / lift` at the last sample.
    last: [f64; 2],
}

impl Tracker {
    fn current(&mut self) -> &mut Segment {
        let n = self.segments.len();
        &mut self.segments[n - 1]
    }

    fn new_segment(&mut self, impacts: u32) {
        self.segments.push(Segment {
            impacts,
            min_distance: f64::INFINITY,
            time: 0.0,
            stable_coordinate: f64::NAN,
            unstable_amplitude: f64::NAN,
            unstable_phase: f64::NAN,
            end: [f64::NAN; 2],
        });
    }

    fn scaled(&self, y: &State<3>) -> (f64, f64, f64, f64) {
        let c = self.basis.coordinates(y) / self.lift;
        (
            (y - self.basis.centre).norm() / self.lift,
            c[0],
            c[1].hypot(c[2]),
            c[2].atan2(c[1]),
        )
    }
}

impl Observer<4> for Tracker {
    fn on_event(&mut self, event: &Event<4>) {
        if event.kind == EventKind::Impact {
            let (_, cs, cu, _) = self.scaled(&Reversed::physical(&event.before));
            self.current().end = [cs, cu];
            let k = self.segments.len() as u32;
            self.new_segment(k);
        }
    }

    fn on_sample(&mut self, time: f64, s: &State<4>, _mode: Mode) {
        if self.escaped {
            return;
        }
        let (d, cs, cu, phase) = self.scaled(&Reversed::physical(s));
        if d.is_finite() {
            self.last = [cs, cu];
        }
        if d > ESCAPE || !d.is_finite() {
            self.escaped = true;
            self.current().end = [cs, cu];
            return;
        }
        let seg = self.current();
        if d < seg.min_distance {
            *seg = Segment {
                min_distance: d,
                time,
                stable_coordinate: cs,
                unstable_amplitude: cu,
                unstable_phase: phase,
                ..*seg
            };
        }
    }
}

/// Sampling interval of the backward branch (its closest approach to E is taken on it).
const SAMPLE: f64 = 1e-3;

/// The backward stable branch at `params`, flight by flight, until it escapes, has made
/// `setup.max_impacts` backward impacts, or `setup.max_time` has passed.
pub fn stable_branch(
    params: &ValveParams,
    setup: &GapSetup,
    branch: Branch,
) -> Result<StableBranch, AnalysisError> {
    let basis = Eigenbasis::new(params)?;
    let lift = basis.centre[0];
    let model = Reversed {
        valve: ReliefValve::new(*params)?,
        form: Form::sphere(basis.centre),
    };
    let options = SimOptions {
        impacts: ImpactPolicy {
            bypass: false,
            settle_speed: 0.0,
        },
        ..setup.sim
    };
    let start = basis.centre + basis.stable * (branch.sign() * setup.start * lift);
    let mut sim = Simulator::new(model, 0.0, model.lift(start), options)?;
    let mut tracker = Tracker {
        basis,
        lift,
        segments: Vec::new(),
        escaped: false,
        last: [f64::NAN; 2],
    };
    let mut left_domain = false;
    tracker.new_segment(0);
    while !tracker.escaped
        && sim.time() < setup.max_time
        && tracker.segments.len() as u32 <= setup.max_impacts
    {
        let target = (sim.time() + 0.25).min(setup.max_time);
        match sim.advance_sampled(target, SAMPLE, &mut tracker) {
            Ok(()) => {}
            // Backwards the valve is anti-damped: far from E the flow blows up in finite time,
            // or it leaves the domain (negative pressure). Either way the branch has left.
            Err(SimError::Solver(SolverError::NonFinite { .. })) => tracker.escaped = true,
            Err(SimError::Domain { .. }) => {
                tracker.escaped = true;
                left_domain = true;
            }
            Err(e) => return Err(e.into()),
        }
        if tracker.escaped && tracker.current().end[0].is_nan() {
            let last = tracker.last;
            tracker.current().end = last;
        }
    }
    Ok(StableBranch {
        branch,
        segments: tracker.segments,
        escaped: tracker.escaped,
        left_domain,
        time: sim.time(),
    })
}

impl StableBranch {
    /// The side of the unstable manifold on which backward flight `k` passes E: the sign of
    /// `c_s` at its end (None if there is no such flight).
    pub fn side(&self, k: usize) -> Option<f64> {
        self.segments
            .get(k)
            .map(|s| s.end[0])
            .filter(|c| c.is_finite())
            .map(f64::signum)
    }
}

/// The signed gap of flight `k`: its `c_s` at the closest approach to E carried by the
/// linear flow to `|c_u| = lift`, `c_s·|c_u|^{|λ|/σ}` (lengths in lifts).
pub fn linear_gap(segment: &Segment, basis: &Eigenbasis) -> f64 {
    segment.stable_coordinate * segment.unstable_amplitude.powf(-basis.lambda / basis.sigma)
}

impl Segment {
    /// The angle on the unstable circle of radius `start` (in lifts) of the orbit of the
    /// unstable manifold that this flight follows near E: the linear flow turns the angle
    /// by `−ω·t` while the amplitude grows by `e^{σt}`.
    pub fn unstable_angle(&self, basis: &Eigenbasis, start: f64) -> f64 {
        let turn = basis.omega / basis.sigma * (self.unstable_amplitude / start).ln();
        (self.unstable_phase + turn).rem_euclid(std::f64::consts::TAU)
    }
}

/// A sign change of the side of backward flight `flight` between two parameter values,
/// bisected.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Located {
    pub param: Param,
    pub branch: Branch,
    /// The backward flight (after this many backward impacts) whose side changes.
    pub flight: usize,
    pub bracket: [f64; 2],
    pub bisections: u32,
    /// Least distance `|y − E| / lift` of that flight at the two ends of the first and of
    /// the final bracket: at a homoclinic parameter it shrinks with the bracket.
    pub first_distance: [f64; 2],
    pub final_distance: [f64; 2],
    /// The linear gaps at the ends of the final bracket (opposite signs).
    pub final_gap: [f64; 2],
    /// The final distance is below [`HOMOCLINIC_DISTANCE`] at both ends: the branch passes
    /// through E inside the bracket (not a grazing of the seat, where the side also flips).
    pub homoclinic: bool,
}

/// The least distance (in lifts) to E of the flight whose side changes, at the final bracket,
/// below which the change is a homoclinic orbit. The distance shrinks like
/// `|Δp|^{σ/(σ+|λ|)}` (≈ `|Δp|^0.26`) with the bracket; at 1e-10 it is about 1e-2·(scale).
pub const HOMOCLINIC_DISTANCE: f64 = 0.05;

struct End {
    value: f64,
    side: f64,
    distance: f64,
    gap: f64,
}

fn end(
    base: &ValveParams,
    param: Param,
    setup: &GapSetup,
    branch: Branch,
    flight: usize,
    value: f64,
) -> Result<Option<End>, AnalysisError> {
    let params = param.set(base, value);
    let basis = Eigenbasis::new(&params)?;
    let b = stable_branch(&params, setup, branch)?;
    Ok(b.side(flight).map(|side| {
        let s = &b.segments[flight];
        End {
            value,
            side,
            distance: s.min_distance,
            gap: linear_gap(s, &basis),
        }
    }))
}

/// Bisects `[a, b]` in `param` on the side of backward flight `flight` of `branch`, to a
/// bracket of `tol` (or until the flight no longer exists at the midpoint).
#[allow(clippy::too_many_arguments)]
pub fn bisect(
    base: &ValveParams,
    param: Param,
    setup: &GapSetup,
    branch: Branch,
    flight: usize,
    a: f64,
    b: f64,
    tol: f64,
) -> Result<Option<Located>, AnalysisError> {
    let ends = (
        end(base, param, setup, branch, flight, a)?,
        end(base, param, setup, branch, flight, b)?,
    );
    let (Some(mut lo), Some(mut hi)) = ends else {
        return Ok(None);
    };
    if lo.side == hi.side {
        return Ok(None);
    }
    let first_distance = [lo.distance, hi.distance];
    let mut bisections = 0;
    while (hi.value - lo.value).abs() > tol && bisections < 200 {
        let Some(mid) = end(
            base,
            param,
            setup,
            branch,
            flight,
            0.5 * (lo.value + hi.value),
        )?
        else {
            break;
        };
        bisections += 1;
        if mid.side == lo.side {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let final_distance = [lo.distance, hi.distance];
    Ok(Some(Located {
        param,
        branch,
        flight,
        bracket: [lo.value, hi.value],
        bisections,
        first_distance,
        final_distance,
        final_gap: [lo.gap, hi.gap],
        homoclinic: final_distance.iter().all(|d| *d < HOMOCLINIC_DISTANCE),
    }))
}

/// One value of a scan: both branches, or why the value was refused.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScanPoint {
    pub value: f64,
    pub branches: Result<[StableBranch; 2], String>,
}

/// The backward branches over `values` of `param`, and every sign change of a flight's side
/// between neighbours, bisected to `tol`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GapScan {
    pub param: Param,
    pub points: Vec<ScanPoint>,
    pub located: Vec<Located>,
}

pub fn scan_gap(
    base: &ValveParams,
    param: Param,
    values: &[f64],
    setup: &GapSetup,
    tol: f64,
) -> Result<GapScan, AnalysisError> {
    let run = |v: f64| -> Result<[StableBranch; 2], AnalysisError> {
        let p = param.set(base, v);
        Ok([
            stable_branch(&p, setup, Branch::Seat)?,
            stable_branch(&p, setup, Branch::Away)?,
        ])
    };
    let points: Vec<ScanPoint> = values
        .iter()
        .map(|&value| ScanPoint {
            value,
            branches: run(value).map_err(|e| e.to_string()),
        })
        .collect();
    let mut located = Vec::new();
    for w in points.windows(2) {
        let (Ok(x), Ok(y)) = (&w[0].branches, &w[1].branches) else {
            continue;
        };
        for (bx, by) in x.iter().zip(y) {
            // Only the first flight whose side differs: later flights follow different paths.
            let n = bx.segments.len().min(by.segments.len());
            if let Some(k) = (0..n).find(|&k| bx.side(k) != by.side(k))
                && let Some(l) = bisect(
                    base, param, setup, bx.branch, k, w[0].value, w[1].value, tol,
                )?
            {
                located.push(l);
            }
        }
    }
    Ok(GapScan {
        param,
        points,
        located,
    })
}
