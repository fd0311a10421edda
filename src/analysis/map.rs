//! The approximate one-dimensional Poincaré map of the thesis (ch. 3.2).
//!
//! At the border orbit `q_c` take its section point `(y1*, y2*)` and the line `y1 = y1*` of the
//! section through it. A point `x = Δy2` of the line maps to the `y2` coordinate of its next
//! crossing, less `y2*`: `Π(x)`. For `x > 0` the oscillation ends in complete chatter and
//! release, so every such point maps to the border orbit itself (`Π = 0`, the flat part). For
//! `x < 0` the chatter is incomplete, and `Π` is a sequence of lobes, one per number of impacts
//! before the next crossing, accumulating on 0: each lobe starts at a grazing impact, where `Π`
//! has a square-root singularity, and is continuous with the next.
//!
//! The approximation, fitted here to measured returns:
//! - lobe `j` (counted from the outermost measured one, `j = 0`) starts at `x_j = x_0·e^{M·j}`:
//!   the left ends accumulate on the border point `x = 0`, and successive widths have the ratio
//!   `e^M` (the issue's `M = lim log((x_{k+1} − x_k)/(x_k − x_{k−1}))`);
//! - the lobe offsets `y_j = Π(x_j)` accumulate on the flat value: `y_j − Π_flat = (y_0 −
//!   Π_flat)·e^{Q·j}`, so successive offset differences also have the ratio `e^Q`;
//! - the first lobe is `p(u) = Σ_{k≤3} c_k u^k + d·√u` in `u = (x − x_0)/w_0 ∈ [0, 1]`, split
//!   into its chord from `p(0)` to `p(1)` and a bump `b(u)` vanishing at both ends; lobe `j` is
//!   the chord from `y_j` to `y_{j+1}` plus `b(u)·e^{H·j}` (the bump height has its own rate
//!   `H`; measured, it equals `Q` to 3 digits, so the lobes scale alike in height);
//! - off `q_c`, `Π(x, q) ≈ Π̃(x + σΔq) + ρΔq`, with `σ` the shift of the lobe ends and `ρ` that
//!   of the flat part (the border orbit's own section point moving with q).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use super::border::find_border;
use super::family::first_return;
use super::fit::least_squares;
use super::poincare::{AnalysisError, ReturnOptions, SectionPoint, section_returns, with_section};
use crate::model::{ReliefValve, State, ValveParams};
use crate::sim::{SimOptions, Simulator};

/// One return of the section map from `(lift, velocity)` on the section.
pub fn section_map(
    params: &ValveParams,
    options: &SimOptions,
    section: f64,
    lift: f64,
    velocity: f64,
) -> Result<SectionPoint, AnalysisError> {
    let valve = ReliefValve::new(*params)?;
    let start = State::<3>::new(lift, velocity, section);
    let mut sim = Simulator::new(valve, 0.0, start, with_section(options, section))?;
    let returns = ReturnOptions {
        transient: 0,
        samples: 1,
        max_return_time: 50.0,
    };
    Ok(section_returns(&mut sim, &returns)?[0])
}

/// What to measure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapOptions {
    pub section: f64,
    /// Bracket and tolerance of the border orbit.
    pub q_lo: f64,
    pub q_hi: f64,
    pub border_tol: f64,
    /// The scan of `x < 0`: from `-x_far` to `-x_near`, log-spaced, `scan` points.
    pub x_far: f64,
    pub x_near: f64,
    pub scan: usize,
    /// The flat part is scanned on `[0, x_flat]` with `scan / 10` points.
    pub x_flat: f64,
    /// Points of the first lobe used for the fit of `p`.
    pub shape_points: usize,
    /// The step in q for `σ` and `ρ` (central differences).
    pub dq: f64,
}

impl Default for MapOptions {
    fn default() -> Self {
        Self {
            section: super::poincare::THESIS_SECTION,
            q_lo: 0.014,
            q_hi: 0.0205,
            border_tol: 1e-13,
            x_far: 6e-4,
            x_near: 1e-7,
            scan: 1500,
            x_flat: 5e-4,
            shape_points: 80,
            dq: 1e-6,
        }
    }
}

