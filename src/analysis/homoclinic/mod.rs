//! The search for the Shilnikov homoclinic orbit (thesis ch. 5) to the free-flight equilibrium
//! `E`, a saddle-focus with a 1-D stable and a 2-D unstable manifold (`equilibrium.rs`).
//!
//! On a small sphere `|y − E| = ρ`: the stable manifold meets it in two points `s±` (integrated
//! backwards from `E ± ε·v_s` to the sphere), the unstable manifold leaves it through a closed
//! curve, and its trajectories (started on a circle of radius ε in the unstable eigenplane, and
//! run through impacts, bypass and stick by the simulator) may come back into the sphere: the
//! returning curve. The orbit is homoclinic where the returning curve passes through `s±`. Each
//! trajectory carries its squared distance to `E` as a fourth state, so the entries into the
//! sphere are located by the simulator as section crossings.

pub mod eigen;
pub mod gap;
pub mod lifted;

use nalgebra::{Complex, Vector3};
use serde::Serialize;

use super::equilibrium::equilibrium;
use super::poincare::AnalysisError;
use crate::model::{DomainError, ReliefValve, State, ValveParams, bypass::BypassVerdict, jacobian};
use crate::sim::{Crossing, HybridModel, Mode, Observer, Section, SimOptions, Simulator};

/// The valve with the squared distance to a point `centre` as a fourth state, run forwards or
/// (`sign = −1`, free flight only) backwards in time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Distanced {
    valve: ReliefValve,
    centre: State<3>,
    sign: f64,
}

impl Distanced {
    fn lift(&self, y: State<3>) -> State<4> {
        State::<4>::new(y[0], y[1], y[2], (y - self.centre).norm_squared())
    }

    fn with_rate(&self, y: &State<3>, f: State<3>) -> State<4> {
        let f = f * self.sign;
        State::<4>::new(f[0], f[1], f[2], 2.0 * (y - self.centre).dot(&f))
    }
}

fn state3(s: &State<4>) -> State<3> {
    State::<3>::new(s[0], s[1], s[2])
}

impl HybridModel<4> for Distanced {
    fn flight_field(&self, s: &State<4>) -> State<4> {
        let y = state3(s);
        self.with_rate(&y, self.valve.flight_field(&y))
    }

    fn stick_field(&self, s: &State<4>) -> State<4> {
        let y = state3(s);
        self.with_rate(&y, self.valve.stick_field(&y))
    }

    fn acceleration(&self, s: &State<4>) -> f64 {
        self.valve.acceleration(&state3(s)) * self.sign
    }

    fn impact(&self, s: &State<4>) -> State<4> {
        self.lift(self.valve.impact(&state3(s)))
    }

    fn bypass(&self, s: &State<4>) -> BypassVerdict<4> {
        match self.valve.bypass(&state3(s)) {
            BypassVerdict::Apply(b) => BypassVerdict::Apply(crate::model::bypass::Bypass {
                chatter_time: b.chatter_time,
                end_state: self.lift(b.end_state),
            }),
            BypassVerdict::NotAccumulating => BypassVerdict::NotAccumulating,
            BypassVerdict::WouldLeave => BypassVerdict::WouldLeave,
            BypassVerdict::NotConverged { difference } => {
                BypassVerdict::NotConverged { difference }
            }
        }
    }

    fn stick_state(&self, s: &State<4>) -> State<4> {
        self.lift(self.valve.stick_state(&state3(s)))
    }

    fn release_indicator(&self, s: &State<4>) -> f64 {
        self.valve.release_indicator(&state3(s))
    }

    fn release_state(&self, s: &State<4>) -> State<4> {
        self.lift(self.valve.release_state(&state3(s)))
    }

    fn check_state(&self, s: &State<4>) -> Result<(), DomainError> {
        let y = state3(s);
        if self.sign < 0.0 && y[0] <= 0.0 {
            // Backwards in time an impact would need the inverse impact law; the local stable
            // manifold near E never reaches the seat, so reaching it means the sphere is too big.
            return Err(DomainError {
                name: "lift",
                value: y[0],
                domain: "lift > 0 on the backward stable manifold (make the sphere smaller)",
            });
        }
        self.valve.check_state(&y)
    }
}

/// The first entry into the sphere (a falling crossing of the squared distance).
#[derive(Default)]
struct FirstEntry(Option<(f64, State<3>)>);

impl Observer<4> for FirstEntry {
    fn on_section(&mut self, time: f64, s: &State<4>, _mode: Mode) {
        if self.0.is_none() {
            self.0 = Some((time, state3(s)));
        }
    }
}

/// A trajectory of the unstable manifold counts as returning only after it has been this many
/// radii away from E.
pub const FAR: f64 = 10.0;

