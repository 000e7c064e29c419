//! Two-node thermal model of a motor over a walk: winding ↔ housing ↔ ambient
//! (`limbkit.thermal.two_node`).
//!
//! ```text
//! C_w dT_w/dt = P(t) − (T_w − T_h)/R_wh
//! C_h dT_h/dt = (T_w − T_h)/R_wh − (T_h − T_amb)/R_ha
//! P(t) = i(t)²·R(T_w) + P_extra,   R(T_w) = R25·(1 + α·(T_w − 25 °C)),   α = 0.393 %/K
//! ```
//!
//! with heat capacities `C_w`, `C_h` (J/K), thermal resistances `R_wh`, `R_ha` (K/W), the
//! terminal resistance `R25` at 25 °C (phase to phase, so `i` is the current of the DC-equivalent
//! motor model, `P = i²R`) and an optional constant iron/friction loss `P_extra` (W), put into
//! the winding node (the conservative choice: all of it passes `R_wh`). From a datasheet that
//! gives time constants only, `C = τ/R` (maxon defines `τ_w = C_w·R_wh`, `τ_h = C_h·R_ha`).
//!
//! **Integration.** A walk repeats one stride whose current is given as `N` equally spaced
//! samples; each sample's current is held over its interval `h = T/N` (zero-order hold). In the
//! temperature rise `θ = T − T_amb` the model is then linear and time-invariant over each
//! interval, `θ' = A θ + b`, and is solved exactly: `θ(h) = e^{Ah} θ0 + ∫₀ʰ e^{As} ds · b`,
//! with the 2×2 matrix functions in closed form (Sylvester's formula; the eigenvalues are real
//! and distinct because both off-diagonal couplings are positive). There is no step error; the
//! only approximation is the zero-order hold of the given samples. The `N` interval maps of a
//! stride are computed once, so a walk costs one 2×2 affine map per sample.
//!
//! **Periodic steady state.** The stride maps compose into one affine map `θ ↦ Mθ + m`; the
//! periodic state is its fixed point `(I − M)⁻¹ m` (exact, no tolerance), reported with the
//! winding's maximum, minimum and mean over the stride. Two cross-checks are public and tested
//! to agree with it: iterating strides until the stride-to-stride change is below a tolerance
//! ([`ThermalModel::periodic_state_by_iteration`]), and the closed form with the stride-average
//! loss ([`ThermalModel::average_loss_steady_state`], exact for the mean when `α = 0`).
//!
//! **The walk's peak, fast** ([`ThermalModel::walk_peak`], `limbkit.thermal.walk_peak`): from
//! ambient, every interval map has a non-negative matrix and offset, so the stride-start states
//! only rise and the walk's hottest sample lies in its last stride, reached by N − 1
//! applications of the composed map. A synthesis that judges thousands of designs by their
//! walk uses it; the report's walk follows every sample.
//!
//! No equation of the papers is implemented here (seed 000 gives no thermal data).

use serde::Serialize;

use super::catalog::{
    COPPER_TEMPERATURE_COEFFICIENT, DATASHEET_AMBIENT_K, Field, MotorError, MotorSpec,
};
use crate::error::InvalidInput;
use crate::units::CELSIUS_ZERO_K;

/// Most sample intervals one walk may integrate (about 2 s of work); longer walks are refused.
pub const MAX_WALK_SAMPLES: u64 = 400_000_000;

/// Most strides walked past a walk's end to find when the limit is reached.
const BEYOND_WALK_STRIDES: usize = 1_000_000;

/// How the heat capacities of a [`ThermalModel`] were obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CapacitySource {
    /// Given directly (datasheet or the caller).
    Given,
    /// `C = τ/R` from the datasheet's thermal time constants and resistances.
    TimeConstants,
}

/// The two-node model's parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThermalModel {
    /// Winding heat capacity `C_w` (J/K).
    pub heat_capacity_winding: f64,
    /// Housing heat capacity `C_h` (J/K).
    pub heat_capacity_housing: f64,
    /// Winding → housing thermal resistance `R_wh` (K/W).
    pub thermal_resistance_winding_housing: f64,
    /// Housing → ambient thermal resistance `R_ha` (K/W).
    pub thermal_resistance_housing_ambient: f64,
    /// Terminal resistance at 25 °C, phase to phase (Ω).
    pub terminal_resistance: f64,
    /// Maximum winding temperature (K).
    pub max_winding_temperature: f64,
    /// Temperature coefficient of the winding resistance (1/K); copper: 0.00393.
    pub temperature_coefficient: f64,
    /// Whether the capacities were given or derived as `τ/R`.
    pub capacities: CapacitySource,
}

