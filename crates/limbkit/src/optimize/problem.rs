//! What an optimiser minimises: an objective f(x) and constraints g_k(x) ≤ 0 over a [`Space`],
//! compared by Deb's feasibility rules (Deb 2000, *An efficient constraint handling method for
//! genetic algorithms*, Comput. Methods Appl. Mech. Eng. 186, 311–338).
//!
//! A [`Problem`] is called with a decoded [`Point`] (continuous values, integers, level indices)
//! and a constraint buffer of length [`Problem::constraints`] to fill; it returns the objective.
//! It must be a pure function of the point (the optimiser may call it from several threads, in
//! any order, and may skip repeated discrete points), `Sync`, and allocation-free in its hot path.
//!
//! Comparison ([`Evaluation::key`]): a feasible point beats an infeasible one; two feasible
//! points compare by objective; two infeasible points by their total violation
//! Σ_k max(0, g_k). A non-finite objective or constraint makes a point infeasible with infinite
//! violation, so it never wins over a finite one. Scale constraints to comparable magnitudes
//! (e.g. `stress / allowable − 1`) so the violations add up meaningfully.

use super::space::{Point, Space};

/// An objective with constraints over a design space.
pub trait Problem: Sync {
    /// The design space.
    fn space(&self) -> &Space;

    /// Number of constraints g_k(x) ≤ 0 (0 for an unconstrained problem).
    fn constraints(&self) -> usize {
        0
    }

    /// Name of constraint `k` for reports (`"g1"`, … by default).
    fn constraint_name(&self, k: usize) -> String {
        format!("g{}", k + 1)
    }

    /// Evaluates the point: writes g_k(x) into `g` (length [`Problem::constraints`]) and returns
    /// the objective f(x). Must not allocate in the hot path and must be deterministic.
    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64;

    /// Evaluates a block of `f.len()` decoded points at once (`x`: row-major, `f.len()` ×
    /// `space().dim()`; `g`: row-major, `f.len()` × [`Problem::constraints`]), for objectives
    /// that are cheaper vectorised (a numpy callable from the Python bindings). Returns `false`
    /// (the default) when the problem has no block form; the optimiser then calls
    /// [`Problem::evaluate`] per point. A block form must give the values `evaluate` would.
    fn evaluate_block(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) -> bool {
        let _ = (x, f, g);
        false
    }

    /// Points where a swarm's first particles start instead of at random (a warm start from
    /// known good designs), each of length `space().dim()` in the relaxed coordinates of
    /// [`crate::optimize::space`] (a continuous variable's own value); coordinates outside the
    /// relaxed box are clamped into it, points beyond the swarm size are ignored. None by
    /// default. Must return the same points on every call.
    fn start_points(&self) -> Vec<Vec<f64>> {
        Vec::new()
    }
}

/// A problem given as a closure `|x, g| -> f`.
pub struct FnProblem<F> {
    space: Space,
    constraints: usize,
    f: F,
}

impl<F> FnProblem<F>
where
    F: Fn(Point<'_>, &mut [f64]) -> f64 + Sync,
{
    /// A problem over `space` with `constraints` constraints, evaluated by `f`.
    pub fn new(space: Space, constraints: usize, f: F) -> Self {
        Self {
            space,
            constraints,
            f,
        }
    }
}

impl<F> std::fmt::Debug for FnProblem<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FnProblem")
            .field("space", &self.space)
            .field("constraints", &self.constraints)
            .finish_non_exhaustive()
    }
}

impl<F> Problem for FnProblem<F>
where
    F: Fn(Point<'_>, &mut [f64]) -> f64 + Sync,
{
    fn space(&self) -> &Space {
        &self.space
    }
    fn constraints(&self) -> usize {
        self.constraints
    }
    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        (self.f)(x, g)
    }
}

