//! The exact linear laminar line (D'Souza and Oldenburger 1964; Brown 1962): the reference the
//! pipe models are measured against (hydraulics.md §7). In the Laplace domain a line of
//! length L, wave speed a, radius r and kinematic viscosity ν has the propagation operator and
//! characteristic impedance
//!
//! ```text
//! Γ(s) = s·T / √(1 − B(s)),   Zc(s) = Zc₀ / √(1 − B(s)),   B = 2·J₁(κ)/(κ·J₀(κ)),
//! κ = i·r·√(s/ν),   T = L/a,   Zc₀ = ρa/Ap
//! ```
//!
//! (B → 0 for s → ∞, the lossless line; for s → 0, `Γ² → 8νT²s/r²`, Poiseuille). The Bessel
//! ratio `J₁/J₀` of complex argument is evaluated here by its continued fraction (Gauss), which
//! converges everywhere in the plane. A tank at x = 0 and a closed end at x = L have the modes
//! `cosh Γ(s) = 0`, i.e. `Γ(s) = iπ(k − ½)`, solved by the secant method from the lossless
//! root.
//!
//! **Time responses** ([`LaminarLine::closure_rise`]): the water hammer of an instant closure,
//! `Δp(s) = Zc(s)·tanh Γ(s)·q0/s`, is written as its travelling waves,
//! `Zc(s)·q0/s·(1 + 2·Σₙ (−1)ⁿ·e^{−2nΓ(s)})`; each wave, with its delay `2nT` taken out, has its
//! singularities on the negative real axis only (the zeros of J₀ and the branch point at 0),
//! so it is inverted by the fixed Talbot contour (Abate and Valkó 2004), which the modes near
//! the imaginary axis of `tanh Γ` would defeat if the whole were inverted at once.

use nalgebra::Complex;

use super::line::LineParams;

type C = Complex<f64>;

/// `J₁(z)/J₀(z)` by the continued fraction `1/(2/z − 1/(4/z − 1/(6/z − …)))` (modified Lentz).
pub fn j1_over_j0(z: C) -> C {
    let tiny = C::new(1e-150, 0.0);
    let mut f = tiny;
    let mut c = f;
    let mut d = C::new(0.0, 0.0);
    let limit = 1000 + 10 * z.norm() as usize;
    for n in 1..=limit {
        let a = if n == 1 { 1.0 } else { -1.0 };
        let b = C::new(2.0 * n as f64, 0.0) / z;
        d = b + d * a;
        if d.norm() == 0.0 {
            d = tiny;
        }
        c = b + C::new(a, 0.0) / c;
        if c.norm() == 0.0 {
            c = tiny;
        }
        d = C::new(1.0, 0.0) / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).norm() < 1e-16 {
            break;
        }
    }
    f
}

/// `J₀(z)` and `J₁(z)` by their power series (for |z| ≲ 10, where they do not cancel).
pub fn j0_j1_series(z: C) -> (C, C) {
    let q = -(z * z) / 4.0;
    let (mut t0, mut t1) = (C::new(1.0, 0.0), z / 2.0);
    let (mut j0, mut j1) = (t0, t1);
    for k in 1..200 {
        let k = k as f64;
        t0 = t0 * q / (k * k);
        t1 = t1 * q / (k * (k + 1.0));
        j0 += t0;
        j1 += t1;
        if t0.norm() < 1e-18 * j0.norm() && t1.norm() < 1e-18 * j1.norm() {
            break;
        }
    }
    (j0, j1)
}

/// A laminar line: the lossless line's parameters and the kinematic viscosity (m²/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaminarLine {
    pub line: LineParams,
    pub viscosity: f64,
}

/// One mode: `s = −decay + i·2π·frequency`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Hz.
    pub frequency: f64,
    /// 1/s (the amplitude falls as exp(−decay·t)).
    pub decay: f64,
}

impl LaminarLine {
    /// `B(s) = 2J₁(κ)/(κJ₀(κ))`.
    pub fn viscous_factor(&self, s: C) -> C {
        let r = self.line.diameter / 2.0;
        let kappa = C::new(0.0, r) * (s / self.viscosity).sqrt();
        j1_over_j0(kappa) * 2.0 / kappa
    }

