//! Multi-objective problems: objectives f_1(x) … f_M(x), all minimised, and constraints
//! g_k(x) ≤ 0 over the same [`Space`] as the single-objective [`crate::optimize::Problem`].
//!
//! A [`MultiProblem`] is called with a decoded [`Point`], an objective buffer of length
//! [`MultiProblem::objectives`] and a constraint buffer of length [`MultiProblem::constraints`].
//! Like a [`crate::optimize::Problem`] it must be a pure, `Sync`, allocation-free function of the
//! point: [`crate::optimize::Nsga2`] may call it from several threads in any order.

use super::space::{Point, Space};

/// Several objectives (all minimised) with constraints over a design space.
pub trait MultiProblem: Sync {
    /// The design space.
    fn space(&self) -> &Space;

    /// Number of objectives M (≥ 2 for a front to be meaningful, ≥ 1 accepted).
    fn objectives(&self) -> usize;

    /// Number of constraints g_k(x) ≤ 0 (0 for an unconstrained problem).
    fn constraints(&self) -> usize {
        0
    }

    /// Name of objective `k` for reports (`"f1"`, … by default).
    fn objective_name(&self, k: usize) -> String {
        format!("f{}", k + 1)
    }

    /// Name of constraint `k` for reports (`"g1"`, … by default).
    fn constraint_name(&self, k: usize) -> String {
        format!("g{}", k + 1)
    }

    /// Evaluates the point: writes f_j(x) into `f` (length [`MultiProblem::objectives`]) and
    /// g_k(x) into `g` (length [`MultiProblem::constraints`]). Must be deterministic and should
    /// not allocate.
    fn evaluate(&self, x: Point<'_>, f: &mut [f64], g: &mut [f64]);

    /// Designs the first individuals of the initial population start from (decoded values, one
    /// per variable; clamped into the relaxed box, snapped to the nearest allowed value); none by
    /// default. Must return the same points on every call.
    fn start_points(&self) -> Vec<Vec<f64>> {
        Vec::new()
    }
}