/// A walk: one stride's current repeated for a duration.
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    /// Duration (s); the walk is the smallest whole number of strides that covers it.
    pub duration: f64,
    /// Stride period `T` (s).
    pub stride_period: f64,
    /// Motor current over one stride, `N` equally spaced samples at `t = k·T/N` (A); each is
    /// held until the next.
    pub currents: Vec<f64>,
    /// Constant extra (iron, friction) loss put into the winding node (W).
    pub extra_loss: f64,
    /// Ambient temperature (K).
    pub ambient_temperature: f64,
    /// Winding and housing temperatures at the start (K); `None`: both at ambient.
    pub initial_temperature: Option<[f64; 2]>,
    /// Most points in [`WalkOutcome::series`] (≥ 1); strides are grouped to fit.
    pub max_points: usize,
}

impl Walk {
    /// A walk of `duration` s of strides of `stride_period` s with these current samples, at
    /// 25 °C ambient, starting at ambient, no extra loss, at most 1000 plotted points.
    pub fn new(duration: f64, stride_period: f64, currents: Vec<f64>) -> Self {
        Walk {
            duration,
            stride_period,
            currents,
            extra_loss: 0.0,
            ambient_temperature: DATASHEET_AMBIENT_K,
            initial_temperature: None,
            max_points: 1000,
        }
    }
}

/// One plotted point of a walk (°C).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThermalPoint {
    /// Time since the start of the walk (s).
    pub time_s: f64,
    /// Winding temperature at `time_s` (°C).
    pub winding_c: f64,
    /// Housing temperature at `time_s` (°C).
    pub housing_c: f64,
    /// Highest winding temperature since the previous point (°C).
    pub winding_max_c: f64,
}

/// The periodic steady state of a repeated stride (°C).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeriodicState {
    /// Highest winding temperature over the stride (at the sample instants).
    pub winding_max_c: f64,
    /// Lowest winding temperature over the stride.
    pub winding_min_c: f64,
    /// Time-mean winding temperature over the stride.
    pub winding_mean_c: f64,
    /// Time-mean housing temperature over the stride.
    pub housing_mean_c: f64,
    /// Winding temperature at the start (= end) of the stride.
    pub winding_start_c: f64,
    /// Housing temperature at the start (= end) of the stride.
    pub housing_start_c: f64,
}

/// Steady temperatures of the closed form with the stride-average loss (°C).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AverageSteadyState {
    /// `T_amb + P̄·(R_wh + R_ha)` with `P̄` at this winding temperature.
    pub winding_c: f64,
    /// `T_amb + P̄·R_ha`.
    pub housing_c: f64,
}

/// Energy over a walk, each term integrated separately (J).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThermalEnergy {
    /// `∫ i²·R(T_w) dt`.
    pub copper_j: f64,
    /// `∫ P_extra dt`.
    pub extra_j: f64,
    /// `∫ (T_h − T_amb)/R_ha dt`, the heat given to the ambient.
    pub to_ambient_j: f64,
    /// `C_w·ΔT_w`.
    pub stored_winding_j: f64,
    /// `C_h·ΔT_h`.
    pub stored_housing_j: f64,
}

impl ThermalEnergy {
    /// `(in − stored − to ambient)/in`: zero up to rounding when energy is conserved.
    pub fn balance_error(&self) -> f64 {
        let input = self.copper_j + self.extra_j;
        (input - self.stored_winding_j - self.stored_housing_j - self.to_ambient_j) / input
    }
}

/// The temperatures over a walk and what they mean for the motor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkOutcome {
    /// Walked time, whole strides (min).
    pub walk_min: f64,
    /// Strides walked.
    pub strides: usize,
    /// Winding and housing temperature over the walk, at most `max_points` (+1 at t = 0).
    pub series: Vec<ThermalPoint>,
    /// Highest winding temperature during the walk (°C).
    pub winding_max_c: f64,
    /// Highest housing temperature during the walk (°C).
    pub housing_max_c: f64,
    /// Winding temperature at the end (°C).
    pub winding_final_c: f64,
    /// Housing temperature at the end (°C).
    pub housing_final_c: f64,
    /// The winding limit (°C).
    pub limit_c: f64,
    /// Minutes of walking until the winding first reaches its limit (walking on past the
    /// walk's end if needed); `None`: never, the periodic steady state stays below it.
    pub minutes_to_limit: Option<f64>,
    /// The periodic steady state; `None` if there is none (the loss grows with temperature
    /// faster than the motor sheds it: thermal runaway).
    pub steady: Option<PeriodicState>,
    /// Energy terms over the walk.
    pub energy: ThermalEnergy,
}