    /// Γ(s) = sT/√(1 − B(s)).
    pub fn propagation(&self, s: C) -> C {
        s * self.line.delay() / (C::new(1.0, 0.0) - self.viscous_factor(s)).sqrt()
    }

    /// Zc(s) = Zc₀/√(1 − B(s)).
    pub fn impedance(&self, s: C) -> C {
        C::new(self.line.impedance(), 0.0) / (C::new(1.0, 0.0) - self.viscous_factor(s)).sqrt()
    }

    /// The first `count` modes of tank → line → closed end, `Γ(s) = iπ(k − ½)`.
    pub fn tank_closed_modes(&self, count: usize) -> Vec<Mode> {
        let t = self.line.delay();
        (1..=count)
            .map(|k| {
                let target = C::new(0.0, std::f64::consts::PI * (k as f64 - 0.5));
                let g = |s: C| self.propagation(s) - target;
                let mut s0 = target / t;
                let mut s1 = s0 * C::new(1.0, 1e-3) + C::new(-1e-3 / t, 0.0);
                let (mut g0, mut g1) = (g(s0), g(s1));
                for _ in 0..100 {
                    if g1.norm() < 1e-15 || g1 == g0 {
                        break;
                    }
                    let s2 = s1 - g1 * (s1 - s0) / (g1 - g0);
                    (s0, g0) = (s1, g1);
                    s1 = s2;
                    g1 = g(s1);
                }
                Mode {
                    frequency: s1.im / (2.0 * std::f64::consts::PI),
                    decay: -s1.re,
                }
            })
            .collect()
    }
}

/// Nodes of the fixed Talbot contour: with `r = 2M/(5t)` its error falls as `10^(−0.6·M)`; the
/// sum loses `e^{rt} = e^{0.4·M}` to cancellation, so 24 nodes leave about 1e-11 in double
/// precision.
const TALBOT_NODES: usize = 24;

/// `f(t)` from its Laplace transform `F` by the fixed Talbot method (Abate and Valkó 2004):
/// `s(θ) = rθ(cot θ + i)`, `f ≈ (r/M)·[½F(r)e^{rt} + Σₖ Re(e^{ts}F(s)(1 + iσ(θₖ)))]`,
/// `σ = θ + (θ·cot θ − 1)·cot θ`, `θₖ = kπ/M`. `F` must be analytic off the negative real axis.
pub fn talbot(f: impl Fn(C) -> C, t: f64) -> f64 {
    let m = TALBOT_NODES as f64;
    let r = 2.0 * m / (5.0 * t);
    let mut sum = 0.5 * (f(C::new(r, 0.0)) * (r * t).exp()).re;
    for k in 1..TALBOT_NODES {
        let theta = k as f64 * std::f64::consts::PI / m;
        let cot = 1.0 / theta.tan();
        let s = C::new(r * theta * cot, r * theta);
        let sigma = theta + (theta * cot - 1.0) * cot;
        sum += ((s * t).exp() * f(s) * C::new(1.0, sigma)).re;
    }
    r / m * sum
}

impl LaminarLine {
    /// The pressure rise at the closed end of tank → line → closed end at time `t` (s) after
    /// the flow `q0` (m³/s) leaving there stops at once, relative to the steady pressure before
    /// (the linear line: valid while the flow stays laminar). It starts at Joukowsky's `Zc₀·q0`
    /// and settles at the Poiseuille drop `8ρνL·q0/(Ap·r²)` that the stopped flow no longer
    /// loses.
    pub fn closure_rise(&self, q0: f64, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let delay = self.line.delay();
        let one = C::new(1.0, 0.0);
        let mut total = 0.0;
        let mut n = 0usize;
        while (2 * n) as f64 * delay < t {
            let shift = 2.0 * n as f64 * delay;
            let wave = |s: C| {
                let w = (one - self.viscous_factor(s)).sqrt();
                let zc = C::new(self.line.impedance(), 0.0) / w;
                // e^{−2n(Γ − sT)}: the wave's dispersion and loss, its delay taken out.
                let travel = (s * delay * (one / w - one) * (-2.0 * n as f64)).exp();
                zc * travel / s
            };
            let weight = match n {
                0 => 1.0,
                _ if n % 2 == 1 => -2.0,
                _ => 2.0,
            };
            total += weight * talbot(wave, t - shift);
            n += 1;
        }
        total * q0
    }
}