/// A measured value of `Π`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapSample {
    pub x: f64,
    pub image: f64,
    pub impacts: u64,
    pub complete_chatter: bool,
}

/// A measured lobe: the points with `impacts` impacts before the next crossing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Lobe {
    pub impacts: u64,
    pub left: f64,
    pub right: f64,
    /// `Π` just inside the left end.
    pub offset: f64,
}

/// The fitted approximate map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ApproxMap {
    pub q_c: f64,
    /// The border orbit's section point.
    pub lift: f64,
    pub velocity: f64,
    /// Left end and width of the first lobe (as measured; the model's width is `x0·(e^M − 1)`).
    pub x0: f64,
    pub w0: f64,
    /// `M`, the log of the ratio of successive lobe widths.
    pub m: f64,
    /// `Q`, the log of the ratio of successive offset differences.
    pub q_rate: f64,
    /// `H`, the log of the ratio of successive bump heights.
    pub h_rate: f64,
    /// Where the lobes accumulate (the border point, 0) and the limit of the offsets (the flat
    /// value), used by the model.
    pub x_inf: f64,
    pub y0: f64,
    pub y_inf: f64,
    /// The same limits from the geometric series of the first lobe's width and offset difference
    /// with the fitted rates: a check of the model (they should be near 0 and `flat`).
    pub x_inf_series: f64,
    pub y_inf_series: f64,
    /// `p(u) = c0 + c1 u + c2 u² + c3 u³ + d √u`.
    pub c: [f64; 4],
    pub d: f64,
    /// The image of the flat part (complete chatter) at `q_c`.
    pub flat: f64,
    pub sigma: f64,
    pub rho: f64,
}

impl ApproxMap {
    /// The first lobe's shape, `u ∈ [0, 1]`.
    pub fn shape(&self, u: f64) -> f64 {
        let c = &self.c;
        c[0] + u * (c[1] + u * (c[2] + u * c[3])) + self.d * u.max(0.0).sqrt()
    }

    /// The bump of the first lobe: `p` less its chord.
    pub fn bump(&self, u: f64) -> f64 {
        let (p0, p1) = (self.shape(0.0), self.shape(1.0));
        self.shape(u) - (p0 + (p1 - p0) * u)
    }

    /// The offset `y_j` of lobe `j` (any real `j`).
    pub fn offset(&self, j: f64) -> f64 {
        self.y_inf + (self.y0 - self.y_inf) * (self.q_rate * j).exp()
    }

    /// `Π̃(x)` at `q_c`.
    pub fn eval(&self, x: f64) -> f64 {
        if x >= self.x_inf {
            return self.flat;
        }
        // e^{M j} = (x_∞ − x_j)/(x_∞ − x_0): the lobe index containing x.
        let t = (self.x_inf - x) / (self.x_inf - self.x0);
        let j = (t.ln() / self.m).floor();
        let scale = (self.m * j).exp();
        let xj = self.x_inf - (self.x_inf - self.x0) * scale;
        let width = (self.x_inf - self.x0) * scale * (1.0 - self.m.exp());
        let u = ((x - xj) / width).clamp(0.0, 1.0);
        let (a, b) = (self.offset(j), self.offset(j + 1.0));
        a + (b - a) * u + self.bump(u) * (self.h_rate * j).exp()
    }

    /// `Π(x, q_c + Δq) ≈ Π̃(x + σΔq) + ρΔq`.
    pub fn eval_at(&self, x: f64, dq: f64) -> f64 {
        self.eval(x + self.sigma * dq) + self.rho * dq
    }
}

/// How well the approximation reproduces the lobes it was fitted to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitErrors {
    /// Height (max − min of `Π`) of the first lobe.
    pub first_lobe_height: f64,
    /// Largest and RMS error of `p` on the first lobe's fit points, over its height.
    pub first_lobe_max: f64,
    pub first_lobe_rms: f64,
    /// Largest and RMS error of `Π̃` on each fitted lobe's scan points, over that lobe's height.
    /// The largest errors sit at the square-root ends, where a lobe end misplaced by a fraction
    /// `ε` of its width costs about `|d|·√ε` of height.
    pub per_lobe_max: Vec<f64>,
    pub per_lobe_rms: Vec<f64>,
    /// Per lobe `log(w_{j+1}/w_j)` and `log((y_{j+2} − y_{j+1})/(y_{j+1} − y_j))`.
    pub m_sequence: Vec<f64>,
    pub q_sequence: Vec<f64>,
    /// Per lobe `log(B_{j+1}/B_j)` of the bump heights.
    pub h_sequence: Vec<f64>,
    /// `σ` per lobe end (its spread says how rigid the shift is).
    pub sigma_per_lobe: Vec<f64>,
}