impl ThermalModel {
    /// The model of a datasheet: capacities given, else `C = τ/R`; copper's 0.393 %/K.
    ///
    /// # Errors
    /// [`MotorError::Missing`] naming the values the model needs and the datasheet lacks;
    /// [`MotorError::Invalid`] if the values are out of range.
    pub fn from_spec(spec: &MotorSpec) -> Result<Self, MotorError> {
        let cap = |c: Field, tau: Field, r: Field| {
            spec.get(c)
                .map(|c| (c, true))
                .or_else(|| Some((spec.get(tau)? / spec.get(r)?, false)))
        };
        let cw = cap(
            Field::HeatCapacityWinding,
            Field::ThermalTimeConstantWinding,
            Field::ThermalResistanceWindingHousing,
        );
        let ch = cap(
            Field::HeatCapacityHousing,
            Field::ThermalTimeConstantHousing,
            Field::ThermalResistanceHousingAmbient,
        );
        let needed = [
            Field::TerminalResistance,
            Field::MaxWindingTemperature,
            Field::ThermalResistanceWindingHousing,
            Field::ThermalResistanceHousingAmbient,
        ];
        let (Some((cw, cw_given)), Some((ch, ch_given)), [Some(r), Some(t), Some(rwh), Some(rha)]) =
            (cw, ch, needed.map(|f| spec.get(f)))
        else {
            let mut fields: Vec<String> = spec
                .missing(&needed)
                .iter()
                .map(|f| f.key().to_string())
                .collect();
            if cw.is_none() {
                fields.push("heat_capacity_winding (or thermal_time_constant_winding)".into());
            }
            if ch.is_none() {
                fields.push("heat_capacity_housing (or thermal_time_constant_housing)".into());
            }
            return Err(MotorError::Missing {
                motor: spec.id.clone(),
                fields,
                purpose: "the two-node thermal model".into(),
            });
        };
        let model = ThermalModel {
            heat_capacity_winding: cw,
            heat_capacity_housing: ch,
            thermal_resistance_winding_housing: rwh,
            thermal_resistance_housing_ambient: rha,
            terminal_resistance: r,
            max_winding_temperature: t,
            temperature_coefficient: COPPER_TEMPERATURE_COEFFICIENT,
            capacities: if cw_given && ch_given {
                CapacitySource::Given
            } else {
                CapacitySource::TimeConstants
            },
        };
        model.validate()?;
        Ok(model)
    }

    /// Checks every parameter is finite and in range.
    ///
    /// # Errors
    /// [`MotorError::Invalid`] naming the field (`heat_capacity_winding`, …).
    pub fn validate(&self) -> Result<(), MotorError> {
        let positive = [
            ("heat_capacity_winding", self.heat_capacity_winding, "J/K"),
            ("heat_capacity_housing", self.heat_capacity_housing, "J/K"),
            (
                "thermal_resistance_winding_housing",
                self.thermal_resistance_winding_housing,
                "K/W",
            ),
            (
                "thermal_resistance_housing_ambient",
                self.thermal_resistance_housing_ambient,
                "K/W",
            ),
            ("terminal_resistance", self.terminal_resistance, "Ω"),
            ("max_winding_temperature", self.max_winding_temperature, "K"),
        ];
        for (field, v, unit) in positive {
            require(field, v, unit, v > 0.0, "must be positive and finite")?;
        }
        let a = self.temperature_coefficient;
        require(
            "temperature_coefficient",
            a,
            "1/K",
            (0.0..1.0).contains(&a),
            "must be in [0, 1)",
        )
    }

