//! From a leg study file to a [`LegCase`] ([`LegStudy::prepare`]): the chain model, the
//! gait-cycle trajectory (seed001.fig2 preset or normative gait), the Table 5 motor with its
//! overrides (seed001.table5), the drives and simulation settings, the infill tables
//! (seed001.table3, seed001.table4), the optimisation's limits and the battery (seed001.table7),
//! each checked, in that order (the first bad value is the one reported).

use std::collections::BTreeMap;

use super::case::{Design, DriveMotor, LegCase};
use super::spec::{
    ControllerSpec, GearboxSpec, LegBatterySpec, LegStudy, MaterialsSpec, MotorSpec, OptimizeSpec,
    SimulationSpec, TrajectorySpec,
};
use crate::actuator::{Battery, DcMotor, DriveSpec, Gearbox, Grid, PidGains, SimSettings};
use crate::chain::{Chain, ModelSource};
use crate::error::InvalidInput;
use crate::gait::Joint;
use crate::materials::{InfillMassTable, StiffnessTable};
use crate::study::error::Error;
use crate::trajectory::Trajectory;

fn invalid(field: &str, value: impl ToString, reason: &str) -> Error {
    InvalidInput::new(field, value, reason).into()
}

/// The text of `path`, a file the study names ([`LegStudy::files`]).
fn file_text<'a>(files: &'a BTreeMap<String, String>, path: &str) -> Result<&'a String, Error> {
    files
        .get(path)
        .ok_or_else(|| invalid("file", path, "was not read (internal: pass its text)"))
}

impl LegStudy {
    /// Builds the case. `files` maps each path of [`LegStudy::files`] to its text.
    ///
    /// # Errors
    /// [`Error::Invalid`] for out-of-range values (wrong number of per-joint entries, unknown
    /// trajectory kind, non-positive cycle time, …), [`Error::Actuator`] for an invalid motor,
    /// gearbox, controller or setting, [`Error::Chain`] for a bad model, [`Error::Materials`]
    /// for a bad table or a design not in it.
    pub fn prepare(&self, files: &BTreeMap<String, String>) -> Result<LegCase, Error> {
        let chain = chain_for(&self.model, files)?;
        check_chain(&chain, &self.model)?;
        let n = chain.dof();
        let (trajectory, trajectory_label) = trajectory_for(&self.trajectory, n)?;
        let (motor, motor_label) = motor_for(&self.motor)?;
        let gearbox = gearbox_for(&self.gearbox)?;
        let drives = drives_for(&self.controller, motor, gearbox, n)?;
        let settings = settings_for(&self.simulation, &self.controller, &trajectory)?;
        let (masses, stiffness) = tables_for(&self.materials, files)?;
        let design = Design {
            infill_pct: self.design.infill,
            pattern: self.design.pattern.clone(),
        };
        check_optimize(&self.optimize, &masses, n)?;
        let drive_motors = drive_motors_for(&self.optimize, &self.motor, &motor, &motor_label);
        let battery = battery_for(&self.battery)?;
        let case = LegCase {
            chain,
            trajectory,
            trajectory_label,
            motor_label,
            drives,
            per_joint_gains: self.controller.joint.is_some(),
            coupled_gains: coupled_gains_for(&self.controller, n)?,
            coupled_gain_factor: self.controller.coupled_gain_factor,
            settings,
            mode: self.simulation.mode,
            masses,
            stiffness,
            design,
            optimize: self.optimize.clone(),
            pareto: self.pareto.clone(),
            battery,
            battery_efficiency: self.battery.efficiency.si(),
            steps_per_cycle: self.battery.steps_per_cycle,
            drive_motors,
        };
        case.masses_of(&case.design)?;
        Ok(case)
    }
}

/// The chain model `model` names ([`ModelSource`]: `builtin:NAME`, a `.urdf` file with
/// [`crate::chain::URDF_DEFAULT_GRAVITY`], or a `.toml` DH model), the files' text from `files`.
fn chain_for(model: &str, files: &BTreeMap<String, String>) -> Result<Chain, Error> {
    let source: ModelSource = model.parse()?;
    let text = match source.path() {
        Some(_) => Some(file_text(files, model)?.as_str()),
        None => None,
    };
    Ok(source.load(text, None)?)
}

