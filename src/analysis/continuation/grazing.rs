//! Pseudo-arclength continuation across grazings on fixed impact itineraries (the thesis's
//! toolbox): along a piece of branch one flight is held as a [`Feature`], so the map is smooth
//! there on both sides of its grazing. When the feature's test function leaves its admissible
//! side the grazing orbit is located by Newton on `(F, g) = 0`, checked to bracket the sign
//! change within `locate_tolerance`, reported, and the branch goes on on the neighbouring
//! itinerary (one impact more or fewer) from that orbit. When an impact elsewhere in the orbit
//! appears or vanishes between two points, the feature is moved onto it (the orbit is the same
//! on both itineraries where both are admissible) and the step is taken again.

use nalgebra::{Matrix4, Vector2, Vector4};

use super::ContinuationError;
use super::branch::{Branch, BranchPoint, Settings, SpecialKind, SpecialPoint, Stop};
use super::floquet::{multipliers, period_doubling_test, saddle_node_test};
use super::itinerary::{Feature, FeatureKind, ItineraryValue};
use super::section_map::MapSetup;

/// A corrected point on an itinerary.
#[derive(Debug, Clone)]
pub struct Node {
    pub u: Vector4<f64>,
    pub value: ItineraryValue,
    pub tangent: Vector4<f64>,
    pub feature: Feature,
    pub iterations: usize,
}

/// The weight of `τ` in the arclength: near a flat lowest point `τ` moves hundreds of times
/// faster than the orbit, and unweighted it would take up the steps.
const TAU_WEIGHT: f64 = 1e-2;

/// A turn sharper than `Settings::min_turn_cosine` is taken as a corner of the branch (and
/// warned of) once the step is below this fraction of the largest step: refusing it would stop
/// the branch, and a step that short cannot jump to another branch.
const CORNER_STEP: f64 = 1e-4;

/// The largest distance of one plain return from a point on a held itinerary for it to be
/// the simulator's periodic orbit. Measured: at most 1e-10 along the branch from 0.0201 to
/// 0.0202; 6.8e-8 to 7e-6 (and 55 to 72 impacts for the itinerary's 54) on the virtual family
/// the branch from 0.0195 followed past 0.020059255 before this check; where a second flight
/// reaches the seat while one is held, it jumps from below 1e-9 to 6e-9 over 1e-12 in q. (All
/// at the default rtol 1e-10; at 1e-12 the branches from 0.0195 stay within it to the end of
/// their intervals, across 17 and 32 grazings: `tests/analysis_continuation_grazing.rs`.)
const PLAIN_GAP: f64 = 1e-9;

/// The fraction of the next flight the seat stays ignored after the feature's time.
const HOLD_FRACTION: f64 = 0.3;

/// The unit null vector of the 3 × 4 `∂F/∂u` (its signed 3 × 3 minors), oriented along `hint`.
fn tangent(v: &ItineraryValue, hint: &Vector4<f64>) -> Vector4<f64> {
    let j = &v.jac;
    let minor = |skip: usize| {
        let cols: Vec<usize> = (0..4).filter(|&c| c != skip).collect();
        nalgebra::Matrix3::from_fn(|r, c| j[(r, cols[c])]).determinant()
    };
    let t = Vector4::new(minor(0), -minor(1), minor(2), -minor(3));
    let n = t.norm();
    if !(n.is_finite() && n > 0.0) {
        return *hint;
    }
    let t = t / n;
    if t.dot(hint) < 0.0 { -t } else { t }
}

fn total(v: &ItineraryValue) -> u64 {
    v.impacts.iter().sum()
}

struct Tracker<'a> {
    setup: &'a MapSetup,
    settings: &'a Settings,
    evaluations: usize,
}

