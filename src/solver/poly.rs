//! Root isolation of a polynomial on an interval, so that an event locator misses no sign
//! change however many the interval holds.
//!
//! The polynomial is mapped onto `[0, 1]` and written in the Bernstein basis. By Descartes'
//! rule for that basis, the number of roots in `(0, 1)` is at most the number of sign changes
//! of the Bernstein coefficients, and has its parity: no change means no root, one change means
//! exactly one simple crossing. Otherwise the interval is halved (de Casteljau at ½, exact in
//! binary floating point up to rounding of the averages) and the left half searched first, so
//! the roots come out in time order. Before halving, the part left of where the convex hull of
//! the Bernstein control points first meets zero is cut off (Bézier clipping, Sederberg &
//! Nishita 1990): the polynomial lies in that hull, so it has no root there. A root far inside
//! a long step (a short flight) is then isolated in two or three cuts instead of many halvings.

use super::series::MAX_TERMS;

/// Halvings after which an interval still holding several sign changes is taken as a
/// tangency (a double root, width 2⁻⁵⁰ of the step): it counts as a crossing only if the
/// polynomial is not positive at its right end.
const MAX_DEPTH: u32 = 60;

/// A cut is kept only where the polynomial exceeds this fraction of its largest Bernstein
/// coefficient (far above the rounding of the coefficients, ~1e-15 of it).
const CLIP_MARGIN: f64 = 1e-8;

/// The first sub-interval `[lo, hi]` of `[a, b]` (a < b) in which `p(τ) = Σ c[k]·τ^k` falls from
/// positive to zero or below, holding that one crossing and no earlier one; `None` if `p` stays
/// positive on `(a, b]`. If `p(a) ≤ 0` already the answer is `[a, a]`. At most
/// [`MAX_TERMS`] coefficients are read; non-finite coefficients give `None`.
pub fn first_fall(c: &[f64], a: f64, b: f64) -> Option<(f64, f64)> {
    let mut found = None;
    falls(c, a, b, |lo, hi| {
        found = Some((lo, hi));
        false
    });
    found
}

/// Every fall of `p(τ) = Σ c[k]·τ^k` from positive to zero or below in `(a, b]`, in time order,
/// each as a sub-interval `[lo, hi]` holding that crossing alone (`[a, a]` first if `p` is not
/// positive just after `a`); rises are passed over. `visit` returns whether to go on.
pub fn falls(c: &[f64], a: f64, b: f64, mut visit: impl FnMut(f64, f64) -> bool) {
    let n = c.len().min(MAX_TERMS);
    if n == 0 || a.is_nan() || b.is_nan() || a >= b {
        return;
    }
    if c[0] != 0.0 {
        // Before the shift (O(n²)) and the scaling: on [a, b], |p(τ) − c0| ≤ Σ_{k≥1} |c_k|·R^k
        // with R = max(|a|, |b|), so p keeps the sign of c0 there if c0 dominates the bound
        // (most steps, far from the function's zero).
        let r = a.abs().max(b.abs());
        let (mut bound, mut rk) = (0.0, 1.0);
        for &ck in &c[1..n] {
            rk *= r;
            bound += ck.abs() * rk;
        }
        if c[0].is_finite() && bound.is_finite() && c[0].abs() > (1.0 + EXCLUSION_MARGIN) * bound {
            if c[0] < 0.0 {
                visit(a, a);
            }
            return;
        }
    }
    // d(x) = p(a + (b − a)·x): Taylor shift by a (repeated synthetic division), then scale.
    let mut d = [0.0; MAX_TERMS];
    let shifted = if a != 0.0 {
        d[..n].copy_from_slice(&c[..n]);
        for i in 0..n {
            for k in (i..n - 1).rev() {
                d[k] += a * d[k + 1];
            }
        }
        &d
    } else {
        c
    };
    let width = b - a;
    let mut scale = 1.0;
    let mut scaled = [0.0; MAX_TERMS];
    for (v, &s) in scaled.iter_mut().zip(&shifted[..n]) {
        *v = s * scale;
        scale *= width;
    }
    let d = scaled;
    // A root exactly at x = 0 (the lift right after an impact): divide it out; the quotient
    // has the sign of d on (0, 1].
    let Some(lead) = d[..n].iter().position(|&v| v != 0.0) else {
        return;
    };
    let d = &d[lead..n];
    // One pass for the cheap tests, which settle most steps without the O(n²) transform:
    // on [0, 1], |d(x) − d0| ≤ Σ_{k≥1} |d_k|, |d'(x) − d1| ≤ Σ_{k≥2} k·|d_k| and
    // |d''(x) − 2·d2| ≤ Σ_{k≥3} k·(k−1)·|d_k|; and d(1).
    let (mut tail, mut slope_tail, mut curvature_tail) = (0.0, 0.0, 0.0);
    let mut end = d[0];
    for (&v, &(k, k2)) in d[1..].iter().zip(&DERIVATIVE_FACTORS[1..]) {
        let m = v.abs();
        tail += m;
        slope_tail += k * m;
        curvature_tail += k2 * m;
        end += v;
    }
    // Less the low terms the bounds leave out (within rounding of the larger sums, which the
    // margins below cover where it matters: when a tail is close to the term it is tested
    // against).
    let at = |i: usize| d.get(i).map_or(0.0, |v| v.abs());
    let slope_tail = slope_tail - at(1);
    let curvature_tail = curvature_tail - 2.0 * at(2);
    if !(d[0].abs() + tail + slope_tail).is_finite() {
        return;
    }
    let mut to_time =
        |lo: f64, hi: f64| visit(a + width * lo, if hi == 1.0 { b } else { a + width * hi });
    if d[0] < 0.0 && !to_time(0.0, 0.0) {
        return;
    }
    // d keeps the sign of d0 throughout (a margin covers the rounding of the sums): no fall
    // after the start.
    if d[0].abs() > (1.0 + EXCLUSION_MARGIN) * tail {
        return;
    }
    // d is monotone: one crossing at most, a fall exactly when it goes from positive to not.
    if d.len() > 1 && d[1].abs() > (1.0 + EXCLUSION_MARGIN) * slope_tail {
        if d[0] > 0.0 && end <= 0.0 {
            to_time(0.0, 1.0);
        }
        return;
    }
    // d is concave and starts positive (a flight decelerating towards the seat): where it is
    // positive is one interval from 0, so one fall at most, exactly when d(1) is not positive.
    if d[0] > 0.0 && d.len() > 2 && -2.0 * d[2] > (1.0 + EXCLUSION_MARGIN) * curvature_tail {
        if end <= 0.0 {
            to_time(0.0, 1.0);
        }
        return;
    }
    let bern = bernstein(d);
    walk(&bern[..d.len()], 0.0, 1.0, 0, &mut to_time);
}