/// The chain has 3 joints (Table 3's m1 on link 1, m3 on links 2 and 3) and a positive mass on
/// every link (the designs scale it).
fn check_chain(chain: &Chain, model: &str) -> Result<(), Error> {
    let n = chain.dof();
    if n != 3 {
        return Err(invalid(
            "model",
            model,
            &format!(
                "the leg study maps Table 3's m1 and m3 onto a 3-joint chain (link 1; links 2 and 3); this model has {n} joints"
            ),
        ));
    }
    for i in 0..n {
        let m = chain.link_inertial(i).map_or(0.0, |l| l.mass);
        if m.is_nan() || m <= 0.0 {
            return Err(invalid(
                &format!("model link {}", i + 1),
                format!("{m} kg"),
                "every link needs a positive mass to be scaled to the designs' masses",
            ));
        }
    }
    Ok(())
}

/// `[trajectory]` for an `n`-joint chain, and how it was made (for reports).
fn trajectory_for(t: &TrajectorySpec, n: usize) -> Result<(Trajectory, String), Error> {
    let c = t.cycle_time.si();
    if !(c.is_finite() && c > 0.0) {
        return Err(invalid(
            "trajectory.cycle_time",
            t.cycle_time,
            "must be a positive duration (one gait cycle, e.g. \"2.52 s\")",
        ));
    }
    match t.kind.as_str() {
        "seed001" => seed001_trajectory(t, n),
        "gait" => gait_trajectory(t),
        other => Err(invalid(
            "trajectory.kind",
            other,
            "expected \"seed001\" or \"gait\"",
        )),
    }
}

/// `kind = "seed001"`: each joint rest-to-rest min → max → min by two quintics (seed001.eq22,
/// seed001.eq23), turning points Table 2's unless given (seed001.table2, seed001.fig2).
fn seed001_trajectory(t: &TrajectorySpec, n: usize) -> Result<(Trajectory, String), Error> {
    let lo = t
        .theta_min
        .as_ref()
        .map_or(crate::trajectory::SEED001_THETA_MIN.to_vec(), |v| {
            v.iter().map(|a| a.si()).collect()
        });
    let hi = t
        .theta_max
        .as_ref()
        .map_or(crate::trajectory::SEED001_THETA_MAX.to_vec(), |v| {
            v.iter().map(|a| a.si()).collect()
        });
    if lo.len() != n || hi.len() != n {
        return Err(invalid(
            "trajectory.theta_min/theta_max",
            format!("{} and {} entries", lo.len(), hi.len()),
            &format!("need one angle per joint ({n})"),
        ));
    }
    let label = format!(
        "seed 001 preset: each joint rest-to-rest min → max → min by two quintics over {} s",
        t.cycle_time.si()
    );
    Ok((
        Trajectory::seed001_preset(&lo, &hi, t.cycle_time.si())?,
        label,
    ))
}

/// `kind = "gait"`: the Schwartz 2008 knee and ankle mean curves of `group` on joints 1 and 2,
/// joint 3 at 0, as a periodic quintic spline over the cycle time.
fn gait_trajectory(t: &TrajectorySpec) -> Result<(Trajectory, String), Error> {
    let group = t.group.as_deref().unwrap_or("Free");
    let table = crate::gait::builtin::schwartz2008()?;
    let curve = |j: Joint| {
        table.curve(group, j).ok_or_else(|| {
            invalid(
                "trajectory.group",
                group,
                &format!(
                    "no such group in the Schwartz 2008 table (groups: {})",
                    table.groups().join(", ")
                ),
            )
        })
    };
    let (knee, ankle) = (curve(Joint::Knee)?, curve(Joint::Ankle)?);
    // Drop a closing 100 % sample: the periodic spline closes the cycle itself.
    let m = if table.pct.last() == Some(&100.0) {
        table.pct.len() - 1
    } else {
        table.pct.len()
    };
    let angles = vec![
        knee.mean[..m].to_vec(),
        ankle.mean[..m].to_vec(),
        vec![0.0; m],
    ];
    let label = format!(
        "gait: Schwartz 2008 '{group}' knee (joint 1) and ankle (joint 2) mean curves, joint 3 at 0, periodic quintic spline over {} s",
        t.cycle_time.si()
    );
    Ok((
        Trajectory::from_gait_cycle(&table.pct[..m], &angles, t.cycle_time.si())?,
        label,
    ))
}