impl Tracker<'_> {
    /// The itinerary at the scaled unknowns `(x1, x2, TAU_WEIGHT·τ, p)`.
    fn eval(&mut self, f: &Feature, u: &Vector4<f64>) -> Result<ItineraryValue, ContinuationError> {
        self.evaluations += 1;
        let real = Vector4::new(u[0], u[1], u[2] / TAU_WEIGHT, u[3]);
        let mut v = self.setup.eval_itinerary(f, &real)?;
        for i in 0..3 {
            v.jac[(i, 2)] /= TAU_WEIGHT;
        }
        v.test_gradient[2] /= TAU_WEIGHT;
        Ok(v)
    }

    /// Newton on `F(u) = 0`, `d·(u − through) = 0` (the step halved while it does not reduce
    /// the residual, as in the plain branch).
    fn correct(
        &mut self,
        f: &Feature,
        through: &Vector4<f64>,
        d: &Vector4<f64>,
    ) -> Result<Node, ContinuationError> {
        let newton = self.settings.newton;
        let residual_of = |u: &Vector4<f64>, v: &ItineraryValue| {
            v.residual.amax().max(d.dot(&(u - through)).abs())
        };
        let mut u = *through;
        let mut v = self.eval(f, &u)?;
        let mut residual = residual_of(&u, &v);
        for iterations in 0..=newton.max_iterations {
            if residual < newton.tolerance {
                return Ok(Node {
                    tangent: tangent(&v, d),
                    u,
                    value: v,
                    feature: *f,
                    iterations,
                });
            }
            if iterations == newton.max_iterations {
                break;
            }
            let mut a = Matrix4::zeros();
            a.fixed_view_mut::<3, 4>(0, 0).copy_from(&v.jac);
            a.set_row(3, &d.transpose());
            let rhs = Vector4::new(
                v.residual[0],
                v.residual[1],
                v.residual[2],
                d.dot(&(u - through)),
            );
            let du = a.lu().solve(&rhs).ok_or(ContinuationError::Singular {
                value: u[3],
                x: [u[0], u[1]],
            })?;
            let mut lambda = 1.0;
            loop {
                let trial = u - du * lambda;
                let r = self
                    .eval(f, &trial)
                    .map(|tv| (residual_of(&trial, &tv), tv));
                match r {
                    Ok((r, tv)) if r < residual || lambda < 0.1 => {
                        (u, v, residual) = (trial, tv, r);
                        break;
                    }
                    Err(e) if lambda < 0.1 => return Err(e),
                    _ => lambda *= 0.5,
                }
            }
        }
        Err(ContinuationError::NewtonFailed {
            value: u[3],
            x: [u[0], u[1]],
            iterations: newton.max_iterations,
            residual,
        })
    }

    /// The grazing orbit between `a` (admissible) and `b` (not): Newton on `(F, g) = 0` from
    /// the point where `g` interpolates to 0. Returns it and the size of the last Newton step
    /// in the parameter.
    fn grazing(&mut self, a: &Node, b: &Node) -> Result<(Node, f64), ContinuationError> {
        let f = a.feature;
        let (ga, gb) = (a.value.test, b.value.test);
        let theta = ga / (ga - gb);
        let mut u = a.u + (b.u - a.u) * theta;
        let mut last_dp = f64::INFINITY;
        for _ in 0..20 {
            let v = self.eval(&f, &u)?;
            let mut m = Matrix4::zeros();
            m.fixed_view_mut::<3, 4>(0, 0).copy_from(&v.jac);
            m.set_row(3, &v.test_gradient);
            let rhs = Vector4::new(v.residual[0], v.residual[1], v.residual[2], v.test);
            let du = m.lu().solve(&rhs).ok_or(ContinuationError::Singular {
                value: u[3],
                x: [u[0], u[1]],
            })?;
            u -= du;
            last_dp = du[3].abs();
            if v.residual.amax() < self.settings.newton.tolerance && last_dp < 1e-12 {
                let v = self.eval(&f, &u)?;
                return Ok((
                    Node {
                        tangent: tangent(&v, &a.tangent),
                        u,
                        value: v,
                        feature: f,
                        iterations: 0,
                    },
                    last_dp,
                ));
            }
        }
        Err(ContinuationError::Discontinuous {
            value: u[3],
            residual: last_dp,
            detail: "Newton on the grazing orbit (F = 0, test = 0) did not converge".into(),
        })
    }

    /// The plain simulator's return from the section point of `n`: how far it lands from the
    /// point, and its impacts. An admissible orbit on any itinerary is the simulator's own
    /// (the held flight does or does not reach the seat as the itinerary says), so a gap
    /// means the itinerary followed an orbit that is not one.
    fn plain_return(&mut self, n: &Node) -> Result<(f64, u64), ContinuationError> {
        self.evaluations += 1;
        let x = Vector2::new(n.u[0], n.u[1]);
        let m = self.setup.at(n.u[3]).eval(&x)?;
        Ok(((m.point - x).amax(), m.impacts.iter().sum()))
    }

    /// Why the point `n` on a held itinerary is not a periodic orbit of the simulator, if it
    /// is not (the plain branch's points are, by construction).
    fn not_the_simulators(&mut self, n: &Node) -> Result<Option<String>, ContinuationError> {
        if n.feature.kind == FeatureKind::Plain {
            return Ok(None);
        }
        let (gap, impacts) = self.plain_return(n)?;
        // The gap alone: next to a grazing the simulator may count the skimming flight as an impact
        // of speed ~0, which does not move the orbit (measured: 55 for 54, 1e-10 away, 1.5e-12
        // in q from the grazing).
        Ok((gap > PLAIN_GAP).then(|| {
            format!(
                "the orbit on the held itinerary ({:?} at the flight after impact {}) is not \
                 the simulator's at {} = {}: one plain return lands {gap:e} from it with \
                 {impacts} impacts, the itinerary's {}",
                n.feature.kind,
                n.feature.before,
                self.setup.param.name(),
                n.u[3],
                total(&n.value)
            )
        }))
    }

    /// Points of the branch on `f` at `±offset` in the parameter from `g` (corrected on the
    /// hyperplanes across the tangent): the bracket of the grazing.
    fn bracket(&mut self, g: &Node, offset: f64) -> Result<[Node; 2], ContinuationError> {
        let t = g.tangent;
        let s = offset / t[3].abs().max(1e-300);
        let lo = self.correct(&g.feature, &(g.u - t * s), &t)?;
        let hi = self.correct(&g.feature, &(g.u + t * s), &t)?;
        Ok([lo, hi])
    }

    /// The same orbit as `a`, with the feature moved onto the impact that appears or vanishes
    /// between `a` and `b`.
    fn refeature(&mut self, a: &Node, b: &Node) -> Result<Node, ContinuationError> {
        let (na, nb) = (total(&a.value), total(&b.value));
        let slowest = |v: &ItineraryValue| {
            v.impact_log
                .iter()
                .enumerate()
                .min_by(|x, y| x.1.1.abs().total_cmp(&y.1.1.abs()))
                .map(|(i, _)| i)
        };
        // The impact's time since the start, and the flight after it.
        let times = |v: &ItineraryValue, j: usize| {
            let after = v.impact_log.get(j + 1).map_or(v.time, |x| x.0);
            (v.impact_log[j].0, after - v.impact_log[j].0)
        };
        let (kind, j, (tau, next)) = if nb + 1 == na {
            let j =
                slowest(&a.value).ok_or_else(|| ContinuationError::Invalid("no impact".into()))?;
            (FeatureKind::Touch, j, times(&a.value, j))
        } else if nb == na + 1 {
            let j =
                slowest(&b.value).ok_or_else(|| ContinuationError::Invalid("no impact".into()))?;
            (FeatureKind::Skip, j, times(&b.value, j))
        } else {
            return Err(ContinuationError::Invalid(format!(
                "the impacts change by more than one between two points ({na} → {nb})"
            )));
        };
        self.hold(a, kind, j, tau, next)
    }

    /// The same orbit as `a`, with its slowest impact held as a touch: where the plain map is
    /// lost at a grazing it could not step across.
    fn hold_slowest(&mut self, a: &Node) -> Result<Node, ContinuationError> {
        let v = &a.value;
        let j = v
            .impact_log
            .iter()
            .enumerate()
            .min_by(|x, y| x.1.1.abs().total_cmp(&y.1.1.abs()))
            .map(|(i, _)| i)
            .ok_or_else(|| ContinuationError::Invalid("no impact to hold".into()))?;
        let after = v.impact_log.get(j + 1).map_or(v.time, |x| x.0);
        let t = v.impact_log[j].0;
        self.hold(a, FeatureKind::Touch, j, t, after - t)
    }

    /// `a` on the itinerary holding the flight after impact `j` (at `tau` since the start,
    /// the next flight lasting `next`).
    fn hold(
        &mut self,
        a: &Node,
        kind: FeatureKind,
        j: usize,
        tau: f64,
        next: f64,
    ) -> Result<Node, ContinuationError> {
        let feature = Feature {
            kind,
            before: j,
            hold: HOLD_FRACTION * next,
        };
        let u = Vector4::new(a.u[0], a.u[1], tau * TAU_WEIGHT, a.u[3]);
        let hint = Vector4::new(0.0, 0.0, 0.0, a.tangent[3]);
        let node = self.correct(&feature, &u, &hint)?;
        if !feature.admissible(node.value.test) {
            return Err(ContinuationError::Invalid(format!(
                "moving the itinerary onto impact {j} gives a virtual orbit (test {:e})",
                node.value.test
            )));
        }
        Ok(Node {
            tangent: tangent(&node.value, &a.tangent),
            ..node
        })
    }
}