    /// Temperatures over `walk`, their maximum and periodic steady state, the minutes until
    /// the winding limit, and the energy terms.
    ///
    /// # Errors
    /// [`MotorError::Invalid`] naming the field for a bad model or walk (`walk` ≤ 0 or NaN,
    /// `stride_period` ≤ 0, empty or non-finite `currents`, `ambient_temperature` not below the
    /// winding limit, …).
    pub fn walk(&self, walk: &Walk) -> Result<WalkOutcome, MotorError> {
        self.validate()?;
        let strides = check_walk(self, walk)?;
        let maps = StrideMaps::new(self, walk);
        let amb = walk.ambient_temperature;
        let mut x = initial_rise(walk);
        let every = strides.div_ceil(walk.max_points.max(1)).max(1);
        let mut run = Run::new(x);
        let mut series = vec![point(0.0, x, x[0], amb)];
        let mut block_max = x[0];
        let mut limit_at = None;
        let limit = self.max_winding_temperature - amb;
        for s in 0..strides {
            let (end, stride_max, crossing) = maps.stride(x, &mut run, limit);
            if limit_at.is_none() {
                limit_at = crossing
                    .map(|k| (s as f64 + (k + 1) as f64 / maps.n as f64) * walk.stride_period);
            }
            x = end;
            block_max = block_max.max(stride_max);
            if (s + 1) % every == 0 || s + 1 == strides {
                series.push(point(
                    (s + 1) as f64 * walk.stride_period,
                    x,
                    block_max,
                    amb,
                ));
                block_max = x[0];
            }
        }
        let steady = maps.fixed_point().map(|x0| maps.orbit(x0, amb));
        let minutes_to_limit = match limit_at {
            Some(t) => Some(t / 60.0),
            None => self.time_beyond_walk(&maps, x, strides, walk, steady.as_ref()),
        };
        Ok(WalkOutcome {
            walk_min: strides as f64 * walk.stride_period / 60.0,
            strides,
            series,
            winding_max_c: to_c(run.max[0] + amb),
            housing_max_c: to_c(run.max[1] + amb),
            winding_final_c: to_c(x[0] + amb),
            housing_final_c: to_c(x[1] + amb),
            limit_c: to_c(self.max_winding_temperature),
            minutes_to_limit,
            steady,
            energy: run.energy(self, initial_rise(walk), x),
        })
    }

    /// The hottest winding temperature over `walk` (°C): the same value as
    /// [`ThermalModel::walk`]'s `winding_max_c`, found without following every sample
    /// (`limbkit.thermal.walk_peak`).
    ///
    /// From ambient, the walk's stride-start states only rise: each sample's map
    /// x ↦ e^{Ah}x + g has a non-negative matrix (A is a Metzler matrix: its off-diagonal
    /// conductances are positive) and g ≥ 0 (losses are not negative), so the maps are monotone
    /// and x₁ ≥ x₀ = 0 carries over to every stride. The hottest sample of the walk is then in
    /// its last stride, reached after `strides − 1` applications of the composed stride map.
    /// A walk that starts away from ambient is followed sample by sample.
    ///
    /// # Errors
    /// As [`ThermalModel::walk`].
    pub fn walk_peak(&self, walk: &Walk) -> Result<f64, MotorError> {
        self.validate()?;
        let strides = check_walk(self, walk)?;
        let x0 = initial_rise(walk);
        if x0 != [0.0, 0.0] || walk.extra_loss < 0.0 {
            return self.walk(walk).map(|o| o.winding_max_c);
        }
        let maps = StrideMaps::new(self, walk);
        let (mm, v) = maps.composed();
        let mut x = x0;
        for _ in 1..strides {
            let p = apply(&mm, x);
            x = [p[0] + v[0], p[1] + v[1]];
        }
        let (top, _) = maps.stride_top(x);
        Ok(to_c(top + walk.ambient_temperature))
    }

    /// Walks on past the walk's end until the limit is reached, when the periodic state (or a
    /// runaway) says it will be; `None` when the periodic state stays below the limit.
    fn time_beyond_walk(
        &self,
        maps: &StrideMaps,
        mut x: [f64; 2],
        walked: usize,
        walk: &Walk,
        steady: Option<&PeriodicState>,
    ) -> Option<f64> {
        if let Some(s) = steady {
            if s.winding_max_c < to_c(self.max_winding_temperature) {
                return None;
            }
        }
        let limit = self.max_winding_temperature - walk.ambient_temperature;
        let mut run = Run::new(x);
        // The crossing is geometric in the distance to the periodic state; 10⁶ strides cover
        // any margin above rounding (the limit is then reported at that time).
        for s in walked..walked + BEYOND_WALK_STRIDES {
            let (end, _, crossing) = maps.stride(x, &mut run, limit);
            if let Some(k) = crossing {
                let t = (s as f64 + (k + 1) as f64 / maps.n as f64) * walk.stride_period;
                return Some(t / 60.0);
            }
            x = end;
        }
        Some((walked + BEYOND_WALK_STRIDES) as f64 * walk.stride_period / 60.0)
    }