/// The relative margin by which a cheap bound must hold: far above the rounding of a sum of
/// [`MAX_TERMS`] terms.
const EXCLUSION_MARGIN: f64 = 1e-12;

/// `(k, k·(k − 1))` for `k < MAX_TERMS`, the factors of `|d_k|` in the bounds on the first two
/// derivatives (exact integers, so the sums are those of the products written out).
const DERIVATIVE_FACTORS: [(f64, f64); MAX_TERMS] = {
    let mut f = [(0.0, 0.0); MAX_TERMS];
    let mut k = 0;
    while k < MAX_TERMS {
        let x = k as f64;
        f[k] = (x, x * (x - 1.0));
        k += 1;
    }
    f
};

/// `1 / C(n, k)` for `n, k < MAX_TERMS`, so the Bernstein transform multiplies instead of
/// divides. (Pascal's triangle: every entry is an exact integer far below 2⁵³.)
const INVERSE_BINOMIALS: [[f64; MAX_TERMS]; MAX_TERMS] = {
    let mut c = [[0.0; MAX_TERMS]; MAX_TERMS];
    let mut n = 0;
    while n < MAX_TERMS {
        c[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            c[n][k] = c[n - 1][k - 1] + if k < n { c[n - 1][k] } else { 0.0 };
            k += 1;
        }
        n += 1;
    }
    let mut inv = [[0.0; MAX_TERMS]; MAX_TERMS];
    let mut n = 0;
    while n < MAX_TERMS {
        let mut k = 0;
        while k <= n {
            inv[n][k] = 1.0 / c[n][k];
            k += 1;
        }
        n += 1;
    }
    inv
};

/// Bernstein coefficients on `[0, 1]` of `Σ d[k]·x^k`: `b_i = Σ_{k≤i} C(i,k)·d[k]/C(n,k)`, the
/// binomial transform of `d[k]/C(n,k)` (done as `n` passes of neighbour sums, no division).
fn bernstein(d: &[f64]) -> [f64; MAX_TERMS] {
    let n = (d.len().max(1) - 1).min(MAX_TERMS - 1);
    let mut b = [0.0; MAX_TERMS];
    for ((bk, dk), inv) in b.iter_mut().zip(d).zip(&INVERSE_BINOMIALS[n]) {
        *bk = dk * inv;
    }
    for j in 0..n {
        // b[i] += b[i − 1] for i = n down to j + 1, as one pass over the pairs.
        let part = &mut b[j..=n];
        for i in (1..part.len()).rev() {
            part[i] += part[i - 1];
        }
    }
    b
}