/// `[motor]`: the preset (seed001.table5) with the overrides given, checked, and its label
/// (preset, reading of La, overridden fields).
fn motor_for(m: &MotorSpec) -> Result<(DcMotor, String), Error> {
    let (mut motor, base) = named_motor(&m.preset)?;
    let mut overrides = Vec::new();
    macro_rules! over {
        ($field:ident, $target:ident, $name:literal) => {
            if let Some(v) = m.$field {
                motor.$target = v.si();
                overrides.push($name);
            }
        };
    }
    over!(rotor_inertia, rotor_inertia_kg_m2, "rotor_inertia");
    over!(resistance, resistance_ohm, "resistance");
    over!(inductance, inductance_h, "inductance");
    over!(
        torque_constant,
        torque_constant_n_m_per_a,
        "torque_constant"
    );
    over!(
        back_emf_constant,
        back_emf_constant_v_s_per_rad,
        "back_emf_constant"
    );
    over!(supply_voltage, supply_voltage_v, "supply_voltage");
    if let Some(t) = m.continuous_torque {
        motor.continuous_torque_n_m = Some(t.si());
    }
    if let Some(t) = m.peak_torque {
        motor.peak_torque_n_m = Some(t.si());
    }
    motor.validate("motor")?;
    let label = format!(
        "{}{}",
        base,
        if overrides.is_empty() {
            String::new()
        } else {
            format!("; overridden: {}", overrides.join(", "))
        }
    );
    Ok((motor, label))
}

/// A motor by name: a preset of [`crate::actuator::MOTOR_PRESETS`] (seed001.table5), else a
/// catalog motor ([`crate::actuator::catalog::by_name`], [`DcMotor::from_catalog`]); and its
/// label for reports.
///
/// # Errors
/// [`Error::Invalid`] for the field `motor.preset` naming neither (listing both);
/// [`Error::Motor`] for a catalog motor whose datasheet lacks a value the model needs.
pub(crate) fn named_motor(name: &str) -> Result<(DcMotor, String), Error> {
    let label = match name {
        "ege_kucuk_2023" => "ege_kucuk_2023 (Table 5, La read as 0.121 mH, Ke = Kt = 29.3e-3 SI)",
        "ege_kucuk_2023_printed" => {
            "ege_kucuk_2023_printed (Table 5 as printed: La = 0.121 H, Kb = 11.8e-3 ≠ Km; energy not conserved)"
        }
        "ege_kucuk_2023_printed_kb" => {
            "ege_kucuk_2023_printed_kb (Table 5, La read as 0.121 mH, printed Kb = 11.8e-3 ≠ Km; energy not conserved)"
        }
        _ => "",
    };
    if !label.is_empty() {
        return Ok((DcMotor::preset(name)?, label.to_string()));
    }
    match crate::actuator::catalog::by_name(name) {
        Ok(spec) => {
            let motor = DcMotor::from_catalog(&spec)?;
            Ok((motor, format!("{} (catalog: {})", spec.id, spec.name)))
        }
        Err(crate::actuator::catalog::MotorError::UnknownMotor { known, .. }) => Err(invalid(
            "motor.preset",
            name,
            &format!(
                "expected a preset ({}) or a catalog motor ({known})",
                crate::actuator::MOTOR_PRESETS.join(", ")
            ),
        )),
        Err(e) => Err(e.into()),
    }
}

/// `[gearbox]`, checked.
fn gearbox_for(g: &GearboxSpec) -> Result<Gearbox, Error> {
    let gearbox = Gearbox {
        ratio: g.ratio,
        efficiency: g.efficiency.si(),
    };
    gearbox.validate("gearbox")?;
    Ok(gearbox)
}

/// One drive per joint: `motor` and `gearbox` with the `[controller]` gains (per joint if
/// given), each checked; the coupled mode's gain factor checked too.
fn drives_for(
    c: &ControllerSpec,
    motor: DcMotor,
    gearbox: Gearbox,
    n: usize,
) -> Result<Vec<DriveSpec>, Error> {
    let gains: Vec<PidGains> = match &c.joint {
        Some(js) => {
            if js.len() != n {
                return Err(invalid(
                    "controller.joint",
                    js.len(),
                    &format!("give one [[controller.joint]] per joint ({n})"),
                ));
            }
            js.iter().map(|g| PidGains::new(g.kp, g.ki, g.kd)).collect()
        }
        None => vec![PidGains::new(c.kp, c.ki, c.kd); n],
    };
    let drives: Vec<DriveSpec> = gains
        .iter()
        .map(|&gains| DriveSpec {
            motor,
            gearbox,
            gains,
        })
        .collect();
    for (j, d) in drives.iter().enumerate() {
        d.validate(&format!("joint {}", j + 1))?;
    }
    if !(c.coupled_gain_factor.is_finite() && c.coupled_gain_factor > 0.0) {
        return Err(invalid(
            "controller.coupled_gain_factor",
            c.coupled_gain_factor,
            "must be positive",
        ));
    }
    Ok(drives)
}

