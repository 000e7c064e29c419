//! The infill design problem of the leg study (seed 001 Section 6): level variables for the two
//! infill densities (and the pattern), the energy per cycle as the objective (seed001.eq27), and
//! the constraints: joint torques, the trajectory within the joint limits (seed001.table2),
//! the end-point deflection `δχ = J K⁻¹ Jᵀ F` (seed001.eq21) with the stiffness of
//! seed001.table4, and the simulation completing.

use super::case::{Design, LegCase};
use super::spec::Evaluation;
use crate::actuator::{EvalPath, Grid, LoadDisturbanceModel};
use crate::chain::MAX_DOF;
use crate::error::InvalidInput;
use crate::optimize::Problem;
use crate::optimize::space::{Point, Space, Variable};
use crate::study::error::Error;

/// Names of the constraints, in order.
pub const CONSTRAINTS: [&str; 6] = [
    "torque joint 1",
    "torque joint 2",
    "torque joint 3",
    "trajectory within joint limits",
    "deflection",
    "simulation completes",
];

/// The design problem: level variables for the two infills (and the pattern when more than one
/// is offered), energy per cycle as the objective, the constraints of [`CONSTRAINTS`] as
/// `g ≤ 0` (torques and deflection as `value/limit − 1`, the trajectory as its largest relative
/// excess over the joint limits, the simulation as 0 or 1).
pub struct LegProblem<'a> {
    case: &'a LegCase,
    model: &'a LoadDisturbanceModel,
    space: Space,
    /// Infill levels (%), shared by both infill variables.
    infills: Vec<f64>,
    /// Table pattern indices of the pattern variable's levels.
    patterns: Vec<usize>,
    /// Table rows of each infill level.
    rows: Vec<usize>,
    /// Per design (space row-major index): largest torques (N·m) and deflection (m), which do
    /// not need the simulation.
    fixed: Vec<([f64; 3], f64)>,
    /// Largest relative excess of the trajectory over the joint limits (0 if within).
    trajectory_excess: f64,
    torque_limit: [f64; 3],
    deflection_limit: f64,
    evaluation: Evaluation,
}

impl std::fmt::Debug for LegProblem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LegProblem")
            .field("infills", &self.infills)
            .field("patterns", &self.patterns)
            .finish_non_exhaustive()
    }
}

/// A design's full evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignValues {
    /// The design.
    pub design: Design,
    /// Its figures (masses, energy, constraints, torques, deflection), also readable as
    /// fields of the design values themselves (`values.energy_j`).
    pub figures: Figures,
}

impl std::ops::Deref for DesignValues {
    type Target = Figures;
    fn deref(&self) -> &Figures {
        &self.figures
    }
}

impl DesignValues {
    /// Every constraint satisfied.
    pub fn feasible(&self) -> bool {
        self.g.iter().all(|&g| g <= 0.0)
    }
}

/// The infill levels in both tables: the infills (%), their mass-table rows and their joint
/// stiffness (N·m/rad, seed001.table4).
#[allow(clippy::type_complexity)]
pub(super) fn shared_levels(
    case: &LegCase,
) -> Result<(Vec<f64>, Vec<usize>, Vec<[f64; 3]>), Error> {
    let mut infills = Vec::new();
    let mut rows = Vec::new();
    let mut k = Vec::new();
    for (r, row) in case.masses.rows().iter().enumerate() {
        if let Ok(kr) = case.stiffness.stiffness(row.infill_pct) {
            infills.push(row.infill_pct);
            rows.push(r);
            k.push(kr);
        }
    }
    if infills.is_empty() {
        return Err(InvalidInput::new(
            "materials",
            "",
            "no infill density is in both the mass and the stiffness table",
        )
        .into());
    }
    Ok((infills, rows, k))
}

/// The deflection basis along the cycle (control instants of `grid`): `δχ(t) = Σ_j u_j(t) / k_j`
/// with `u_j = (J_jᵀ F) J_j`, `J_j` the j-th column of the position Jacobian, `F` the study's
/// end-point force: `δχ = J K⁻¹ Jᵀ F` for a diagonal joint stiffness `K` (seed001.eq21).
pub(super) fn deflection_basis(case: &LegCase, grid: &Grid) -> Result<Vec<[[f64; 3]; 3]>, Error> {
    let o = &case.optimize;
    let f = [o.force[0].si(), o.force[1].si(), o.force[2].si()];
    let n = case.chain.dof();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut u = Vec::with_capacity(grid.steps + 1);
    for kk in 0..=grid.steps {
        case.trajectory
            .eval_into(grid.control_time(kk), &mut q, &mut qd, &mut qdd);
        let jp = case.chain.position_jacobian(&q)?;
        let mut uk = [[0.0; 3]; 3];
        for (j, ukj) in uk.iter_mut().enumerate() {
            let c = jp.column(j);
            let jf = c[0] * f[0] + c[1] * f[1] + c[2] * f[2];
            *ukj = [c[0] * jf, c[1] * jf, c[2] * jf];
        }
        u.push(uk);
    }
    Ok(u)
}