/// Everything measured and fitted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapAnalysis {
    pub map: ApproxMap,
    pub errors: FitErrors,
    pub lobes: Vec<Lobe>,
    #[serde(skip)]
    pub samples: Vec<MapSample>,
    #[serde(skip)]
    pub shape_samples: Vec<(f64, f64)>,
}

struct Line<'a> {
    params: ValveParams,
    options: &'a SimOptions,
    section: f64,
    lift: f64,
    velocity: f64,
}

impl Line<'_> {
    fn at(&self, x: f64) -> Result<MapSample, AnalysisError> {
        let r = section_map(
            &self.params,
            self.options,
            self.section,
            self.lift,
            self.velocity + x,
        )?;
        Ok(MapSample {
            x,
            image: r.velocity - self.velocity,
            impacts: r.impacts,
            complete_chatter: r.complete_chatter,
        })
    }

    /// The boundary between `a` (fewer impacts) and `b`, bisected to adjacent doubles; returns
    /// the sample just inside `b`'s lobe.
    fn boundary(&self, mut a: MapSample, mut b: MapSample) -> Result<MapSample, AnalysisError> {
        for _ in 0..200 {
            let m = 0.5 * (a.x + b.x);
            if m <= a.x || m >= b.x {
                break;
            }
            let s = self.at(m)?;
            if s.impacts == a.impacts && !s.complete_chatter {
                a = s;
            } else {
                b = s;
            }
        }
        Ok(b)
    }

    /// The lobes in a scan from left to right: each complete one, with its left end refined.
    fn lobes(&self, scan: &[MapSample]) -> Result<Vec<Lobe>, AnalysisError> {
        let mut ends: Vec<MapSample> = Vec::new();
        for w in scan.windows(2) {
            let (a, b) = (w[0], w[1]);
            if a.complete_chatter || b.complete_chatter || b.impacts == a.impacts {
                if b.complete_chatter {
                    break;
                }
                continue;
            }
            if b.impacts != a.impacts + 1 {
                break; // a lobe narrower than the scan was skipped: the scan is too coarse here
            }
            ends.push(self.boundary(a, b)?);
        }
        Ok(ends
            .windows(2)
            .map(|e| Lobe {
                impacts: e[0].impacts,
                left: e[0].x,
                right: e[1].x,
                offset: e[0].image,
            })
            .collect())
    }
}

fn log_ratios(v: &[f64]) -> Vec<f64> {
    v.windows(2).map(|w| (w[1] / w[0]).ln()).collect()
}

/// The slope of the least-squares line through `(i, v_i)`.
fn slope(v: &[f64]) -> f64 {
    let n = v.len() as f64;
    let mx = (n - 1.0) / 2.0;
    let my = v.iter().sum::<f64>() / n;
    let sxy: f64 = v
        .iter()
        .enumerate()
        .map(|(i, y)| (i as f64 - mx) * (y - my))
        .sum();
    let sxx: f64 = (0..v.len()).map(|i| (i as f64 - mx).powi(2)).sum();
    sxy / sxx
}

