//! What `limbkit optimize bench` is asked for: the target (a test function or an engineering
//! problem), the velocity rule ([`Variant`]) and the PSO settings it resolves to.

use crate::error::InvalidInput;
use crate::optimize::engineering::Engineering;
use crate::optimize::problem::Problem;
use crate::optimize::pso::{Pso, Topology};
use crate::optimize::testfns::{Function, TestFunction};
use crate::study::error::Error;

/// What to optimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenchTarget {
    /// A test function in `dim` dimensions, optionally shifted.
    Function {
        /// The function.
        function: Function,
        /// Dimension D ≥ 1.
        dim: usize,
        /// Move the optimum off the origin.
        shift: bool,
    },
    /// An engineering problem.
    Problem(Engineering),
}

/// The velocity rule of a benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// Clerc–Kennedy constriction, c1 = c2 = 2.05, χ = 0.7298.
    Constriction,
    /// Shi–Eberhart linearly decreasing inertia weight 0.9 → 0.4, c1 = c2 = 2, V_max = X_max.
    Inertia,
    /// Seed 001's constriction with χ = 0.76, c1 = c2 = 2.05.
    EgeKucuk2023,
}

impl Variant {
    /// Every variant, in the order the command line lists them.
    pub const ALL: [Variant; 3] = [
        Variant::Constriction,
        Variant::Inertia,
        Variant::EgeKucuk2023,
    ];

    /// Kebab-case name (`constriction`, `inertia`, `ege-kucuk-2023`).
    pub fn name(&self) -> &'static str {
        match self {
            Variant::Constriction => "constriction",
            Variant::Inertia => "inertia",
            Variant::EgeKucuk2023 => "ege-kucuk-2023",
        }
    }

    /// One line saying what the velocity rule is, with its coefficients.
    pub fn description(&self) -> &'static str {
        match self {
            Variant::Constriction => "Clerc–Kennedy constriction: c1 = c2 = 2.05, χ = 0.7298",
            Variant::Inertia => {
                "Linearly decreasing inertia weight 0.9 → 0.4, c1 = c2 = 2, V_max = range (Shi–Eberhart)"
            }
            Variant::EgeKucuk2023 => "Seed 001's constriction: χ = 0.76, c1 = c2 = 2.05",
        }
    }
}

impl std::fmt::Display for Variant {
    /// The kebab-case [`Variant::name`].
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Variant {
    type Err = InvalidInput;
    /// A [`Variant::name`]; anything else is an [`InvalidInput`] on the field `variant`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(Variant::name).collect();
                InvalidInput::new("variant", s, format!("use one of {}", names.join(", ")))
            })
    }
}

/// A benchmark request (what `limbkit optimize bench` is asked for).
#[derive(Debug, Clone, PartialEq)]
pub struct BenchSpec {
    /// Function or problem.
    pub target: BenchTarget,
    /// Swarm size (default 40 for functions, 50 for problems).
    pub particles: Option<usize>,
    /// Generations after the initial swarm (default 200 for functions, 400 for problems).
    pub generations: Option<usize>,
    /// Number of seeds S; runs use seeds 0..S−1.
    pub seeds: u64,
    /// Velocity rule.
    pub variant: Variant,
    /// Topology (default gbest for functions, ring of one neighbour per side for problems).
    pub topology: Option<Topology>,
    /// Success target (see the module documentation for the defaults).
    pub success_target: Option<f64>,
}

impl BenchSpec {
    /// A function benchmark with the defaults and `seeds` seeds.
    pub fn function(function: Function, dim: usize, shift: bool, seeds: u64) -> Self {
        Self {
            target: BenchTarget::Function {
                function,
                dim,
                shift,
            },
            particles: None,
            generations: None,
            seeds,
            variant: Variant::Constriction,
            topology: None,
            success_target: None,
        }
    }