/// The largest end-point deflection along any base axis over the cycle (m) for joint stiffness
/// `k` (N·m/rad), from the basis `u` of [`deflection_basis`] (seed001.eq21).
pub(super) fn max_deflection(u: &[[[f64; 3]; 3]], k: &[f64; 3]) -> f64 {
    let inv = [1.0 / k[0], 1.0 / k[1], 1.0 / k[2]];
    let mut m = 0.0_f64;
    for uk in u {
        for ((a, b), c) in uk[0].iter().zip(&uk[1]).zip(&uk[2]) {
            let d = a * inv[0] + b * inv[1] + c * inv[2];
            m = m.max(d.abs());
        }
    }
    m
}

/// The largest relative excess of the desired trajectory over the chain's joint limits
/// (position as a share of the joint's range, velocity and acceleration relative to the
/// limit; 0 if within; seed001.table2).
pub(super) fn trajectory_excess(case: &LegCase, grid: &Grid) -> Result<f64, Error> {
    let limits: Vec<_> = case.chain.joints().iter().map(|j| j.limits).collect();
    Ok(case
        .trajectory
        .check_limits(&limits, grid.ts)?
        .iter()
        .map(|v| match v.kind {
            // Position: the excess as a share of the joint's range.
            crate::trajectory::LimitKind::Position => {
                let range = limits[v.joint].position.map_or(1.0, |[lo, hi]| hi - lo);
                (v.value - v.limit).abs() / range.max(1e-9)
            }
            _ => (v.value.abs() - v.limit) / v.limit.abs().max(1e-12),
        })
        .fold(0.0, f64::max))
}

impl<'a> LegProblem<'a> {
    /// The problem of `case` with the precomputed `model`.
    ///
    /// # Errors
    /// [`Error::Invalid`] if no infill level is in both tables; [`Error::Chain`] if the
    /// Jacobian cannot be evaluated; [`Error::Optimize`] for an invalid space.
    pub fn new(case: &'a LegCase, model: &'a LoadDisturbanceModel) -> Result<Self, Error> {
        let o = &case.optimize;
        let (infills, rows, k) = shared_levels(case)?;
        let labels: Vec<String> = infills.iter().map(|i| format!("{i} %")).collect();
        let mut vars = vec![
            Variable::levels("link 1 infill", labels.clone())?,
            Variable::levels("links 2-3 infill", labels)?,
        ];
        let patterns: Vec<usize> = o
            .patterns
            .iter()
            .map(|p| case.masses.pattern_index(p))
            .collect::<Result<_, _>>()?;
        if patterns.len() > 1 {
            vars.push(Variable::levels("pattern", o.patterns.clone())?);
        }
        let space = Space::new(vars)?;
        let grid = model.grid();
        let u = deflection_basis(case, grid)?;
        let total = space
            .cardinality()
            .ok_or_else(|| Error::Internal("the infill space is not discrete".into()))?;
        let mut fixed = Vec::with_capacity(total as usize);
        let mut x = vec![0.0; space.dim()];
        let mut tmax = [0.0; MAX_DOF];
        for i in 0..total {
            space.point_at(i, &mut x);
            let (la, lb, p) = (x[0] as usize, x[1] as usize, {
                if patterns.len() > 1 {
                    patterns[x[2] as usize]
                } else {
                    patterns[0]
                }
            });
            let mrows = case.masses.rows();
            let (ra, rb) = (&mrows[rows[la]], &mrows[rows[lb]]);
            let masses = [ra.m1_kg[p], rb.m3_kg[p], rb.m3_kg[p]];
            model.max_load_torque(&case.scale_of(&masses), &mut tmax)?;
            let kk = [k[la][0], k[lb][1], k[lb][2]];
            fixed.push(([tmax[0], tmax[1], tmax[2]], max_deflection(&u, &kk)));
        }
        let trajectory_excess = trajectory_excess(case, grid)?;
        Ok(Self {
            case,
            model,
            space,
            infills,
            patterns,
            rows,
            fixed,
            trajectory_excess,
            torque_limit: [
                o.torque_limit[0].si(),
                o.torque_limit[1].si(),
                o.torque_limit[2].si(),
            ],
            deflection_limit: o.deflection_limit.si(),
            evaluation: o.evaluation,
        })
    }