/// `[[controller.coupled_joint]]`: one valid gain set per joint, if given.
fn coupled_gains_for(c: &ControllerSpec, n: usize) -> Result<Option<Vec<PidGains>>, Error> {
    let Some(js) = &c.coupled_joint else {
        return Ok(None);
    };
    if js.len() != n {
        return Err(invalid(
            "controller.coupled_joint",
            js.len(),
            &format!("give one [[controller.coupled_joint]] per joint ({n})"),
        ));
    }
    let gains: Vec<PidGains> = js.iter().map(|g| PidGains::new(g.kp, g.ki, g.kd)).collect();
    for (j, g) in gains.iter().enumerate() {
        g.validate(&format!("controller.coupled_joint[{j}]"))?;
    }
    Ok(Some(gains))
}

/// `[simulation]` with the controller's feed-forward and derivative filter, checked, and
/// checked to fit the trajectory (a whole number of sample times).
fn settings_for(
    s: &SimulationSpec,
    c: &ControllerSpec,
    trajectory: &Trajectory,
) -> Result<SimSettings, Error> {
    let settings = SimSettings {
        sample_time_s: s.sample_time.si(),
        substeps: s.substeps,
        derivative_filter_s: c.derivative_filter.map(|t| t.si()),
        feedforward: c.feedforward,
        regeneration: s.regeneration,
        divergence_limit_rad: s.divergence_limit.si(),
        tracking_tolerance_rad: s.tracking_tolerance.si(),
    };
    settings.validate()?;
    Grid::new(trajectory, &settings)?;
    Ok(settings)
}

/// `[materials]`: the mass table (seed001.table3 built in) and the stiffness table
/// (seed001.table4 built in), or the CSV files named.
fn tables_for(
    m: &MaterialsSpec,
    files: &BTreeMap<String, String>,
) -> Result<(InfillMassTable, StiffnessTable), Error> {
    let masses = match m.masses.as_str() {
        "builtin:ege_kucuk_2023_table3" => InfillMassTable::ege_kucuk_2023()?,
        p if p.starts_with("builtin:") => {
            return Err(invalid(
                "materials.masses",
                p,
                "the built-in mass table is builtin:ege_kucuk_2023_table3",
            ));
        }
        p => InfillMassTable::from_csv(file_text(files, p)?, p)?,
    };
    let stiffness = match m.stiffness.as_str() {
        "builtin:ege_kucuk_2023_table4" => StiffnessTable::ege_kucuk_2023()?,
        p if p.starts_with("builtin:") => {
            return Err(invalid(
                "materials.stiffness",
                p,
                "the built-in stiffness table is builtin:ege_kucuk_2023_table4",
            ));
        }
        p => StiffnessTable::from_csv(file_text(files, p)?, p)?,
    };
    Ok((masses, stiffness))
}

/// `[optimize]`: patterns in the mass table, one positive torque limit per joint, a positive
/// deflection limit, at least one repeat, a valid PSO.
fn check_optimize(o: &OptimizeSpec, masses: &InfillMassTable, n: usize) -> Result<(), Error> {
    if o.patterns.is_empty() {
        return Err(invalid(
            "optimize.patterns",
            "[]",
            "give at least one pattern",
        ));
    }
    for p in &o.patterns {
        masses.pattern_index(p)?;
    }
    if o.torque_limit.len() != n {
        return Err(invalid(
            "optimize.torque_limit",
            o.torque_limit.len(),
            &format!("need one torque per joint ({n})"),
        ));
    }
    if let Some(i) = o
        .torque_limit
        .iter()
        .position(|t| t.si().is_nan() || t.si() <= 0.0)
    {
        return Err(invalid(
            &format!("optimize.torque_limit[{i}]"),
            o.torque_limit[i],
            "must be positive",
        ));
    }
    if o.deflection_limit.si().is_nan() || o.deflection_limit.si() <= 0.0 {
        return Err(invalid(
            "optimize.deflection_limit",
            o.deflection_limit,
            "must be positive",
        ));
    }
    let pso = o.pso()?;
    crate::limits::swarm(
        "optimize.",
        pso.particles(),
        pso.generations(),
        "optimize.repeats",
        o.repeats,
    )?;
    let drive = o.drive_pso()?;
    crate::limits::swarm(
        "optimize.drive_",
        drive.particles(),
        drive.generations(),
        "optimize.repeats",
        o.repeats,
    )?;
    Ok(())
}