fn point_of(n: &Node, index: usize, step: f64) -> BranchPoint {
    let mu = multipliers(&n.value.jac_x);
    BranchPoint {
        index,
        value: n.u[3],
        lift: n.u[0],
        velocity: n.u[1],
        period: n.value.time,
        returns: n.value.impacts.len(),
        norm: Vector2::new(n.u[0], n.u[1]).norm(),
        multipliers: [[mu[0].re, mu[0].im], [mu[1].re, mu[1].im]],
        stable: mu[0].norm() < 1.0,
        impacts: n.value.impacts.clone(),
        stop_impacts: n.value.stop_impacts.clone(),
        complete_chatter: n.value.complete_chatters > 0,
        stick_time: f64::NAN,
        min_impact_speed: n.value.min_impact_speed,
        newton_iterations: n.iterations,
        step,
        jac_x: n.value.jac_x,
    }
}

/// A grazing crossed: where, how well located, and the two itineraries at it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GrazingCrossing {
    pub value: f64,
    /// The grazing orbit: its section point and the time `τ` of the grazing flight.
    pub lift: f64,
    pub velocity: f64,
    pub tau: f64,
    /// The last Newton step in the parameter and the verified bracket of the sign change.
    pub newton_step: f64,
    pub bracket: [f64; 2],
    /// `‖P_before(u) − P_after(u)‖∞` at the grazing orbit: the two itineraries agree there.
    pub itinerary_gap: f64,
    pub before: Feature,
    pub after: Feature,
    pub impacts: [u64; 2],
    /// Whether the branch turned back in the parameter there (a nonsmooth fold).
    pub turns_back: bool,
}