/// Sign changes of the non-zero entries.
fn variations(b: &[f64]) -> u32 {
    let mut count = 0;
    let mut last = 0.0f64;
    for &v in b {
        if v != 0.0 {
            if last != 0.0 && (v > 0.0) != (last > 0.0) {
                count += 1;
            }
            last = v;
        }
    }
    count
}

/// Visits the falls in `(lo, hi]` of the polynomial with Bernstein coefficients `b` on that
/// interval, in order; returns whether to go on.
fn walk(b: &[f64], lo: f64, hi: f64, depth: u32, visit: &mut dyn FnMut(f64, f64) -> bool) -> bool {
    let n = b.len() - 1;
    let Some(&start) = b.iter().find(|v| **v != 0.0) else {
        // Identically zero: no fall.
        return true;
    };
    let end = b[n];
    // Over the whole interval the polynomial goes from positive to not positive.
    let net_fall = start > 0.0 && end <= 0.0;
    let v = variations(b);
    // No sign change, or one: at most one crossing, a fall exactly when the ends say so.
    if v <= 1 || depth >= MAX_DEPTH {
        return if net_fall { visit(lo, hi) } else { true };
    }
    let sign = start.signum();
    let clip = hull_zero(b, sign);
    if clip > 0.0 && clip < 1.0 {
        let cut = lo + (hi - lo) * clip;
        let (_, right) = split_at(b, clip);
        // Near a root the hull is nearly the polynomial and rounding could cut past the root:
        // keep a cut only where the polynomial is still clearly away from zero, else halve.
        let size = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if lo < cut && cut < hi && sign * right[0] > CLIP_MARGIN * size {
            return walk(&right[..=n], cut, hi, depth + 1, visit);
        }
    }
    let mid = 0.5 * (lo + hi);
    if !(lo < mid && mid < hi) {
        return if net_fall { visit(lo, hi) } else { true };
    }
    let (left, right) = split_at(b, 0.5);
    walk(&left[..=n], lo, mid, depth + 1, visit) && walk(&right[..=n], mid, hi, depth + 1, visit)
}

/// Where the convex hull of the control points `(i/n, sign·b_i)` first meets zero, given
/// `sign·b_0 > 0`: the leftmost zero over the segments from a positive point to a later
/// non-positive one (slightly shrunk, so rounding cannot cut a root off); 1 if there is none.
fn hull_zero(b: &[f64], sign: f64) -> f64 {
    let n = b.len() - 1;
    let mut first = 1.0f64;
    for i in 1..=n {
        let bi = sign * b[i];
        if bi > 0.0 {
            continue;
        }
        let xi = i as f64 / n as f64;
        if xi >= first {
            break;
        }
        for (j, &bj) in b.iter().enumerate().take(i) {
            let bj = sign * bj;
            if bj > 0.0 {
                let xj = j as f64 / n as f64;
                first = first.min(xj + (xi - xj) * (bj / (bj - bi)));
            }
        }
    }
    first * (1.0 - 64.0 * f64::EPSILON)
}