    /// The periodic state found by walking stride after stride from the walk's start until no
    /// temperature changes by more than `tolerance_k` from one stride to the next (the
    /// cross-check of the exact fixed point in [`WalkOutcome::steady`]); `None` if that does
    /// not happen within `max_strides`.
    ///
    /// # Errors
    /// As [`ThermalModel::walk`].
    pub fn periodic_state_by_iteration(
        &self,
        walk: &Walk,
        tolerance_k: f64,
        max_strides: usize,
    ) -> Result<Option<PeriodicState>, MotorError> {
        self.validate()?;
        check_walk(self, walk)?;
        require(
            "tolerance",
            tolerance_k,
            "K",
            tolerance_k > 0.0,
            "must be positive",
        )?;
        let maps = StrideMaps::new(self, walk);
        let mut x = initial_rise(walk);
        let mut run = Run::new(x);
        for _ in 0..max_strides {
            let (end, _, _) = maps.stride(x, &mut run, f64::INFINITY);
            let change = (end[0] - x[0]).abs().max((end[1] - x[1]).abs());
            x = end;
            if change < tolerance_k {
                return Ok(Some(maps.orbit(x, walk.ambient_temperature)));
            }
        }
        Ok(None)
    }

    /// The closed-form steady state with the stride-average loss:
    /// `θ_w = P̄·(R_wh + R_ha)`, `θ_h = P̄·R_ha`, with `P̄ = mean(i²)·R(T_w) + P_extra` solved
    /// together with `T_w` (linear in it). Exact for the stride-mean temperatures when
    /// `α = 0`; with `α > 0` it ignores the correlation of `i²` with the winding's ripple.
    /// `None` if the loss outgrows the conduction (runaway).
    ///
    /// # Errors
    /// As [`ThermalModel::walk`].
    pub fn average_loss_steady_state(
        &self,
        walk: &Walk,
    ) -> Result<Option<AverageSteadyState>, MotorError> {
        self.validate()?;
        check_walk(self, walk)?;
        let n = walk.currents.len() as f64;
        let i2 = walk.currents.iter().map(|i| i * i).sum::<f64>() / n;
        let amb = walk.ambient_temperature;
        let r_amb = self.resistance_at(amb);
        let r_sum =
            self.thermal_resistance_winding_housing + self.thermal_resistance_housing_ambient;
        let gain = i2 * self.terminal_resistance * self.temperature_coefficient;
        let denom = 1.0 - gain * r_sum;
        if denom <= 0.0 {
            return Ok(None);
        }
        let theta_w = (i2 * r_amb + walk.extra_loss) * r_sum / denom;
        let p = i2 * r_amb + walk.extra_loss + gain * theta_w;
        Ok(Some(AverageSteadyState {
            winding_c: to_c(amb + theta_w),
            housing_c: to_c(amb + p * self.thermal_resistance_housing_ambient),
        }))
    }

    /// Winding resistance at temperature `t` (K): `R25·(1 + α·(t − 25 °C))` (Ω).
    pub fn resistance_at(&self, t: f64) -> f64 {
        self.terminal_resistance * (1.0 + self.temperature_coefficient * (t - DATASHEET_AMBIENT_K))
    }
}

fn to_c(k: f64) -> f64 {
    k - CELSIUS_ZERO_K
}

fn point(t: f64, x: [f64; 2], winding_max: f64, amb: f64) -> ThermalPoint {
    ThermalPoint {
        time_s: t,
        winding_c: to_c(x[0] + amb),
        housing_c: to_c(x[1] + amb),
        winding_max_c: to_c(winding_max + amb),
    }
}

fn require(field: &str, v: f64, unit: &str, ok: bool, reason: &str) -> Result<(), MotorError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(InvalidInput::new(field, format!("{v} {unit}"), reason).into())
    }
}