/// A branch continued across grazings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ItineraryBranch {
    pub branch: Branch,
    pub crossings: Vec<GrazingCrossing>,
    /// The itinerary of each point, its time `τ` and the value of its test function.
    pub features: Vec<Feature>,
    pub taus: Vec<f64>,
    pub tests: Vec<f64>,
}

/// [`ItineraryBranch`]'s labels of the points, kept beside `Branch::points` as the branch grows.
struct Labels {
    features: Vec<Feature>,
    taus: Vec<f64>,
    tests: Vec<f64>,
}

impl Labels {
    /// The labels of a new point: `node`'s itinerary and test, and `tau`.
    fn push(&mut self, node: &Node, tau: f64) {
        self.features.push(node.feature);
        self.taus.push(tau);
        self.tests.push(node.value.test);
    }

    /// The last point's labels taken from `node` (the point keeps its place; its itinerary is
    /// `node`'s).
    fn relabel_last(&mut self, node: &Node, tau: f64) {
        if let (Some(f), Some(t), Some(g)) = (
            self.features.last_mut(),
            self.taus.last_mut(),
            self.tests.last_mut(),
        ) {
            (*f, *t, *g) = (node.feature, tau, node.value.test);
        }
    }
}

/// Continues the periodic orbit at `x0` of `setup` (a fixed point of the plain map) across the
/// grazings on its way, towards `settings.to`.
pub fn continue_through_grazings(
    setup: &MapSetup,
    x0: Vector2<f64>,
    settings: &Settings,
) -> Result<ItineraryBranch, ContinuationError> {
    setup.validate()?;
    let mut tracker = Tracker {
        setup,
        settings,
        evaluations: 0,
    };
    let hint = Vector4::new(0.0, 0.0, 0.0, settings.sense());
    let u0 = Vector4::new(x0[0], x0[1], 0.0, setup.value());
    let mut node = tracker.correct(&Feature::PLAIN, &u0, &hint)?;
    node.tangent = tangent(&node.value, &hint);
    let parameter = setup.param.name();
    let mut points = vec![point_of(&node, 0, 0.0)];
    let mut labels = Labels {
        features: Vec::new(),
        taus: Vec::new(),
        tests: Vec::new(),
    };
    labels.push(&node, node.u[2]);
    let mut special = Vec::new();
    let mut crossings = Vec::new();
    let mut warnings = Vec::new();
    let mut h = settings.step;
    let mut refeatured_at = usize::MAX;
    let mut replained_at = usize::MAX;
    let mut held_at = usize::MAX;
    let stop = loop {
        if points.len() >= settings.max_points {
            break Stop::MaxPoints;
        }
        let index = points.len() - 1;
        let predicted = node.u + node.tangent * h;
        let step = tracker.correct(&node.feature, &predicted, &node.tangent);
        let refused = match step {
            Err(e) => Some(e.to_string()),
            Ok(next) => {
                let cosine = next.tangent.dot(&node.tangent);
                // A sharp turn passes once the step is short: a corner (CORNER_STEP, warned of).
                let advance = (next.u - node.u).dot(&node.tangent);
                if let Some(reason) =
                    settings.refused_turn(advance, cosine, h > CORNER_STEP * settings.step_max)
                {
                    Some(reason)
                } else if next.value.complete_chatters != node.value.complete_chatters {
                    break Stop::Failed {
                        reason: format!(
                            "the border: complete chatter {} between points {index} and {} \
                             ({parameter} ≈ {:.12}); continue it with the plain branch",
                            if next.value.complete_chatters > 0 {
                                "begins"
                            } else {
                                "ends"
                            },
                            index + 1,
                            next.u[3]
                        ),
                    };
                } else if node.feature.kind == FeatureKind::Skip
                    && (node.value.jac[(2, 2)] > 0.0) != (next.value.jac[(2, 2)] > 0.0)
                {
                    // The skipped flight's lowest point merges with its highest and vanishes
                    // (the acceleration there passes 0): the flight no longer comes down to the
                    // seat, and the plain map is the orbit's (its lowest lift was positive).
                    match tracker.correct(
                        &Feature::PLAIN,
                        &Vector4::new(node.u[0], node.u[1], 0.0, node.u[3]),
                        &Vector4::new(0.0, 0.0, 0.0, node.tangent[3]),
                    ) {
                        Ok(n) => {
                            // Oriented along the chord in (x, p) from the point before: past
                            // the merger the skip's (x, p) retrace the branch (τ's two roots
                            // meet there), and its tangent is mostly τ's.
                            let t = match points.len() {
                                n if n >= 2 => {
                                    let b = &points[n - 2];
                                    Vector4::new(
                                        node.u[0] - b.lift,
                                        node.u[1] - b.velocity,
                                        0.0,
                                        node.u[3] - b.value,
                                    )
                                }
                                _ => Vector4::new(
                                    node.tangent[0],
                                    node.tangent[1],
                                    0.0,
                                    node.tangent[3],
                                ),
                            };
                            node = Node {
                                tangent: tangent(&n.value, &t),
                                ..n
                            };
                            labels.relabel_last(&node, node.u[2] / TAU_WEIGHT);
                            continue;
                        }
                        Err(e) => Some(format!("cannot leave the skipped flight: {e}")),
                    }
                } else if total(&next.value) != total(&node.value) {
                    // An impact elsewhere appears or vanishes: hold it as the feature instead
                    // (once per point; a second time means the step is too long).
                    if refeatured_at != index {
                        refeatured_at = index;
                        match tracker.refeature(&node, &next) {
                            Ok(n) => {
                                node = n;
                                labels.relabel_last(&node, node.u[2] / TAU_WEIGHT);
                                continue;
                            }
                            Err(e) => Some(format!("cannot hold the changing impact: {e}")),
                        }
                    } else {
                        Some(format!(
                            "the impacts change ({} → {}) on the held itinerary",
                            total(&node.value),
                            total(&next.value)
                        ))
                    }
                } else if node.feature.admissible(node.value.test)
                    && !node.feature.admissible(next.value.test)
                {
                    match cross(&mut tracker, &node, &next, settings, &mut warnings) {
                        Ok((g, after, after_step, crossing, sp)) => {
                            special.push(SpecialPoint {
                                point: point_of(&g, index, 0.0),
                                ..sp
                            });
                            crossings.push(crossing);
                            points.push(point_of(&g, index + 1, h));
                            labels.push(&g, g.u[2] / TAU_WEIGHT);
                            // The first point on the new itinerary.
                            points.push(point_of(&after, index + 2, after_step));
                            labels.push(&after, after.u[2] / TAU_WEIGHT);
                            node = after;
                            h = settings.step.min(h);
                            None
                        }
                        Err(e) => {
                            break Stop::Failed {
                                reason: format!(
                                    "at the grazing between points {index} and {} ({parameter} \
                                     ≈ {:.12}): {e}",
                                    index + 1,
                                    next.u[3]
                                ),
                            };
                        }
                    }
                } else if let Some(why) = tracker
                    .not_the_simulators(&next)
                    .unwrap_or_else(|e| Some(e.to_string()))
                {
                    // Another flight of the orbit reaches the seat where the held one is
                    // skipped: the point before is the simulator's, so go on from it on the
                    // plain map (once per point), where that impact is seen and then held.
                    // Otherwise refused like a failed step: halved and taken again, the branch
                    // stopped with this reason if no step is short enough.
                    let plain = (replained_at != index).then(|| {
                        replained_at = index;
                        tracker.correct(
                            &Feature::PLAIN,
                            &Vector4::new(node.u[0], node.u[1], 0.0, node.u[3]),
                            &Vector4::new(0.0, 0.0, 0.0, node.tangent[3]),
                        )
                    });
                    match plain {
                        Some(Ok(n)) => {
                            let along = Vector4::new(
                                node.tangent[0],
                                node.tangent[1],
                                0.0,
                                node.tangent[3],
                            );
                            node = Node {
                                tangent: tangent(&n.value, &along),
                                ..n
                            };
                            labels.relabel_last(&node, 0.0);
                            warnings.push(format!(
                                "after point {index} ({parameter} = {:.12}) {why}: the branch \
                                 goes on on the plain map from point {index}",
                                node.u[3]
                            ));
                            continue;
                        }
                        Some(Err(e)) => Some(format!("{why} (and the plain map fails: {e})")),
                        None => Some(why),
                    }
                } else {
                    if cosine < settings.min_turn_cosine {
                        warnings.push(format!(
                            "a corner of the branch at point {} ({parameter} = {:.12}): the \
                             tangent turns (cosine {cosine:.3}) over a step of {h:e}",
                            index + 1,
                            next.u[3]
                        ));
                    }
                    // Smooth special points on the piece: a sign change of det(A ∓ I).
                    for (kind, test) in [
                        (SpecialKind::SaddleNode, saddle_node_test as fn(&_) -> f64),
                        (SpecialKind::PeriodDoubling, period_doubling_test),
                    ] {
                        let (ta, tb) = (test(&node.value.jac_x), test(&next.value.jac_x));
                        if (ta > 0.0) != (tb > 0.0) {
                            special.push(locate_smooth(
                                &mut tracker,
                                kind,
                                test,
                                &node,
                                &next,
                                index,
                            ));
                        }
                    }
                    if node.tangent[3] * next.tangent[3] < 0.0 {
                        warnings.push(format!(
                            "the branch turns back in {parameter} between points {index} and {}",
                            index + 1
                        ));
                    }
                    points.push(point_of(&next, index + 1, h));
                    labels.push(&next, next.u[2] / TAU_WEIGHT);
                    if next.iterations <= 3 {
                        h = (h * 1.5).min(settings.step_max);
                    }
                    node = next;
                    None
                }
            }
        };
        if let Some(reason) = refused {
            h *= 0.5;
            if h < settings.step_min && node.feature.kind == FeatureKind::Plain && held_at != index
            {
                // Lost on the plain map: at a grazing, whose slowest impact is to be held.
                held_at = index;
                if let Ok(n) = tracker.hold_slowest(&node) {
                    warnings.push(format!(
                        "the plain map was lost after point {index} ({parameter} = {:.12}): its \
                         slowest impact ({:e}) is held from there ({reason})",
                        node.u[3], node.value.min_impact_speed
                    ));
                    node = n;
                    labels.relabel_last(&node, node.u[2] / TAU_WEIGHT);
                    h = settings.step;
                    continue;
                }
            }
            if h < settings.step_min {
                break Stop::step_underflow(
                    points.len() - 1,
                    parameter,
                    node.u[3],
                    &reason,
                    settings,
                );
            }
            continue;
        }
        if let Some(stop) = settings.interval_stop(node.u[3]) {
            break stop;
        }
    };
    Ok(ItineraryBranch {
        branch: Branch {
            parameter,
            returns: setup.returns,
            points,
            special,
            warnings,
            stop,
            evaluations: tracker.evaluations,
        },
        crossings,
        features: labels.features,
        taus: labels.taus,
        tests: labels.tests,
    })
}