/// De Casteljau at `x` in (0, 1): the Bernstein coefficients of `[0, x]` and `[x, 1]`.
fn split_at(b: &[f64], x: f64) -> ([f64; MAX_TERMS], [f64; MAX_TERMS]) {
    let n = b.len() - 1;
    let mut work = [0.0; MAX_TERMS];
    work[..=n].copy_from_slice(b);
    let mut left = [0.0; MAX_TERMS];
    let mut right = [0.0; MAX_TERMS];
    left[0] = work[0];
    right[n] = work[n];
    let y = 1.0 - x;
    for r in 1..=n {
        for i in 0..=n - r {
            work[i] = y * work[i] + x * work[i + 1];
        }
        left[r] = work[0];
        right[n - r] = work[n - r];
    }
    (left, right)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::series::horner;

    /// Coefficients of `s·Π (τ − r_j)`.
    fn from_roots(s: f64, roots: &[f64]) -> Vec<f64> {
        let mut c = vec![s];
        for &r in roots {
            let mut next = vec![0.0; c.len() + 1];
            for (k, &ck) in c.iter().enumerate() {
                next[k + 1] += ck;
                next[k] -= r * ck;
            }
            c = next;
        }
        c
    }

    #[test]
    fn bernstein_coefficients_reproduce_the_polynomial() {
        let d = [0.3, -1.0, 2.5, 0.7, -0.2];
        let b = bernstein(&d);
        // At x the Bernstein form Σ b_i C(n,i) x^i (1−x)^(n−i) equals the power form.
        for &x in &[0.0f64, 0.25, 0.6, 1.0] {
            let n = 4;
            let mut binom = 1.0;
            let mut v = 0.0;
            for (i, bi) in b.iter().enumerate().take(n + 1) {
                v += bi * binom * x.powi(i as i32) * (1.0 - x).powi((n - i) as i32);
                binom *= (n - i) as f64 / (i + 1) as f64;
            }
            assert!((v - horner(&d, x)).abs() < 1e-14, "x = {x}");
        }
    }

    #[test]
    fn finds_the_first_of_several_close_roots() {
        // Positive at 0, falls at 0.3, rises at 0.31, falls at 0.8: the sign at both ends of
        // [0, 1] is negative, so a test of the endpoints alone would see one root.
        let c = from_roots(-1.0, &[0.3, 0.31, 0.8]);
        assert!(horner(&c, 0.0) > 0.0 && horner(&c, 1.0) < 0.0);
        let (lo, hi) = first_fall(&c, 0.0, 1.0).unwrap();
        assert!(lo <= 0.3 && (0.3..0.31).contains(&hi), "[{lo}, {hi}]");
        // From just after the rise, the next fall is at 0.8.
        let (lo, hi) = first_fall(&c, 0.305 + 0.01, 1.0).unwrap();
        assert!(lo <= 0.8 && 0.8 <= hi, "[{lo}, {hi}]");
    }

    #[test]
    fn two_roots_inside_an_interval_positive_at_both_ends() {
        // Dips below zero between 0.4 and 0.45 and comes back: positive at both ends.
        let c = from_roots(1.0, &[0.4, 0.45]);
        let (lo, hi) = first_fall(&c, 0.0, 1.0).unwrap();
        assert!(lo <= 0.4 && (0.4..0.45).contains(&hi), "[{lo}, {hi}]");
        // A polynomial positive throughout has no fall.
        assert_eq!(first_fall(&[1.0, 0.0, 1.0], -2.0, 3.0), None);
    }

    #[test]
    fn a_root_at_the_start_is_divided_out() {
        // τ·(0.5 − τ): zero at 0, positive just after, falls at 0.5.
        let c = [0.0, 0.5, -1.0];
        let (lo, hi) = first_fall(&c, 0.0, 2.0).unwrap();
        assert!(lo <= 0.5 && 0.5 <= hi, "[{lo}, {hi}]");
        // −τ: not positive after 0: immediate.
        assert_eq!(first_fall(&[0.0, -1.0], 0.0, 1.0), Some((0.0, 0.0)));
        // A shifted interval.
        let (lo, hi) = first_fall(&c, 0.25, 0.75).unwrap();
        assert!(lo <= 0.5 && 0.5 <= hi && lo >= 0.25 && hi <= 0.75);
    }

    #[test]
    fn all_falls_come_in_order_and_rises_are_passed_over() {
        // Falls at 0.1, 0.5 and 0.9, rises at 0.3 and 0.7 (positive at 0).
        let c = from_roots(-1.0, &[0.1, 0.3, 0.5, 0.7, 0.9]);
        let mut seen = Vec::new();
        falls(&c, 0.0, 1.0, |lo, hi| {
            seen.push((lo, hi));
            true
        });
        assert_eq!(seen.len(), 3, "{seen:?}");
        for ((lo, hi), root) in seen.iter().zip([0.1, 0.5, 0.9]) {
            assert!(
                *lo <= root && root <= *hi,
                "[{lo}, {hi}] should hold {root}"
            );
            for other in [0.1, 0.3, 0.5, 0.7, 0.9] {
                assert!(
                    other == root || !(*lo <= other && other <= *hi),
                    "[{lo}, {hi}]"
                );
            }
        }
        // Stopping after the first.
        let mut count = 0;
        falls(&c, 0.0, 1.0, |_, _| {
            count += 1;
            false
        });
        assert_eq!(count, 1);
    }

    #[test]
    fn the_cheap_tests_agree_with_the_subdivision() {
        // Negative throughout (|d0| dominates): only the start is reported.
        let mut seen = Vec::new();
        falls(&[-1.0, 0.3, -0.2, 0.4], 0.0, 1.0, |lo, hi| {
            seen.push((lo, hi));
            true
        });
        assert_eq!(seen, vec![(0.0, 0.0)]);
        // Monotone (|d1| dominates the slope's other terms) with one fall: the whole interval,
        // which holds the root; the same polynomial rising has none.
        let c = [0.5, -1.0, 0.1, -0.05];
        let (lo, hi) = first_fall(&c, 0.0, 1.0).unwrap();
        assert_eq!((lo, hi), (0.0, 1.0));
        assert!(horner(&c, lo) > 0.0 && horner(&c, hi) <= 0.0);
        assert_eq!(first_fall(&[0.5, 1.0, 0.1, -0.05], 0.0, 1.0), None);
        // Concave from a positive start, rising then falling: one fall, the whole interval;
        // concave and positive at both ends: none.
        let c = [0.1, 1.0, -2.0, 0.05];
        assert_eq!(first_fall(&c, 0.0, 1.0), Some((0.0, 1.0)));
        assert!(horner(&c, 1.0) <= 0.0);
        assert_eq!(first_fall(&[0.5, 1.0, -1.2, 0.01], 0.0, 1.0), None);
        // On a piece away from 0, a dominant constant term settles it before the shift:
        // negative throughout gives the piece's start alone, positive nothing.
        let mut seen = Vec::new();
        falls(&[-1.0, 0.3, -0.2], 0.5, 1.0, |lo, hi| {
            seen.push((lo, hi));
            true
        });
        assert_eq!(seen, vec![(0.5, 0.5)]);
        assert_eq!(first_fall(&[1.0, 0.3, -0.2], 0.5, 1.0), None);
        // Not dominant on the piece (1 − 2τ falls at 0.5): the shift and the tests find it.
        assert_eq!(first_fall(&[1.0, -2.0], 0.25, 1.0), Some((0.25, 1.0)));
        // Not monotone (a dip and a rise): the subdivision finds the one fall at 0.3.
        let c = from_roots(1.0, &[0.3, 0.7]);
        let (lo, hi) = first_fall(&c, 0.0, 1.0).unwrap();
        assert!(lo <= 0.3 && (0.3..0.7).contains(&hi), "[{lo}, {hi}]");
    }

    /// Random polynomials: every fall on a fine grid is reported in a bracket of its own, and
    /// nothing else, whichever test (cheap bound or subdivision) settles the step.
    #[test]
    fn falls_agree_with_a_fine_grid_on_random_polynomials() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..400 {
            // Coefficients decaying like a Taylor step's, some cases with large low terms.
            let n = 3 + case % 10;
            let decay: f64 = [0.3, 0.6, 0.9, 1.5][case % 4];
            let c: Vec<f64> = (0..n)
                .map(|k| (2.0 * uniform() - 1.0) * decay.powi(k as i32))
                .collect();
            // The whole of [0, 1], and a piece of it (shifted: the bound before the shift).
            for (a, b) in [(0.0, 1.0), (0.3, 0.8)] {
                let grid = 20_000;
                let at = |i: usize| a + (b - a) * i as f64 / grid as f64;
                let mut expected = Vec::new();
                for i in 1..=grid {
                    if horner(&c, at(i - 1)) > 0.0 && horner(&c, at(i)) <= 0.0 {
                        expected.push(at(i));
                    }
                }
                let mut seen = Vec::new();
                falls(&c, a, b, |lo, hi| {
                    seen.push((lo, hi));
                    true
                });
                let seen: Vec<_> = seen.into_iter().filter(|&(lo, hi)| hi > lo).collect();
                assert_eq!(seen.len(), expected.len(), "case {case}: {c:?} {seen:?}");
                for ((lo, hi), x) in seen.iter().zip(&expected) {
                    let step = (b - a) / grid as f64;
                    assert!(
                        *lo <= *x && x - step <= *hi,
                        "case {case}: [{lo}, {hi}] vs {x}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_double_root_is_a_touch_not_a_fall() {
        // (τ − 0.5)²: touches zero at 0.5 without crossing.
        let c = from_roots(1.0, &[0.5, 0.5]);
        let found = first_fall(&c, 0.0, 1.0);
        if let Some((lo, hi)) = found {
            // If rounding makes it dip, the bracket is at the touch.
            assert!((lo - 0.5).abs() < 1e-6 && (hi - 0.5).abs() < 1e-6);
        }
        assert_eq!(first_fall(&[f64::NAN, 1.0], 0.0, 1.0), None);
    }
}
