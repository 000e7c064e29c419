//! Multi-objective test problems with known Pareto fronts: ZDT1, ZDT2, ZDT3 (Zitzler, Deb &
//! Thiele 2000, *Comparison of multiobjective evolutionary algorithms: empirical results*, Evol.
//! Comput. 8(2), 173–195) and DTLZ2 (Deb, Thiele, Laumanns & Zitzler 2002, *Scalable
//! multi-objective optimization test problems*, Proc. CEC 2002, 825–830), in the forms pymoo
//! implements (`pymoo/problems/multi/zdt.py`, `pymoo/problems/many/dtlz.py`).
//!
//! ZDT (n variables in [0, 1], here n = 30): f1 = x1, g = 1 + 9/(n−1) Σ_{i≥2} x_i, f2 = g·h with
//! h = 1 − √(f1/g) (ZDT1, convex front f2 = 1 − √f1), h = 1 − (f1/g)² (ZDT2, concave
//! f2 = 1 − f1²), h = 1 − √(f1/g) − (f1/g) sin(10π f1) (ZDT3, five disconnected pieces, the
//! non-dominated part of f2 = 1 − √f1 − f1 sin(10π f1)). The front is g = 1 (x_i = 0, i ≥ 2).
//!
//! DTLZ2 (M = 3 objectives, n = M − 1 + k variables in [0, 1], here k = 10, n = 12):
//! g = Σ_{i≥M} (x_i − ½)², f1 = (1+g) cos(x1 π/2) cos(x2 π/2), f2 = (1+g) cos(x1 π/2) sin(x2 π/2),
//! f3 = (1+g) sin(x1 π/2). The front is the unit sphere's positive octant (g = 0).

use super::error::OptimizeError;
use super::multi::MultiProblem;
use super::space::{Point, Space};

/// Which test problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum MultiFunction {
    /// ZDT1, convex two-objective front.
    Zdt1,
    /// ZDT2, concave two-objective front.
    Zdt2,
    /// ZDT3, disconnected two-objective front.
    Zdt3,
    /// DTLZ2 with three objectives, spherical front.
    Dtlz2,
}

impl MultiFunction {
    /// Every test problem, in CLI order.
    pub const ALL: [MultiFunction; 4] = [Self::Zdt1, Self::Zdt2, Self::Zdt3, Self::Dtlz2];

    /// The CLI name (`zdt1`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Zdt1 => "zdt1",
            Self::Zdt2 => "zdt2",
            Self::Zdt3 => "zdt3",
            Self::Dtlz2 => "dtlz2",
        }
    }

    /// A one-line description.
    pub fn description(self) -> &'static str {
        match self {
            Self::Zdt1 => "ZDT1, 30 variables, convex front f2 = 1 − √f1",
            Self::Zdt2 => "ZDT2, 30 variables, concave front f2 = 1 − f1²",
            Self::Zdt3 => "ZDT3, 30 variables, five disconnected front pieces",
            Self::Dtlz2 => "DTLZ2, 12 variables, 3 objectives, front on the unit sphere",
        }
    }

    /// Parses a CLI name.
    ///
    /// # Errors
    /// [`OptimizeError::UnknownName`] for a name not in [`MultiFunction::ALL`].
    pub fn from_name(name: &str) -> Result<Self, OptimizeError> {
        Self::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .ok_or_else(|| {
                OptimizeError::unknown_name(
                    "multi-objective test problem",
                    name,
                    Self::ALL.map(Self::name),
                )
            })
    }
}

impl std::str::FromStr for MultiFunction {
    type Err = OptimizeError;
    /// As [`MultiFunction::from_name`].
    fn from_str(s: &str) -> Result<Self, OptimizeError> {
        Self::from_name(s)
    }
}

impl std::fmt::Display for MultiFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A test problem instance over its standard space.
#[derive(Debug, Clone)]
pub struct MultiTestProblem {
    function: MultiFunction,
    space: Space,
}

impl MultiTestProblem {
    /// The problem in its standard size (ZDT: 30 variables; DTLZ2: 12 variables, 3 objectives).
    pub fn new(function: MultiFunction) -> Self {
        let n = match function {
            MultiFunction::Dtlz2 => 12,
            _ => 30,
        };
        let space = Space::continuous_box(&vec![0.0; n], &vec![1.0; n])
            .expect("a unit box is a valid space");
        Self { function, space }
    }

    /// Which function.
    pub fn function(&self) -> MultiFunction {
        self.function
    }