/// `[optimize] motors` of the drive space, each resolved by [`named_motor`] (the one named
/// like `[motor].preset` is the study's motor `study_motor` with its overrides), with its peak
/// torque (the rating, else the stall torque `Kt Va / Ra`) and its continuous torque (required:
/// the RMS-current constraint needs it); and `[optimize] ratios`, each finite and > 0, strictly
/// increasing.
///
/// # Errors
/// [`InvalidInput`] naming `optimize.motors[i]` (unknown motor, a datasheet value the model
/// needs, no continuous torque or no-load current, a duplicate) or `optimize.ratios[i]`; kept in
/// the case and reported when the drive space is optimised (`leg simulate` does not need it).
fn drive_motors_for(
    o: &OptimizeSpec,
    m: &MotorSpec,
    study_motor: &DcMotor,
    study_label: &str,
) -> Result<Vec<DriveMotor>, InvalidInput> {
    crate::limits::in_range(
        "optimize.ratios",
        o.ratios.len() as u64,
        1,
        crate::limits::MAX_DRIVE_RATIOS as u64,
        "gear ratios",
    )?;
    for (i, r) in o.ratios.iter().enumerate() {
        if !(r.is_finite() && *r > 0.0) {
            return Err(InvalidInput::new(
                format!("optimize.ratios[{i}]"),
                r,
                "must be a positive gear ratio (motor speed / joint speed)",
            ));
        }
        if i > 0 && *r <= o.ratios[i - 1] {
            return Err(InvalidInput::new(
                format!("optimize.ratios[{i}]"),
                r,
                "the ratios must be strictly increasing",
            ));
        }
    }
    crate::limits::in_range(
        "optimize.motors",
        o.motors.len() as u64,
        1,
        crate::limits::MAX_DRIVE_MOTORS as u64,
        "motors",
    )?;
    let mut out: Vec<DriveMotor> = Vec::with_capacity(o.motors.len());
    for (i, name) in o.motors.iter().enumerate() {
        let field = format!("optimize.motors[{i}]");
        if out.iter().any(|d| &d.name == name) {
            return Err(InvalidInput::new(&field, name, "is listed twice"));
        }
        let (motor, label) = if *name == m.preset {
            (*study_motor, format!("{study_label} ([motor] table)"))
        } else {
            named_motor(name).map_err(|e| match e {
                Error::Invalid(x) => InvalidInput::new(&field, name, &x.reason),
                other => InvalidInput::new(&field, name, other.to_string()),
            })?
        };
        let Some(cont) = motor.continuous_torque_n_m else {
            return Err(InvalidInput::new(
                &field,
                name,
                format!(
                    "{name} has no continuous_torque (the RMS-current constraint needs it{})",
                    if *name == m.preset {
                        "; give [motor] continuous_torque"
                    } else {
                        ""
                    }
                ),
            ));
        };
        let no_load = if *name == m.preset && m.no_load_current.is_some() {
            m.no_load_current.map(|c| c.si())
        } else {
            crate::actuator::catalog::by_name(name)
                .ok()
                .and_then(|spec| spec.get(crate::actuator::catalog::Field::NoLoadCurrent))
        };
        let Some(no_load) = no_load else {
            return Err(InvalidInput::new(
                &field,
                name,
                format!(
                    "{name} has no no_load_current (the friction torque Kt I0 needs it{})",
                    if *name == m.preset {
                        "; give [motor] no_load_current"
                    } else {
                        ""
                    }
                ),
            ));
        };
        let stall = motor.torque_constant_n_m_per_a * motor.supply_voltage_v / motor.resistance_ohm;
        out.push(DriveMotor {
            name: name.clone(),
            label,
            peak_torque_n_m: motor.peak_torque_n_m.unwrap_or(stall),
            peak_is_stall: motor.peak_torque_n_m.is_none(),
            continuous_torque_n_m: cont,
            friction_torque_n_m: motor.torque_constant_n_m_per_a * no_load,
            motor,
        });
    }
    Ok(out)
}

/// `[battery]`: the pack (seed001.table7's arithmetic) and a positive step count per cycle.
fn battery_for(b: &LegBatterySpec) -> Result<Battery, Error> {
    let battery = Battery::new(
        b.capacity.si(),
        b.nominal_voltage.si(),
        b.usable_fraction.si(),
    )?;
    let eta = b.efficiency.si();
    if !(eta.is_finite() && eta > 0.0 && eta <= 1.0) {
        return Err(invalid(
            "battery.efficiency",
            b.efficiency,
            "must be in (0, 100 %]",
        ));
    }
    if !(b.steps_per_cycle.is_finite() && b.steps_per_cycle > 0.0) {
        return Err(invalid(
            "battery.steps_per_cycle",
            b.steps_per_cycle,
            "must be positive",
        ));
    }
    Ok(battery)
}