    /// The PSO settings of this benchmark.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field (`seeds`, `dim`, `particles`, `generations`,
    /// `success_target`) for a dimension out of 1..=1000, a swarm outside
    /// [`crate::limits::swarm`]'s bounds (2 to 100 000 particles, 1 to 1 000 000 generations,
    /// 1 to 10 000 seeds, at most 20 000 000 evaluations), or a non-finite target.
    pub fn pso(&self) -> Result<Pso, Error> {
        if let BenchTarget::Function { dim, function, .. } = self.target {
            let min = if function == Function::Rosenbrock {
                2
            } else {
                1
            };
            if !(min..=1000).contains(&dim) {
                return Err(InvalidInput::new(
                    "dim",
                    dim,
                    format!("{} needs a dimension from {min} to 1000", function.name()),
                )
                .into());
            }
        }
        if let Some(t) = self.success_target
            && !t.is_finite()
        {
            return Err(InvalidInput::new("success_target", t, "must be a finite number").into());
        }
        let base = match self.target {
            BenchTarget::Function { .. } => Pso::clerc_kennedy(),
            BenchTarget::Problem(_) => Pso::bratton_kennedy_2007(),
        };
        let b = match self.variant {
            Variant::Constriction => base.to_builder(),
            Variant::Inertia => {
                let s = Pso::shi_eberhart_1998();
                base.to_builder()
                    .velocity(s.velocity())
                    .velocity_clamp(Some(1.0))
            }
            Variant::EgeKucuk2023 => base.to_builder().velocity(Pso::ege_kucuk_2023().velocity()),
        };
        let b = match self.particles {
            Some(p) => b.particles(p),
            None => b,
        };
        let b = match self.generations {
            Some(g) => b.generations(g),
            None => b,
        };
        let b = match self.topology {
            Some(t) => b.topology(t),
            None => b,
        };
        let seeds = usize::try_from(self.seeds).unwrap_or(usize::MAX);
        crate::limits::swarm(
            "",
            self.particles.unwrap_or(base.particles()),
            self.generations.unwrap_or(base.generations()),
            "seeds",
            seeds,
        )?;
        Ok(b.build()?)
    }

    /// The problem to run and its name.
    pub(super) fn problem(&self) -> Result<(Box<dyn Problem + Send>, String), Error> {
        Ok(match self.target {
            BenchTarget::Function {
                function,
                dim,
                shift,
            } => (
                Box::new(TestFunction::new(function, dim, shift)?),
                function.name().to_string(),
            ),
            BenchTarget::Problem(p) => (p.problem(), p.name().to_string()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_requests_are_input_errors() {
        let mut s = BenchSpec::function(Function::Sphere, 0, false, 3);
        assert!(s.pso().unwrap_err().is_input_error());
        s.target = BenchTarget::Function {
            function: Function::Sphere,
            dim: 2,
            shift: false,
        };
        s.particles = Some(0);
        let e = s.pso().unwrap_err();
        assert!(
            e.is_input_error()
                && matches!(&e, Error::Invalid(InvalidInput { field, .. }) if field == "particles"),
            "{e}"
        );
        s.particles = None;
        s.seeds = 0;
        assert!(s.pso().unwrap_err().is_input_error());
    }

    #[test]
    fn defaults_per_kind() {
        let f = BenchSpec::function(Function::Rastrigin, 10, false, 1)
            .pso()
            .unwrap();
        assert_eq!(f.evaluations_per_run(), 8040);
        assert_eq!(f.topology(), Topology::Global);
        let mut p = BenchSpec::function(Function::Rastrigin, 10, false, 1);
        p.target = BenchTarget::Problem(Engineering::Spring);
        let p = p.pso().unwrap();
        assert_eq!((p.particles(), p.generations()), (50, 400));
        assert_eq!(p.topology(), Topology::Ring { neighbours: 1 });
    }

    #[test]
    fn variants_by_name() {
        for v in Variant::ALL {
            assert_eq!(v.name().parse::<Variant>(), Ok(v));
            assert_eq!(v.to_string(), v.name());
            assert!(!v.description().is_empty());
        }
        let e = "ege-kucuk2023".parse::<Variant>().unwrap_err();
        assert_eq!(e.field, "variant");
        assert!(e.reason.contains("constriction, inertia, ege-kucuk-2023"));
    }

    #[test]
    fn seed_001_variant_uses_the_papers_settings() {
        let mut s = BenchSpec::function(Function::Sphere, 2, false, 1);
        s.variant = Variant::EgeKucuk2023;
        assert_eq!(
            s.pso().unwrap().velocity(),
            Pso::ege_kucuk_2023().velocity()
        );
    }
}