/// Measures `Π` at the border and fits the approximate map.
pub fn analyse_map(
    base: &ValveParams,
    options: &SimOptions,
    opts: &MapOptions,
) -> Result<MapAnalysis, AnalysisError> {
    if !(opts.x_far > opts.x_near && opts.x_near > 0.0 && opts.scan >= 20) {
        return Err(AnalysisError::Invalid(
            "the scan needs x_far > x_near > 0 and at least 20 points".into(),
        ));
    }
    let border = find_border(
        base,
        options,
        opts.section,
        opts.q_lo,
        opts.q_hi,
        opts.border_tol,
    )?;
    let (q_c, lift, velocity) = (
        border.q_lo,
        border.lo.section_lift,
        border.lo.section_velocity,
    );
    let line_at = |q: f64, lift: f64| Line {
        params: ValveParams { q, ..*base },
        options,
        section: opts.section,
        lift,
        velocity,
    };
    let line = line_at(q_c, lift);
    let n = opts.scan;
    let ratio = opts.x_near / opts.x_far;
    let xs: Vec<f64> = (0..n)
        .map(|i| -opts.x_far * ratio.powf(i as f64 / (n - 1) as f64))
        .collect();
    use rayon::prelude::*;
    let scan: Vec<MapSample> = xs
        .par_iter()
        .map(|&x| line.at(x))
        .collect::<Result<_, _>>()?;
    let lobes = line.lobes(&scan)?;
    if lobes.len() < 4 {
        return Err(AnalysisError::Invalid(format!(
            "only {} complete lobes in the scan: widen it or add points",
            lobes.len()
        )));
    }
    let nf = (n / 10).max(2);
    let flat_samples: Vec<MapSample> = (0..nf)
        .into_par_iter()
        .map(|i| line.at(opts.x_flat * (i + 1) as f64 / nf as f64))
        .collect::<Result<_, _>>()?;

    // Geometric rates of the widths, the offset differences and the bump heights, over the lobes
    // whose offset differences stand well above the integration noise.
    let noise = 1e4 * (options.tolerances.rtol * velocity.abs() + options.tolerances.atol);
    let widths: Vec<f64> = lobes.iter().map(|l| l.right - l.left).collect();
    let offsets: Vec<f64> = lobes.iter().map(|l| l.offset).collect();
    let diffs: Vec<f64> = offsets.windows(2).map(|w| w[1] - w[0]).collect();
    let fitted = diffs.iter().take_while(|d| d.abs() > noise).count().max(3);
    let lobes: Vec<Lobe> = lobes.into_iter().take(fitted).collect();
    let bumps: Vec<f64> = lobes
        .iter()
        .zip(&offsets[1..])
        .map(|(l, &next)| {
            let w = l.right - l.left;
            scan.iter()
                .filter(|s| s.x >= l.left && s.x < l.right)
                .map(|s| (s.image - (l.offset + (next - l.offset) * (s.x - l.left) / w)).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let m_sequence = log_ratios(&widths[..fitted]);
    let q_sequence = log_ratios(&diffs[..fitted]);
    let h_sequence = log_ratios(&bumps);
    let flat = flat_samples.iter().map(|s| s.image).sum::<f64>() / nf as f64;
    let m = slope(&lobes.iter().map(|l| (-l.left).ln()).collect::<Vec<_>>());
    let q_rate = slope(
        &lobes
            .iter()
            .map(|l| (l.offset - flat).abs().ln())
            .collect::<Vec<_>>(),
    );
    let h_rate = slope(&bumps.iter().map(|b| b.ln()).collect::<Vec<_>>());
    let first = lobes[0];
    let w0 = first.right - first.left;
    let x_inf_series = first.left + w0 / (1.0 - m.exp());
    let y0 = first.offset;
    let y_inf_series = y0 + diffs[0] / (1.0 - q_rate.exp());

    // The first lobe's shape: points crowded towards the square-root end.
    let k = opts.shape_points.max(8);
    let shape_samples: Vec<(f64, f64)> = (0..k)
        .into_par_iter()
        .map(|i| {
            let u = ((i as f64 + 0.5) / k as f64).powi(2);
            line.at(first.left + u * w0).map(|s| (u, s.image))
        })
        .collect::<Result<_, _>>()?;
    let a = DMatrix::from_fn(k, 5, |i, j| {
        let u = shape_samples[i].0;
        if j < 4 { u.powi(j as i32) } else { u.sqrt() }
    });
    let b = DVector::from_iterator(k, shape_samples.iter().map(|s| s.1));
    let sol = least_squares(&a, &b)
        .ok_or_else(|| AnalysisError::Invalid("the lobe fit is singular".into()))?;

    // Shift rates from the lobe ends and the flat part at q_c ± dq.
    let mut sigma_per_lobe = Vec::new();
    let mut rho_parts = Vec::new();
    let mut shifted = Vec::new();
    for sign in [1.0, -1.0] {
        let dq = sign * opts.dq;
        // Off q_c the line moves with the orbit from release: every complete-chatter start maps
        // to that orbit's section point, so the attractor lies near its lift, not near y1*.
        let orbit = first_return(
            &ValveParams {
                q: q_c + dq,
                ..*base
            },
            options,
            opts.section,
            100.0,
        )?;
        let l = line_at(q_c + dq, orbit.section_lift);
        let s: Vec<MapSample> = xs.par_iter().map(|&x| l.at(x)).collect::<Result<_, _>>()?;
        shifted.push(l.lobes(&s)?);
        rho_parts.push((l.at(opts.x_flat)?.image - line.at(opts.x_flat)?.image) / dq);
    }
    for lobe in &lobes {
        let find = |set: &Vec<Lobe>| {
            set.iter()
                .find(|l| l.impacts == lobe.impacts)
                .map(|l| l.left)
        };
        if let (Some(up), Some(down)) = (find(&shifted[0]), find(&shifted[1])) {
            // x_j(q) ≈ x_j(q_c) − σΔq
            sigma_per_lobe.push(-(up - down) / (2.0 * opts.dq));
        }
    }
    let sigma = sigma_per_lobe.iter().sum::<f64>() / sigma_per_lobe.len().max(1) as f64;
    let rho = rho_parts.iter().sum::<f64>() / 2.0;

    let map = ApproxMap {
        q_c,
        lift,
        velocity,
        x0: first.left,
        w0,
        m,
        q_rate,
        h_rate,
        x_inf: 0.0,
        y0,
        y_inf: flat,
        x_inf_series,
        y_inf_series,
        c: [sol[0], sol[1], sol[2], sol[3]],
        d: sol[4],
        flat,
        sigma,
        rho,
    };
    let height = |lo: f64, hi: f64| {
        let v: Vec<f64> = scan
            .iter()
            .filter(|s| s.x >= lo && s.x < hi)
            .map(|s| s.image)
            .collect();
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let h0 = {
        let v: Vec<f64> = shape_samples.iter().map(|s| s.1).collect();
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let resid: Vec<f64> = shape_samples
        .iter()
        .map(|&(u, y)| map.shape(u) - y)
        .collect();
    let per_lobe: Vec<(f64, f64)> = lobes
        .iter()
        .map(|l| {
            let h = height(l.left, l.right);
            let e: Vec<f64> = scan
                .iter()
                .filter(|s| s.x >= l.left && s.x < l.right)
                .map(|s| (map.eval(s.x) - s.image).abs() / h)
                .collect();
            let rms = (e.iter().map(|v| v * v).sum::<f64>() / e.len().max(1) as f64).sqrt();
            (e.iter().cloned().fold(0.0, f64::max), rms)
        })
        .collect();
    let errors = FitErrors {
        first_lobe_height: h0,
        first_lobe_max: resid.iter().map(|r| r.abs()).fold(0.0, f64::max) / h0,
        first_lobe_rms: (resid.iter().map(|r| r * r).sum::<f64>() / k as f64).sqrt() / h0,
        per_lobe_max: per_lobe.iter().map(|e| e.0).collect(),
        per_lobe_rms: per_lobe.iter().map(|e| e.1).collect(),
        m_sequence,
        q_sequence,
        h_sequence,
        sigma_per_lobe,
    };
    let mut samples = scan;
    samples.extend(flat_samples);
    Ok(MapAnalysis {
        map,
        errors,
        lobes,
        samples,
        shape_samples,
    })
}

/// Iterates `x ↦ Π̃(x + σΔq) + ρΔq` from `x_start`: `transient` steps dropped, `keep` kept.
pub fn iterate(map: &ApproxMap, dq: f64, x_start: f64, transient: usize, keep: usize) -> Vec<f64> {
    let mut x = x_start;
    for _ in 0..transient {
        x = map.eval_at(x, dq);
    }
    (0..keep)
        .map(|_| {
            x = map.eval_at(x, dq);
            x
        })
        .collect()
}