/// How the manifolds are computed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SphereSetup {
    /// The radius ρ of the sphere around E.
    pub radius: f64,
    /// The distance ε from E at which the manifolds are started (ε ≪ ρ).
    pub start: f64,
    /// Trajectories on the unstable circle.
    pub points: usize,
    /// Give up on a trajectory that has not returned by then.
    pub max_time: f64,
    pub sim: SimOptions,
}

/// The manifolds on the sphere at one parameter set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SphereCut {
    pub q: f64,
    pub equilibrium: [f64; 3],
    /// `s+` and `s−`: where the stable manifold's two branches meet the sphere.
    pub stable: [[f64; 3]; 2],
    /// For each trajectory of the unstable circle: its angle and where it re-enters the sphere
    /// (None: it did not return within `max_time`).
    pub returns: Vec<(f64, Option<[f64; 3]>)>,
    /// The point of the returning curve nearest to each stable point: its angle and distance.
    pub nearest: [(f64, f64); 2],
    /// The distance of each stable point from the returning curve, signed by the side of the
    /// curve it lies on: it passes through zero at a homoclinic orbit.
    pub signed_distance: [f64; 2],
}

fn to_array(y: &State<3>) -> [f64; 3] {
    [y[0], y[1], y[2]]
}

/// The point where the trajectory of `model` from `start` crosses the sphere in `direction`.
fn sphere_crossing(
    model: Distanced,
    start: State<3>,
    radius: f64,
    direction: Crossing,
    setup: &SphereSetup,
) -> Result<Option<State<3>>, AnalysisError> {
    let options = SimOptions {
        section: Some(Section {
            component: 3,
            value: radius * radius,
            direction,
        }),
        ..setup.sim
    };
    let mut sim = Simulator::new(model, 0.0, model.lift(start), options)?;
    let mut entry = FirstEntry::default();
    while entry.0.is_none() && sim.time() < setup.max_time {
        let target = (sim.time() + 0.25).min(setup.max_time);
        sim.advance_to(target, &mut entry)?;
    }
    Ok(entry.0.map(|(_, y)| y))
}

/// The manifolds of E on the sphere at `params`.
pub fn sphere_cut(params: &ValveParams, setup: &SphereSetup) -> Result<SphereCut, AnalysisError> {
    params.validate()?;
    if !(setup.start > 0.0 && setup.start < setup.radius && setup.points >= 4) {
        return Err(AnalysisError::Invalid(format!(
            "need 0 < start < radius and at least 4 points: {setup:?}"
        )));
    }
    let e = equilibrium(params);
    if !e.saddle_focus {
        return Err(AnalysisError::Invalid(format!(
            "the equilibrium at q = {} is not a saddle-focus",
            params.q
        )));
    }
    let centre = State::<3>::new(e.lift, e.velocity, e.pressure);
    let valve = ReliefValve::new(*params)?;
    let j = jacobian::flight_field_jacobian(params, &centre).wrt_state;
    // The stable eigenvector: the null vector of J − λ_s·I (cross product of two rows).
    let shifted = j - nalgebra::Matrix3::identity() * e.real_eigenvalue;
    let (r0, r1, r2) = (
        shifted.row(0).transpose(),
        shifted.row(1).transpose(),
        shifted.row(2).transpose(),
    );
    let candidates = [r0.cross(&r1), r0.cross(&r2), r1.cross(&r2)];
    let vs = candidates
        .iter()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .map(|v| v.normalize())
        .unwrap_or(Vector3::new(0.0, 0.0, 1.0));
    let backward = Distanced {
        valve,
        centre,
        sign: -1.0,
    };
    let mut stable = [[f64::NAN; 3]; 2];
    for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
        let start = centre + vs * (sign * setup.start);
        let hit = sphere_crossing(backward, start, setup.radius, Crossing::Rising, setup)?;
        let hit = hit.ok_or_else(|| {
            AnalysisError::Invalid("the backward stable manifold did not reach the sphere".into())
        })?;
        stable[k] = to_array(&hit);
    }
    // The unstable eigenplane: real and imaginary parts of the eigenvector of ρ + iω.
    let jc = j.map(|v| Complex::new(v, 0.0));
    let mu = Complex::new(e.complex_real_part, e.complex_imag_part);
    let shifted = jc - nalgebra::Matrix3::<Complex<f64>>::identity() * mu;
    let (c0, c1) = (shifted.row(0).transpose(), shifted.row(1).transpose());
    let w = c0.cross(&c1).map(|z| z.conj());
    let (a, b) = (w.map(|z| z.re), w.map(|z| z.im));
    let scale = a.norm().max(b.norm());
    let (a, b) = (a / scale, b / scale);
    let unstable = Unstable {
        model: Distanced {
            valve,
            centre,
            sign: 1.0,
        },
        a,
        b,
        setup: *setup,
    };
    let mut returns = Vec::with_capacity(setup.points);
    for k in 0..setup.points {
        let theta = std::f64::consts::TAU * k as f64 / setup.points as f64;
        returns.push((theta, unstable.returning(theta)?.map(|y| to_array(&y))));
    }
    let mut nearest = [(f64::NAN, f64::INFINITY); 2];
    let mut signed = [f64::NAN; 2];
    for k in 0..2 {
        (nearest[k], signed[k]) = unstable.closest(&returns, &State::<3>::from(stable[k]))?;
    }
    Ok(SphereCut {
        q: params.q,
        equilibrium: to_array(&centre),
        stable,
        returns,
        nearest,
        signed_distance: signed,
    })
}

