//! `knee study --out DIR`'s OpenSim storage files ([`crate::report::sto`]) of the designed
//! knee's drive over one gait cycle, time = phase × cycle time: `angles.sto` (`knee_angle`, the
//! linkage's, `knee_angle_target`, `crank_angle` unwrapped; rad, `inDegrees=no`),
//! `torques.sto` (`knee_moment`, the moment the drive applies, flexion +, and `motor_torque`;
//! N·m) and `motors.sto` (`motor_speed` rad/s and, when the motor's Kt and R are known,
//! `motor_current` A, `motor_voltage` V, `motor_power` W).

use super::KneeOutcome;
use super::drive::CycleRow;
use crate::report::OutputSet;
use crate::report::sto::Storage;
use crate::study::error::Error;

/// One optional value of a cycle row.
type Pick = fn(&CycleRow) -> Option<f64>;

impl KneeOutcome {
    /// Adds `angles.sto`, `torques.sto` and `motors.sto` to `set` (nothing if the drive did
    /// not follow the gait: no cycle).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a value the storage format refuses; [`Error::Output`] for a name
    /// already in `set`.
    pub fn add_sto(&self, set: &mut OutputSet) -> Result<(), Error> {
        let cycle = &self.drive.cycle;
        if cycle.is_empty() {
            return Ok(());
        }
        let col = |f: &dyn Fn(&CycleRow) -> f64| cycle.iter().map(f).collect();
        let t: Vec<f64> = col(&|r| r.phase_pct / 100.0 * self.gait.cycle_time_s);
        let angles = Storage::new("limbkit knee study: designed knee angles", t.clone())
            .column("knee_angle", col(&|r| r.knee_deg.to_radians()))
            .column(
                "knee_angle_target",
                col(&|r| r.knee_target_deg.to_radians()),
            )
            .column("crank_angle", col(&|r| r.crank_rad));
        let torques = Storage::new("limbkit knee study: designed knee torques", t.clone())
            .column("knee_moment", col(&|r| r.knee_moment_nm))
            .column("motor_torque", col(&|r| r.motor_torque_nm));
        let mut motors = Storage::new("limbkit knee study: motor signals", t).column(
            "motor_speed",
            col(&|r| r.motor_rpm * std::f64::consts::TAU / 60.0),
        );
        let electrical: [(&str, Pick); 3] = [
            ("motor_current", |r| r.current_a),
            ("motor_voltage", |r| r.voltage_v),
            ("motor_power", |r| r.electrical_power_w),
        ];
        for (name, pick) in electrical {
            if let Some(v) = cycle.iter().map(pick).collect::<Option<Vec<f64>>>() {
                motors = motors.column(name, v);
            }
        }
        set.add("angles.sto", angles.to_text()?)?;
        set.add("torques.sto", torques.to_text()?)?;
        set.add("motors.sto", motors.to_text()?)?;
        Ok(())
    }
}
