//! Variation operators of NSGA-II, per variable kind (Deb & Agrawal 1995, *Simulated binary
//! crossover for continuous search space*, Complex Systems 9, 115–148; Deb & Goyal 1996,
//! *A combined genetic adaptive search (GeneAS)*, Comput. Sci. Inform. 26, 30–45), in the
//! bounded forms of Deb's NSGA-II C code and pymoo (`pymoo/operators/crossover/sbx.py`,
//! `pymoo/operators/mutation/pm.py`).
//!
//! * SBX (`limbkit.nsga2.sbx`), parents y1 ≤ y2 in [lo, hi], u ~ U[0, 1), η = η_c:
//!   β = 1 + 2(y1 − lo)/(y2 − y1), α = 2 − β^−(η+1),
//!   β_q = (uα)^{1/(η+1)} if u ≤ 1/α, else (1/(2 − uα))^{1/(η+1)}; c1 = ½[(y1 + y2) − β_q(y2 − y1)];
//!   the same with β = 1 + 2(hi − y2)/(y2 − y1) for c2 = ½[(y1 + y2) + β_q(y2 − y1)]; each
//!   variable crosses with probability ½ and the children swap with probability ½.
//! * Polynomial mutation (`limbkit.nsga2.pm`), δ1 = (y − lo)/(hi − lo), δ2 = (hi − y)/(hi − lo),
//!   u ~ U[0, 1), η = η_m: δ_q = [2u + (1 − 2u)(1 − δ1)^{η+1}]^{1/(η+1)} − 1 if u < ½, else
//!   1 − [2(1 − u) + 2(u − ½)(1 − δ2)^{η+1}]^{1/(η+1)}; y ← y + δ_q (hi − lo), clamped.
//! * Integer and stepped variables: SBX and polynomial mutation in the relaxed interval of
//!   [`crate::optimize::space`], then rounded to the nearest allowed value (pymoo's rounding
//!   repair), so neighbouring values stay neighbours.
//! * Level variables (labelled choices whose order need not mean anything): uniform exchange
//!   (the children swap the level with probability ½ when the pair crosses) and random reset
//!   (a mutated level becomes one of the other levels, uniformly).
//!
//! Every operator draws a fixed number of uniforms per variable, whether or not it acts, so the
//! stream of random numbers does not depend on the values.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::Rng;

use crate::optimize::space::{Kind, Variable};

/// Uniform on [0, 1) from the top 53 bits of one 64-bit draw.
#[inline]
pub(crate) fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform index in `0..n` (n ≥ 1).
#[inline]
pub(crate) fn index(rng: &mut ChaCha8Rng, n: usize) -> usize {
    ((uniform(rng) * n as f64) as usize).min(n - 1)
}