/// The trajectories of the unstable manifold, started on its circle in the eigenplane.
struct Unstable {
    model: Distanced,
    a: State<3>,
    b: State<3>,
    setup: SphereSetup,
}

impl Unstable {
    /// Where the trajectory from angle `theta` re-enters the sphere, if it does.
    fn returning(&self, theta: f64) -> Result<Option<State<3>>, AnalysisError> {
        let setup = &self.setup;
        let offset = self.a * theta.cos() + self.b * theta.sin();
        let start = self.model.centre + offset * (setup.start / offset.norm());
        // Go well away first (the distance to E oscillates along the spiral, whose eigenbasis
        // is not orthogonal, so a trajectory just out of the sphere may dip back into it),
        // then look for the entry.
        let far = FAR * setup.radius;
        let out = sphere_crossing(self.model, start, far, Crossing::Rising, setup)?;
        match out {
            Some(y) => sphere_crossing(self.model, y, setup.radius, Crossing::Falling, setup),
            None => Ok(None),
        }
    }

    /// The point of the returning curve nearest to `s`: `(angle, distance)`, and the signed
    /// distance of `s` across the curve on the sphere (its sign says on which side `s` lies).
    /// The curve is the polyline through the samples, refined by halving the angle where a
    /// chord passes within twice its length of `s` (the manifold is stretched strongly:
    /// neighbouring samples return far apart, and a chord alone may pass `s` where the curve
    /// does not), down to chords of `RESOLVED·ρ`; only unrefined chords count.
    fn closest(
        &self,
        samples: &[(f64, Option<[f64; 3]>)],
        s: &State<3>,
    ) -> Result<((f64, f64), f64), AnalysisError> {
        const RESOLVED: f64 = 1e-6;
        const MAX_DEPTH: u32 = 24;
        const MAX_EVALUATIONS: usize = 4000;
        let normal = (s - self.model.centre).normalize();
        let n = samples.len();
        let mut stack = Vec::new();
        for k in 0..n {
            let (ta, ya) = samples[k];
            let (tb, yb) = samples[(k + 1) % n];
            let tb = if k + 1 == n {
                tb + std::f64::consts::TAU
            } else {
                tb
            };
            if let (Some(a), Some(b)) = (ya, yb) {
                stack.push(((ta, State::<3>::from(a)), (tb, State::<3>::from(b)), 0u32));
            }
        }
        let mut best: Option<(f64, f64, f64)> = None;
        let mut evaluations = 0;
        while let Some((a, b, depth)) = stack.pop() {
            let chord = b.1 - a.1;
            let len = chord.norm();
            let tau = if len > 0.0 {
                ((s - a.1).dot(&chord) / (len * len)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p = a.1 + chord * tau;
            let d = (s - p).norm();
            let refine = d <= 2.0 * len
                && len > RESOLVED * self.setup.radius
                && depth < MAX_DEPTH
                && evaluations < MAX_EVALUATIONS;
            if refine {
                let mid = 0.5 * (a.0 + b.0);
                evaluations += 1;
                if let Some(z) = self.returning(mid)? {
                    stack.push((a, (mid, z), depth + 1));
                    stack.push(((mid, z), b, depth + 1));
                    continue;
                }
            }
            if best.is_none_or(|(_, bd, _)| d < bd) {
                let signed = if len > 0.0 {
                    (p - s).cross(&(chord / len)).dot(&normal)
                } else {
                    f64::NAN
                };
                best = Some((a.0 + tau * (b.0 - a.0), d, signed));
            }
        }
        Ok(match best {
            Some((t, d, signed)) => ((t.rem_euclid(std::f64::consts::TAU), d), signed),
            None => ((f64::NAN, f64::INFINITY), f64::NAN),
        })
    }
}

/// Coordinates on the sphere's tangent plane at the stable point `s`, for plotting: the
/// returned points projected, in units of the radius.
pub fn chart(cut: &SphereCut, which: usize) -> Vec<(f64, f64)> {
    let e = State::<3>::from(cut.equilibrium);
    let s = State::<3>::from(cut.stable[which]);
    let n = (s - e).normalize();
    let helper = if n[0].abs() < 0.9 {
        Vector3::new(1.0, 0.0, 0.0)
    } else {
        Vector3::new(0.0, 1.0, 0.0)
    };
    let u = n.cross(&helper).normalize();
    let v = n.cross(&u);
    let radius = (s - e).norm();
    cut.returns
        .iter()
        .filter_map(|(_, y)| y.map(State::<3>::from))
        // The hemisphere facing s only: the chart is one-to-one there.
        .filter(|y| (y - e).dot(&n) > 0.0)
        .map(|y| ((y - s).dot(&u) / radius, (y - s).dot(&v) / radius))
        .collect()
}

/// A scan of the returning curve's distance from the stable points over `q`, with a
/// homoclinic candidate where the signed distance changes sign on the same piece of curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scan {
    pub cuts: Vec<SphereCut>,
    /// Brackets `[q_a, q_b]` (and which stable point) where the signed distance changes sign
    /// with the nearest angle moving less than two samples and both distances below 10 % of
    /// the radius: a crossing of the stable point by one piece of the returning curve.
    pub candidates: Vec<(usize, f64, f64)>,
    /// Each candidate bisected in q: a homoclinic point if the distance shrinks with the
    /// bracket, two strands of the curve on either side of the stable point if it does not.
    pub located: Vec<Located>,
}

/// A candidate bisected in q.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Located {
    /// 0 for `s+`, 1 for `s−`.
    pub stable_point: usize,
    pub bracket: [f64; 2],
    /// The distances at the ends of the first and of the final bracket.
    pub first_distance: f64,
    pub final_distance: f64,
    /// The final distance is below 1e-3 of the first: the returning curve passes through the
    /// stable point inside the bracket.
    pub homoclinic: bool,
}