/// An evaluated point's standing: objective, violation and feasibility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// Objective value f(x) (+∞ if the problem returned a non-finite value).
    pub value: f64,
    /// Total violation Σ_k max(0, g_k(x)) (+∞ if any g_k or f is non-finite).
    pub violation: f64,
    /// Every g_k(x) ≤ the feasibility tolerance and f, g finite.
    pub feasible: bool,
}

impl Evaluation {
    /// The standing of objective `f` with constraint values `g`, feasible when every
    /// g_k ≤ `tolerance` (≥ 0).
    #[inline]
    pub fn new(f: f64, g: &[f64], tolerance: f64) -> Self {
        let mut violation = 0.0;
        let mut feasible = f.is_finite();
        for &gk in g {
            if !gk.is_finite() {
                feasible = false;
                violation = f64::INFINITY;
            } else {
                if gk > 0.0 {
                    violation += gk;
                }
                if gk > tolerance {
                    feasible = false;
                }
            }
        }
        if !f.is_finite() {
            return Self {
                value: f64::INFINITY,
                violation: f64::INFINITY,
                feasible: false,
            };
        }
        Self {
            value: f,
            violation,
            feasible,
        }
    }

    /// The ordering key: smaller is better, compared lexicographically. Deb's rules give
    /// `(0, f)` for feasible and `(1, violation)` for infeasible points; a static penalty of
    /// weight `w` gives `(0, f + w·violation)` for every point (+∞ if non-finite).
    #[inline]
    pub fn key(&self, penalty: Option<f64>) -> (u8, f64) {
        match penalty {
            None if self.feasible => (0, self.value),
            None => (1, self.violation),
            Some(w) => {
                let p = self.value + w * self.violation;
                (0, if p.is_nan() { f64::INFINITY } else { p })
            }
        }
    }

    /// `true` when `self` is strictly better than `other` (ties are not better).
    #[inline]
    pub fn better_than(&self, other: &Evaluation, penalty: Option<f64>) -> bool {
        let (a, b) = (self.key(penalty), other.key(penalty));
        a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deb_rules_order_feasible_then_objective_then_violation() {
        let feas_hi = Evaluation::new(10.0, &[-1.0, 0.0], 0.0);
        let feas_lo = Evaluation::new(5.0, &[-1.0, -2.0], 0.0);
        let infeas_small = Evaluation::new(-100.0, &[0.5, -1.0], 0.0);
        let infeas_big = Evaluation::new(-200.0, &[0.5, 1.0], 0.0);
        assert!(feas_hi.feasible && feas_lo.feasible);
        assert!(!infeas_small.feasible);
        assert_eq!(infeas_big.violation, 1.5);
        assert!(feas_lo.better_than(&feas_hi, None));
        assert!(
            feas_hi.better_than(&infeas_small, None),
            "feasible beats infeasible"
        );
        assert!(infeas_small.better_than(&infeas_big, None));
        assert!(!feas_lo.better_than(&feas_lo, None), "a tie is not better");
        // Static penalty of weight 100: -100 + 50 = -50 beats 5.
        assert!(infeas_small.better_than(&feas_lo, Some(100.0)));
    }

    #[test]
    fn non_finite_values_never_win() {
        let nan = Evaluation::new(f64::NAN, &[], 0.0);
        let nan_g = Evaluation::new(1.0, &[f64::NAN], 0.0);
        let bad = Evaluation::new(1e300, &[1e300], 0.0);
        assert!(!nan.feasible && nan.violation.is_infinite());
        assert!(!nan_g.feasible && nan_g.violation.is_infinite());
        assert!(bad.better_than(&nan, None));
        assert!(bad.better_than(&nan_g, None));
        assert!(bad.better_than(&nan, Some(1.0)));
        assert!(!nan.better_than(&nan_g, Some(1.0)));
    }

    #[test]
    fn tolerance_makes_small_violations_feasible() {
        let e = Evaluation::new(1.0, &[1e-9], 1e-6);
        assert!(e.feasible);
        assert_eq!(e.violation, 1e-9);
        assert!(!Evaluation::new(1.0, &[1e-9], 0.0).feasible);
    }
}