    /// The hypervolume reference point used in limbkit's tests and CLI: 1.1 in every objective
    /// (pymoo's and the literature's usual choice for these problems).
    pub fn reference_point(&self) -> Vec<f64> {
        vec![1.1; self.objectives()]
    }

    /// `n` points of the analytic Pareto front (ZDT: f1 uniform on [0, 1], ZDT3 keeping its
    /// non-dominated part; DTLZ2: a Das–Dennis lattice on the simplex projected onto the sphere,
    /// of about `n` points).
    pub fn pareto_front(&self, n: usize) -> Vec<Vec<f64>> {
        let n = n.max(2);
        let line = |h: fn(f64) -> f64| -> Vec<Vec<f64>> {
            (0..n)
                .map(|i| {
                    let f1 = i as f64 / (n - 1) as f64;
                    vec![f1, h(f1)]
                })
                .collect()
        };
        match self.function {
            MultiFunction::Zdt1 => line(|f1| 1.0 - f1.sqrt()),
            MultiFunction::Zdt2 => line(|f1| 1.0 - f1 * f1),
            MultiFunction::Zdt3 => {
                let pts =
                    line(|f1| 1.0 - f1.sqrt() - f1 * (10.0 * std::f64::consts::PI * f1).sin());
                let keep = super::nsga2::non_dominated(&pts);
                keep.into_iter().map(|i| pts[i].clone()).collect()
            }
            MultiFunction::Dtlz2 => {
                // Das–Dennis with p divisions: (p+1)(p+2)/2 points.
                let mut p = 1;
                while (p + 1) * (p + 2) / 2 < n {
                    p += 1;
                }
                let mut out = Vec::new();
                for i in 0..=p {
                    for j in 0..=(p - i) {
                        let w = [i as f64, j as f64, (p - i - j) as f64];
                        let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
                        out.push(w.iter().map(|v| v / norm).collect());
                    }
                }
                out
            }
        }
    }
}

impl MultiProblem for MultiTestProblem {
    fn space(&self) -> &Space {
        &self.space
    }

    fn objectives(&self) -> usize {
        match self.function {
            MultiFunction::Dtlz2 => 3,
            _ => 2,
        }
    }

    fn evaluate(&self, x: Point<'_>, f: &mut [f64], _g: &mut [f64]) {
        let x = x.as_slice();
        let n = x.len();
        match self.function {
            MultiFunction::Dtlz2 => {
                let g: f64 = x[2..].iter().map(|v| (v - 0.5) * (v - 0.5)).sum();
                let h = std::f64::consts::FRAC_PI_2;
                let (a, b) = (x[0] * h, x[1] * h);
                f[0] = (1.0 + g) * a.cos() * b.cos();
                f[1] = (1.0 + g) * a.cos() * b.sin();
                f[2] = (1.0 + g) * a.sin();
            }
            zdt => {
                let f1 = x[0];
                let g = 1.0 + 9.0 / (n - 1) as f64 * x[1..].iter().sum::<f64>();
                let r = f1 / g;
                let h = match zdt {
                    MultiFunction::Zdt1 => 1.0 - r.sqrt(),
                    MultiFunction::Zdt2 => 1.0 - r * r,
                    _ => 1.0 - r.sqrt() - r * (10.0 * std::f64::consts::PI * f1).sin(),
                };
                f[0] = f1;
                f[1] = g * h;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fronts_are_reached_at_g_equal_one() {
        // ZDT1 at x1 = 0.25, the rest 0: f = (0.25, 1 − 0.5).
        let p = MultiTestProblem::new(MultiFunction::Zdt1);
        let mut x = vec![0.0; 30];
        x[0] = 0.25;
        let mut f = [0.0; 2];
        p.evaluate(Point::new(&x), &mut f, &mut []);
        assert_eq!(f, [0.25, 0.5]);
        // DTLZ2 at x1 = x2 = 0.5, the rest 0.5: f on the unit sphere, (½, ½, √½).
        let d = MultiTestProblem::new(MultiFunction::Dtlz2);
        let mut f3 = [0.0; 3];
        d.evaluate(Point::new(&[0.5; 12]), &mut f3, &mut []);
        assert!((f3[0] - 0.5).abs() < 1e-15 && (f3[2] - 0.5f64.sqrt()).abs() < 1e-15);
        assert!(MultiFunction::from_name("zdt4").is_err());
        // ZDT3's front has five pieces: f1 gaps where the curve is dominated.
        let z3 = MultiTestProblem::new(MultiFunction::Zdt3).pareto_front(2000);
        let gaps = z3.windows(2).filter(|w| w[1][0] - w[0][0] > 0.01).count();
        assert_eq!(gaps, 4);
    }
}