/// Locates the grazing between `a` and `b`, switches the itinerary there and takes the first
/// admissible step on the new one. Returns the grazing orbit, the first point after it and
/// the step to it, the crossing and its special point.
fn cross(
    tracker: &mut Tracker,
    a: &Node,
    b: &Node,
    settings: &Settings,
    warnings: &mut Vec<String>,
) -> Result<(Node, Node, f64, GrazingCrossing, SpecialPoint), ContinuationError> {
    let (g, newton_step) = tracker.grazing(a, b)?;
    let [lo, hi] = tracker.bracket(&g, 0.4 * settings.locate_tolerance)?;
    let verified = a.feature.admissible(lo.value.test) != a.feature.admissible(hi.value.test);
    let after_feature = a.feature.switched();
    let other = tracker.eval(&after_feature, &g.u)?;
    let gap = (other.point - g.value.point).amax();
    let impacts = [total(&a.value), total(&other)];
    // On the new itinerary, along the same sense in the parameter first; a virtual first point
    // means the family turns back there.
    let t_new = tangent(&other, &Vector4::new(0.0, 0.0, 0.0, a.tangent[3]));
    let mut result = None;
    let mut last_err = String::new();
    'outer: for sign in [1.0, -1.0] {
        let mut h = settings.step;
        while h >= settings.step_min {
            let d = t_new * sign;
            match tracker.correct(&after_feature, &(g.u + d * h), &d) {
                Ok(n) if after_feature.admissible(n.value.test) => {
                    result = Some((n, sign < 0.0, h));
                    break 'outer;
                }
                Ok(n) => {
                    last_err = format!("virtual on the new itinerary (test {:e})", n.value.test);
                    break;
                }
                Err(e) => {
                    last_err = e.to_string();
                    h *= 0.5;
                }
            }
        }
    }
    let (after, turns_back, after_step) = result.ok_or_else(|| {
        ContinuationError::Invalid(format!(
            "no admissible orbit on the neighbouring itinerary: {last_err}"
        ))
    })?;
    if turns_back {
        warnings.push(format!(
            "the branch turns back in the parameter at the grazing {:.12} (a nonsmooth fold)",
            g.u[3]
        ));
    }
    let mu = multipliers(&a.value.jac_x)[0];
    let mu_after = multipliers(&after.value.jac_x)[0];
    let crossing = GrazingCrossing {
        value: g.u[3],
        lift: g.u[0],
        velocity: g.u[1],
        tau: g.u[2] / TAU_WEIGHT,
        newton_step,
        bracket: [lo.u[3], hi.u[3]],
        itinerary_gap: gap,
        before: a.feature,
        after: after_feature,
        impacts,
        turns_back,
    };
    let detail = format!(
        "impacts per period {} → {} ({:?} → {:?} at the flight after impact {}); itineraries \
         agree to {gap:e}; last Newton step {newton_step:e}; multiplier {:.6} → {:.6}{}",
        crossing.impacts[0],
        crossing.impacts[1],
        a.feature.kind,
        after_feature.kind,
        a.feature.before,
        mu,
        mu_after,
        if verified {
            ""
        } else {
            "; the test did not change sign across the bracket"
        }
    );
    let sp = SpecialPoint {
        kind: SpecialKind::Grazing,
        parameter: tracker.setup.param.name(),
        value: g.u[3],
        multipliers: point_of(&g, 0, 0.0).multipliers,
        bracket: crossing.bracket,
        located: verified && newton_step <= settings.locate_tolerance,
        smooth: false,
        detail,
        impacts: Some(crossing.impacts),
        point: point_of(&g, 0, 0.0),
    };
    Ok((g, after, after_step, crossing, sp))
}