/// Bisects the candidate `[qa, qb]` on the sign of the signed distance of stable point `k`.
fn bisect_candidate(
    base: &ValveParams,
    setup: &SphereSetup,
    k: usize,
    a: &SphereCut,
    b: &SphereCut,
) -> Result<Located, AnalysisError> {
    let first = a.nearest[k].1.max(b.nearest[k].1);
    let (mut qa, mut qb) = (a.q, b.q);
    let mut sa = a.signed_distance[k];
    let mut last = first;
    for _ in 0..BISECTIONS {
        let q = 0.5 * (qa + qb);
        let cut = sphere_cut(&ValveParams { q, ..*base }, setup)?;
        let sq = cut.signed_distance[k];
        last = cut.nearest[k].1;
        if sq * sa > 0.0 {
            (qa, sa) = (q, sq);
        } else {
            qb = q;
        }
    }
    Ok(Located {
        stable_point: k,
        bracket: [qa, qb],
        first_distance: first,
        final_distance: last,
        homoclinic: last < 1e-3 * first,
    })
}

/// Bisections of a homoclinic candidate (a bracket 2^-16 of the scan's spacing).
const BISECTIONS: usize = 16;

/// Scans `values` of q from `base`.
pub fn scan(
    base: &ValveParams,
    values: &[f64],
    setup: &SphereSetup,
) -> Result<Scan, AnalysisError> {
    let mut cuts = Vec::with_capacity(values.len());
    for &q in values {
        cuts.push(sphere_cut(&ValveParams { q, ..*base }, setup)?);
    }
    let spacing = std::f64::consts::TAU / setup.points as f64;
    let mut candidates = Vec::new();
    for w in cuts.windows(2) {
        for k in 0..2 {
            let (a, b) = (&w[0], &w[1]);
            let same_piece = (a.nearest[k].0 - b.nearest[k].0).abs() < 2.0 * spacing;
            let near = a.nearest[k].1.max(b.nearest[k].1) < 0.1 * setup.radius;
            let flips = a.signed_distance[k] * b.signed_distance[k] < 0.0;
            if same_piece && near && flips {
                candidates.push((k, a.q, b.q));
            }
        }
    }
    let mut located = Vec::with_capacity(candidates.len());
    for &(k, qa, qb) in &candidates {
        let a = cuts.iter().find(|c| c.q == qa);
        let b = cuts.iter().find(|c| c.q == qb);
        if let (Some(a), Some(b)) = (a, b) {
            located.push(bisect_candidate(base, setup, k, a, b)?);
        }
    }
    Ok(Scan {
        cuts,
        candidates,
        located,
    })
}