    /// The design of a decoded point.
    pub fn design_at(&self, x: &[f64]) -> Design {
        let p = if self.patterns.len() > 1 {
            self.patterns[x[2] as usize]
        } else {
            self.patterns[0]
        };
        Design {
            infill_pct: [self.infills[x[0] as usize], self.infills[x[1] as usize]],
            pattern: self.case.masses.patterns()[p].clone(),
        }
    }

    fn masses(&self, la: usize, lb: usize, p: usize) -> [f64; 3] {
        let rows = self.case.masses.rows();
        let (ra, rb) = (&rows[self.rows[la]], &rows[self.rows[lb]]);
        [ra.m1_kg[p], rb.m3_kg[p], rb.m3_kg[p]]
    }

    fn point_levels(&self, x: &[f64]) -> (usize, usize, usize) {
        let p = if self.patterns.len() > 1 {
            self.patterns[x[2] as usize]
        } else {
            self.patterns[0]
        };
        (x[0] as usize, x[1] as usize, p)
    }

    /// Every figure of the design at decoded point `x`.
    ///
    /// # Errors
    /// [`Error::Actuator`] only for an internal mismatch (tested not to happen).
    pub fn values(&self, x: &[f64]) -> Result<DesignValues, Error> {
        Ok(DesignValues {
            design: self.design_at(x),
            figures: self.figures(x)?,
        })
    }

    /// The figures of the design at decoded point `x` (as [`LegProblem::values`], without the
    /// design's name; one energy evaluation, nothing else simulated).
    ///
    /// # Errors
    /// As [`LegProblem::values`]; [`Error::Internal`] for a point outside the space.
    pub fn figures(&self, x: &[f64]) -> Result<Figures, Error> {
        let (la, lb, p) = self.point_levels(x);
        let masses = self.masses(la, lb, p);
        let scale = self.case.scale_of(&masses);
        let (energy, stepped) = match self.evaluation {
            Evaluation::Superposition => {
                let e = self.model.evaluate_with(&scale, false)?;
                let n = e.joints;
                (e.total_energy_j, e.path[..n].contains(&EvalPath::Stepped))
            }
            Evaluation::Stepped => (self.model.evaluate_stepped(&scale)?.total_energy_j, true),
        };
        let idx = self
            .space
            .index_of(x)
            .ok_or_else(|| Error::Internal(format!("design {x:?} is not in the space")))?;
        let (tmax, defl) = self.fixed[idx as usize];
        let g = [
            tmax[0] / self.torque_limit[0] - 1.0,
            tmax[1] / self.torque_limit[1] - 1.0,
            tmax[2] / self.torque_limit[2] - 1.0,
            self.trajectory_excess,
            defl / self.deflection_limit - 1.0,
            if energy.is_some() { 0.0 } else { 1.0 },
        ];
        Ok(Figures {
            masses_kg: masses,
            energy_j: energy,
            g,
            max_torque_nm: [tmax[0], tmax[1], tmax[2]],
            max_deflection_m: defl,
            stepped,
        })
    }

    /// The infill levels (%) both infill variables choose from, in level order.
    pub fn infill_levels(&self) -> &[f64] {
        &self.infills
    }

    /// The pattern names of the pattern variable's levels (one name: the pattern is fixed and
    /// not a variable of the space).
    pub fn pattern_names(&self) -> Vec<&str> {
        let names = self.case.masses.patterns();
        self.patterns.iter().map(|&p| names[p].as_str()).collect()
    }
}

/// A design's figures without its name ([`LegProblem::figures`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// Link masses m1, m2, m3 (kg; m2 = m3, seed001.table3).
    pub masses_kg: [f64; 3],
    /// Energy per cycle (J, seed001.eq27), `None` if the simulation diverged.
    pub energy_j: Option<f64>,
    /// Constraint values `g_k` of [`CONSTRAINTS`] (≤ 0 satisfied).
    pub g: [f64; 6],
    /// Largest rigid-body torque per joint (N·m).
    pub max_torque_nm: [f64; 3],
    /// Largest end-point deflection along any base axis over the cycle (m, seed001.eq21).
    pub max_deflection_m: f64,
    /// Some joint was evaluated by the stepped engine.
    pub stepped: bool,
}

impl Problem for LegProblem<'_> {
    fn space(&self) -> &Space {
        &self.space
    }

    fn constraints(&self) -> usize {
        CONSTRAINTS.len()
    }

    fn constraint_name(&self, k: usize) -> String {
        CONSTRAINTS
            .get(k)
            .map_or(format!("g{}", k + 1), |s| s.to_string())
    }

    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        match self.values(x.as_slice()) {
            Ok(v) => {
                g.copy_from_slice(&v.g);
                v.energy_j.unwrap_or(f64::INFINITY)
            }
            Err(_) => {
                g.fill(f64::INFINITY);
                f64::INFINITY
            }
        }
    }
}