fn sbx_beta_q(u: f64, beta: f64, eta: f64) -> f64 {
    let alpha = 2.0 - beta.powf(-(eta + 1.0));
    if u <= 1.0 / alpha {
        (u * alpha).powf(1.0 / (eta + 1.0))
    } else {
        (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
    }
}

/// Crosses two parents' values of one variable into two children (`limbkit.nsga2.sbx`).
/// `cross` says whether the pair crosses at all; draws three uniforms.
pub(crate) fn crossover(
    rng: &mut ChaCha8Rng,
    var: &Variable,
    bounds: (f64, f64),
    eta: f64,
    cross: bool,
    p1: f64,
    p2: f64,
) -> (f64, f64) {
    let (u_var, u_beta, u_swap) = (uniform(rng), uniform(rng), uniform(rng));
    if !cross || u_var >= 0.5 {
        return (p1, p2);
    }
    if matches!(var.kind(), Kind::Levels { .. }) {
        return if u_swap < 0.5 { (p2, p1) } else { (p1, p2) };
    }
    let (lo, hi) = bounds;
    if (p1 - p2).abs() <= 1e-14 {
        return (p1, p2);
    }
    let (y1, y2) = if p1 < p2 { (p1, p2) } else { (p2, p1) };
    let dy = y2 - y1;
    let bq1 = sbx_beta_q(u_beta, 1.0 + 2.0 * (y1 - lo) / dy, eta);
    let c1 = (0.5 * ((y1 + y2) - bq1 * dy)).clamp(lo, hi);
    let bq2 = sbx_beta_q(u_beta, 1.0 + 2.0 * (hi - y2) / dy, eta);
    let c2 = (0.5 * ((y1 + y2) + bq2 * dy)).clamp(lo, hi);
    let (a, b) = if u_swap < 0.5 { (c2, c1) } else { (c1, c2) };
    (var.decode(a), var.decode(b))
}

/// Mutates one variable's value with probability `pm` (`limbkit.nsga2.pm`); draws two
/// uniforms.
pub(crate) fn mutate(
    rng: &mut ChaCha8Rng,
    var: &Variable,
    bounds: (f64, f64),
    eta: f64,
    pm: f64,
    y: f64,
) -> f64 {
    let (u_do, u) = (uniform(rng), uniform(rng));
    if u_do >= pm {
        return y;
    }
    if let Kind::Levels { labels } = var.kind() {
        let n = labels.len();
        if n < 2 {
            return y;
        }
        let k = ((u * (n - 1) as f64) as usize).min(n - 2);
        let current = y as usize;
        return if k >= current { k + 1 } else { k } as f64;
    }
    let (lo, hi) = bounds;
    let span = hi - lo;
    let (d1, d2) = ((y - lo) / span, (hi - y) / span);
    let p = 1.0 / (eta + 1.0);
    let dq = if u < 0.5 {
        let v = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
        v.powf(p) - 1.0
    } else {
        let v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
        1.0 - v.powf(p)
    };
    var.decode((y + dq * span).clamp(lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;

    #[test]
    fn sbx_children_are_centred_on_the_parents_and_stay_in_bounds() {
        // SBX preserves the parents' mean when neither child is clamped: c1 + c2 = y1 + y2
        // whenever β_q is the same on both sides (bounds far away: β → ∞ on both sides).
        let v = Variable::continuous("x", -1e6, 1e6).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut crossed = 0;
        for _ in 0..1000 {
            let (a, b) = crossover(&mut rng, &v, (-1e6, 1e6), 15.0, true, 0.2, 0.6);
            assert!((a + b - 0.8).abs() < 1e-9, "{a} + {b}");
            if a != 0.2 && a != 0.6 {
                crossed += 1;
            }
        }
        // Each variable crosses with probability ½.
        assert!((400..600).contains(&crossed), "{crossed}");
        let w = Variable::continuous("x", 0.0, 1.0).unwrap();
        for _ in 0..1000 {
            let (a, b) = crossover(&mut rng, &w, (0.0, 1.0), 2.0, true, 0.01, 0.99);
            assert!((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b));
            let y = mutate(&mut rng, &w, (0.0, 1.0), 20.0, 1.0, 0.999);
            assert!((0.0..=1.0).contains(&y));
        }
    }

    #[test]
    fn discrete_operators_give_allowed_values() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let n = Variable::integer("n", 1, 5).unwrap();
        let l = Variable::levels("m", ["a", "b", "c"]).unwrap();
        let mut seen = [0; 3];
        for _ in 0..1000 {
            let (a, b) = crossover(&mut rng, &n, n.relaxed_bounds(), 15.0, true, 1.0, 5.0);
            assert!(a.fract() == 0.0 && (1.0..=5.0).contains(&a) && b.fract() == 0.0);
            let y = mutate(&mut rng, &l, l.relaxed_bounds(), 20.0, 1.0, 1.0);
            assert!(
                y == 0.0 || y == 2.0,
                "a reset level differs from the current one"
            );
            seen[y as usize] += 1;
            let (c, d) = crossover(&mut rng, &l, l.relaxed_bounds(), 15.0, true, 0.0, 2.0);
            assert!((c, d) == (0.0, 2.0) || (c, d) == (2.0, 0.0));
        }
        assert!(seen[0] > 400 && seen[2] > 400);
    }
}