/// A saddle-node or period doubling on a piece of one itinerary, by bisection in arclength.
fn locate_smooth(
    tracker: &mut Tracker,
    kind: SpecialKind,
    test: fn(&nalgebra::Matrix2<f64>) -> f64,
    a: &Node,
    b: &Node,
    index: usize,
) -> SpecialPoint {
    let (mut lo, mut hi) = (a.clone(), b.clone());
    let sign_lo = test(&lo.value.jac_x) > 0.0;
    let mut failure = None;
    while (hi.u[3] - lo.u[3]).abs() >= tracker.settings.locate_tolerance {
        let chord = hi.u - lo.u;
        let d = chord / chord.norm();
        match tracker.correct(&lo.feature, &(lo.u + chord * 0.5), &d) {
            Ok(m) => {
                if (test(&m.value.jac_x) > 0.0) == sign_lo {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        }
    }
    let point = point_of(&lo, index, 0.0);
    let mu = |n: &Node| multipliers(&n.value.jac_x)[0];
    SpecialPoint {
        kind,
        parameter: tracker.setup.param.name(),
        value: 0.5 * (lo.u[3] + hi.u[3]),
        multipliers: point.multipliers,
        bracket: [lo.u[3], hi.u[3]],
        located: failure.is_none(),
        smooth: true,
        detail: format!(
            "multiplier {:.9} → {:.9} on the itinerary {:?}{}",
            mu(&lo),
            mu(&hi),
            lo.feature.kind,
            failure
                .map(|f| format!("; the location stopped: {f}"))
                .unwrap_or_default()
        ),
        impacts: None,
        point,
    }
}

/// A branch from a start that may lie in complete chatter: the plain branch (exact there: the
/// stick side forgets its start) across the border, handed over at the first change in the
/// impacts per return past it, then across the grazings on fixed itineraries from its last
/// point, each located. The plain part is `None` when the start is already past the border.
pub fn continue_from(
    setup: &MapSetup,
    start: &super::shooting::FixedPoint,
    settings: &Settings,
) -> Result<(Option<Branch>, ItineraryBranch), ContinuationError> {
    if start.map.complete_chatters == 0 {
        return Ok((None, continue_through_grazings(setup, start.x, settings)?));
    }
    let mut plain = super::branch::continue_branch_with(
        setup,
        start,
        settings,
        None,
        super::branch::AtGrazing::HandOver,
    )?;
    let border = plain
        .special
        .iter()
        .find(|s| s.kind == SpecialKind::Border)
        .ok_or_else(|| {
            ContinuationError::Invalid(format!(
                "the plain branch from complete chatter ended ({:?}) before the border",
                plain.stop
            ))
        })?;
    let past = plain
        .points
        .last()
        .filter(|p| p.index > border.point.index && !p.complete_chatter)
        .ok_or_else(|| {
            ContinuationError::Invalid(format!(
                "no point of the plain branch past the border at {} ({:?})",
                border.value, plain.stop
            ))
        })?;
    let rest = continue_through_grazings(
        &setup.at(past.value),
        Vector2::new(past.lift, past.velocity),
        settings,
    )?;
    // Lost past the border before any change in the impacts: taken over all the same.
    if let Stop::Failed { reason } = &plain.stop {
        plain.stop = Stop::HandedOver {
            reason: reason.clone(),
        };
    }
    Ok((Some(plain), rest))
}