/// Validates a walk against a model; returns the number of strides.
fn check_walk(model: &ThermalModel, w: &Walk) -> Result<usize, MotorError> {
    require(
        "walk",
        w.duration,
        "s",
        w.duration > 0.0,
        "a walk must last a positive time",
    )?;
    require(
        "stride_period",
        w.stride_period,
        "s",
        w.stride_period > 0.0,
        "must be positive",
    )?;
    if w.currents.is_empty() {
        return Err(InvalidInput::new(
            "currents",
            "[]",
            "a stride needs at least one current sample",
        )
        .into());
    }
    if let Some((k, i)) = w.currents.iter().enumerate().find(|(_, i)| !i.is_finite()) {
        return Err(InvalidInput::new(
            format!("currents[{k}]"),
            format!("{i} A"),
            "must be finite",
        )
        .into());
    }
    require(
        "extra_loss",
        w.extra_loss,
        "W",
        w.extra_loss >= 0.0,
        "must be zero or positive",
    )?;
    let amb = w.ambient_temperature;
    require(
        "ambient_temperature",
        amb,
        "K",
        amb > 0.0 && amb < model.max_winding_temperature,
        "must be above 0 K and below the maximum winding temperature",
    )?;
    if let Some(t0) = w.initial_temperature {
        for (k, t) in t0.iter().enumerate() {
            require(
                &format!("initial_temperature[{k}]"),
                *t,
                "K",
                *t > 0.0,
                "must be above 0 K",
            )?;
        }
    }
    if w.max_points == 0 {
        return Err(InvalidInput::new("max_points", 0, "at least one point").into());
    }
    let strides = (w.duration / w.stride_period).ceil();
    if strides * w.currents.len() as f64 > MAX_WALK_SAMPLES as f64 {
        return Err(InvalidInput::new(
            "walk",
            format!("{} s", w.duration),
            format!(
                "{strides} strides of {} samples exceed {MAX_WALK_SAMPLES} samples",
                w.currents.len()
            ),
        )
        .into());
    }
    Ok(strides as usize)
}

fn initial_rise(w: &Walk) -> [f64; 2] {
    let t0 = w.initial_temperature.unwrap_or([w.ambient_temperature; 2]);
    [t0[0] - w.ambient_temperature, t0[1] - w.ambient_temperature]
}

type M2 = [[f64; 2]; 2];

fn mul(a: &M2, b: &M2) -> M2 {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

fn apply(a: &M2, x: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * x[0] + a[0][1] * x[1],
        a[1][0] * x[0] + a[1][1] * x[1],
    ]
}

/// `f(A)` of a 2×2 matrix with real distinct eigenvalues by Sylvester's formula, for the three
/// functions the exact step needs: `e^{λh}`, `φ1 = (e^{λh} − 1)/λ`, `φ2 = (e^{λh} − 1 − λh)/λ²`.
fn matrix_functions(a: &M2, h: f64) -> [M2; 3] {
    let tr = a[0][0] + a[1][1];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let disc = ((a[0][0] - a[1][1]).powi(2) + 4.0 * a[0][1] * a[1][0]).sqrt();
    // Roots of λ² − tr·λ + det without cancellation.
    let q = 0.5 * (tr + if tr >= 0.0 { disc } else { -disc });
    let (l1, l2) = (q, if q != 0.0 { det / q } else { 0.0 });
    let f = |l: f64| {
        let z = l * h;
        let e = z.exp();
        let (p1, p2) = if z.abs() < 1e-4 {
            (
                h * (1.0 + z / 2.0 + z * z / 6.0),
                h * h * (0.5 + z / 6.0 + z * z / 24.0),
            )
        } else {
            let em1 = z.exp_m1();
            (em1 / l, (em1 - z) / (l * l))
        };
        [e, p1, p2]
    };
    let (f1, f2) = (f(l1), f(l2));
    let d = l1 - l2;
    let shift = |l: f64| [[a[0][0] - l, a[0][1]], [a[1][0], a[1][1] - l]];
    let (s2, s1) = (shift(l2), shift(l1));
    let mut out = [[[0.0; 2]; 2]; 3];
    for (k, o) in out.iter_mut().enumerate() {
        for r in 0..2 {
            for c in 0..2 {
                o[r][c] = (f1[k] * s2[r][c] - f2[k] * s1[r][c]) / d;
            }
        }
    }
    out
}

/// One sample interval's exact affine step and its integrals.
struct Step {
    phi: M2,
    gamma: M2,
    g: [f64; 2],
    q: [f64; 2],
    i2: f64,
}

/// The `N` interval maps of one stride, computed once.
struct StrideMaps {
    steps: Vec<Step>,
    n: usize,
    h: f64,
    r_amb: f64,
    r_gain: f64,
    extra: f64,
    r_ha: f64,
}

