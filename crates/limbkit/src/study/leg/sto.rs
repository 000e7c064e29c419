//! `leg simulate --out DIR`'s OpenSim storage files ([`crate::report::sto`]): `angles.sto`
//! (per joint `jointJ` actual, `jointJ_desired`, `jointJ_error`; rad, `inDegrees=no`),
//! `torques.sto` (`jointJ_moment`, the actuator torque at the joint `gb·η·Km·i`, and
//! `jointJ_load_moment`, the rigid-body load; N·m) and `motors.sto` (`jointJ_voltage` V,
//! `jointJ_current` A, `jointJ_power` W), one row per control instant of the trace.

use super::LegSimulation;
use crate::report::OutputSet;
use crate::report::sto::Storage;
use crate::study::error::Error;

impl LegSimulation {
    /// Adds `angles.sto`, `torques.sto` and `motors.sto` to `set` (nothing without a trace).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a value the storage format refuses (a non-finite sample of a
    /// diverged run); [`Error::Output`] for a name already in `set`.
    pub fn add_sto(&self, set: &mut OutputSet) -> Result<(), Error> {
        let Some(tr) = self.outcome.trace.as_ref() else {
            return Ok(());
        };
        let n = tr.actual_rad.len();
        let t = tr.t_s.clone();
        let mut angles = Storage::new("limbkit leg simulate: joint angles", t.clone());
        let mut torques = Storage::new("limbkit leg simulate: joint torques", t.clone());
        let mut motors = Storage::new("limbkit leg simulate: motor signals", t);
        for j in 0..n {
            let k = j + 1;
            angles = angles
                .column(format!("joint{k}"), tr.actual_rad[j].clone())
                .column(format!("joint{k}_desired"), tr.desired_rad[j].clone())
                .column(format!("joint{k}_error"), tr.error_rad[j].clone());
            torques = torques
                .column(format!("joint{k}_moment"), tr.torque_nm[j].clone())
                .column(format!("joint{k}_load_moment"), tr.load_nm[j].clone());
            motors = motors
                .column(format!("joint{k}_voltage"), tr.voltage_v[j].clone())
                .column(format!("joint{k}_current"), tr.current_a[j].clone())
                .column(format!("joint{k}_power"), tr.power_w[j].clone());
        }
        set.add("angles.sto", angles.to_text()?)?;
        set.add("torques.sto", torques.to_text()?)?;
        set.add("motors.sto", motors.to_text()?)?;
        Ok(())
    }
}