impl StrideMaps {
    fn new(m: &ThermalModel, w: &Walk) -> Self {
        let n = w.currents.len();
        let h = w.stride_period / n as f64;
        let (cw, ch) = (m.heat_capacity_winding, m.heat_capacity_housing);
        let (gwh, gha) = (
            1.0 / m.thermal_resistance_winding_housing,
            1.0 / m.thermal_resistance_housing_ambient,
        );
        let r_amb = m.resistance_at(w.ambient_temperature);
        let r_gain = m.terminal_resistance * m.temperature_coefficient;
        let mut cache: Vec<(f64, usize)> = Vec::new();
        let mut steps: Vec<Step> = Vec::with_capacity(n);
        for &i in &w.currents {
            let i2 = i * i;
            if let Some(&(_, k)) = cache.iter().find(|(v, _)| *v == i2) {
                let s = &steps[k];
                let step = Step {
                    phi: s.phi,
                    gamma: s.gamma,
                    g: s.g,
                    q: s.q,
                    i2,
                };
                steps.push(step);
                continue;
            }
            let a = [
                [(i2 * r_gain - gwh) / cw, gwh / cw],
                [gwh / ch, -(gwh + gha) / ch],
            ];
            let b = [(i2 * r_amb + w.extra_loss) / cw, 0.0];
            let [phi, gamma, psi] = matrix_functions(&a, h);
            let step = Step {
                phi,
                gamma,
                g: apply(&gamma, b),
                q: apply(&psi, b),
                i2,
            };
            if cache.len() < 64 {
                cache.push((i2, steps.len()));
            }
            steps.push(step);
        }
        StrideMaps {
            steps,
            n,
            h,
            r_amb,
            r_gain,
            extra: w.extra_loss,
            r_ha: 1.0 / gha,
        }
    }

    /// One stride from `x`: its end state, the winding's highest rise, and the first sample
    /// index whose end reaches `limit` (rise), accumulating integrals into `run`.
    fn stride(&self, mut x: [f64; 2], run: &mut Run, limit: f64) -> ([f64; 2], f64, Option<usize>) {
        let mut top = x[0];
        let mut crossing = None;
        for (k, s) in self.steps.iter().enumerate() {
            let int = apply(&s.gamma, x);
            let iw = int[0] + s.q[0];
            let ih = int[1] + s.q[1];
            run.copper += s.i2 * (self.r_amb * self.h + self.r_gain * iw);
            run.extra += self.extra * self.h;
            run.ambient += ih / self.r_ha;
            run.integral[0] += iw;
            run.integral[1] += ih;
            let p = apply(&s.phi, x);
            x = [p[0] + s.g[0], p[1] + s.g[1]];
            top = top.max(x[0]);
            run.max[0] = run.max[0].max(x[0]);
            run.max[1] = run.max[1].max(x[1]);
            if crossing.is_none() && x[0] >= limit {
                crossing = Some(k);
            }
        }
        (x, top, crossing)
    }

    /// The composed stride map `x ↦ Mx + m` (rises above ambient, K).
    fn composed(&self) -> (M2, [f64; 2]) {
        let mut mm: M2 = [[1.0, 0.0], [0.0, 1.0]];
        let mut v = [0.0; 2];
        for s in &self.steps {
            mm = mul(&s.phi, &mm);
            let p = apply(&s.phi, v);
            v = [p[0] + s.g[0], p[1] + s.g[1]];
        }
        (mm, v)
    }

    /// The winding's highest rise over one stride from `x` (K), and the stride's end.
    fn stride_top(&self, mut x: [f64; 2]) -> (f64, [f64; 2]) {
        let mut top = x[0];
        for s in &self.steps {
            let p = apply(&s.phi, x);
            x = [p[0] + s.g[0], p[1] + s.g[1]];
            top = top.max(x[0]);
        }
        (top, x)
    }

    /// Fixed point of the composed stride map `x ↦ Mx + m`, if the map contracts.
    fn fixed_point(&self) -> Option<[f64; 2]> {
        let (mm, v) = self.composed();
        // Spectral radius < 1: the stride map contracts to one periodic state.
        let tr = mm[0][0] + mm[1][1];
        let det = mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0];
        let disc = (tr * tr - 4.0 * det).max(0.0).sqrt();
        let rho = (0.5 * (tr.abs() + disc)).max(det.abs().sqrt());
        if rho.is_nan() || rho >= 1.0 {
            return None;
        }
        let a = [[1.0 - mm[0][0], -mm[0][1]], [-mm[1][0], 1.0 - mm[1][1]]];
        let d = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        Some([
            (a[1][1] * v[0] - a[0][1] * v[1]) / d,
            (a[0][0] * v[1] - a[1][0] * v[0]) / d,
        ])
    }

    /// The periodic state from its start `x0`.
    fn orbit(&self, x0: [f64; 2], amb: f64) -> PeriodicState {
        let mut run = Run::new(x0);
        let mut x = x0;
        let mut lo = x0[0];
        for s in &self.steps {
            let p = apply(&s.phi, x);
            x = [p[0] + s.g[0], p[1] + s.g[1]];
            lo = lo.min(x[0]);
        }
        let (_, _, _) = self.stride(x0, &mut run, f64::INFINITY);
        let period = self.h * self.n as f64;
        PeriodicState {
            winding_max_c: to_c(run.max[0] + amb),
            winding_min_c: to_c(lo + amb),
            winding_mean_c: to_c(run.integral[0] / period + amb),
            housing_mean_c: to_c(run.integral[1] / period + amb),
            winding_start_c: to_c(x0[0] + amb),
            housing_start_c: to_c(x0[1] + amb),
        }
    }
}

/// Running integrals and maxima of a walk (rises above ambient).
struct Run {
    copper: f64,
    extra: f64,
    ambient: f64,
    integral: [f64; 2],
    max: [f64; 2],
}

impl Run {
    fn new(x: [f64; 2]) -> Self {
        Run {
            copper: 0.0,
            extra: 0.0,
            ambient: 0.0,
            integral: [0.0; 2],
            max: x,
        }
    }

    fn energy(&self, m: &ThermalModel, x0: [f64; 2], x: [f64; 2]) -> ThermalEnergy {
        ThermalEnergy {
            copper_j: self.copper,
            extra_j: self.extra,
            to_ambient_j: self.ambient,
            stored_winding_j: m.heat_capacity_winding * (x[0] - x0[0]),
            stored_housing_j: m.heat_capacity_housing * (x[1] - x0[1]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> ThermalModel {
        ThermalModel {
            heat_capacity_winding: 4.0,
            heat_capacity_housing: 60.0,
            thermal_resistance_winding_housing: 1.5,
            thermal_resistance_housing_ambient: 4.0,
            terminal_resistance: 0.3,
            max_winding_temperature: 428.15,
            temperature_coefficient: COPPER_TEMPERATURE_COEFFICIENT,
            capacities: CapacitySource::Given,
        }
    }

    #[test]
    fn walk_peak_is_the_walks_hottest_sample() {
        // A stride of currents with a peak early on, walked long enough to heat up, cool, or
        // run away: the peak from the composed map equals the sample-by-sample walk's.
        let m = model();
        for (scale, minutes, extra) in [(1.0, 10.0, 0.0), (3.0, 2.0, 0.5), (12.0, 30.0, 2.0)] {
            let currents: Vec<f64> = (0..157)
                .map(|k| scale * (1.0 + 4.0 * (-(k as f64 - 20.0).powi(2) / 50.0).exp()))
                .collect();
            let mut w = Walk::new(minutes * 60.0, 1.07, currents);
            w.extra_loss = extra;
            let full = m.walk(&w).unwrap().winding_max_c;
            let fast = m.walk_peak(&w).unwrap();
            assert!(
                (full - fast).abs() < 1e-9 * full.abs().max(1.0),
                "{full} {fast}"
            );
        }
        // Started hot, the walk cools: the peak is the start, and both agree.
        let mut w = Walk::new(600.0, 1.0, vec![1.0; 50]);
        w.initial_temperature = Some([400.0, 350.0]);
        assert_eq!(m.walk(&w).unwrap().winding_max_c, m.walk_peak(&w).unwrap());
    }

    #[test]
    fn matrix_exponential_of_a_diagonal_matrix() {
        // e^{diag(−1, −3)·0.5} = diag(e^{−0.5}, e^{−1.5}); φ1 = (e^{λh} − 1)/λ.
        let [e, p1, _] = matrix_functions(&[[-1.0, 1e-300], [1e-300, -3.0]], 0.5);
        assert!((e[0][0] - (-0.5f64).exp()).abs() < 1e-14);
        assert!((e[1][1] - (-1.5f64).exp()).abs() < 1e-14);
        assert!((p1[1][1] - ((-1.5f64).exp() - 1.0) / -3.0).abs() < 1e-14);
    }
}
