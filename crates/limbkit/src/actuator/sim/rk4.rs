//! The motor ODE of the load-disturbance mode (seed001.fig7) and its classic fourth-order
//! Runge–Kutta substep, as the formula ([`motor_rk4`]) and as the fixed linear map it is
//! ([`Rk4Map`]); the stability of one joint's unclamped discrete PID–motor loop
//! ([`loop_spectral_radius`], seed001.fig6).

use super::settings::{DriveSpec, SimSettings};
use crate::actuator::motor::{DcMotor, Gearbox};

/// One RK4 substep of the load-disturbance motor ODE as a linear map on `x = (i, ω_m, θ_m)`:
/// `x' = Φ x + γ_v v + γ_0 τ(t) + γ_½ τ(t + h/2) + γ_1 τ(t + h)`, with `τ` the joint load.
/// Built by applying the RK4 formula to unit inputs, so it equals the formula up to round-off.
/// `θ_m` does not feed back, so Φ's third column is `(0, 0, 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4Map {
    /// Φ rows, first two columns (the third is `(0, 0, 1)`).
    pub phi: [[f64; 2]; 3],
    /// Response to the held voltage.
    pub gv: [f64; 3],
    /// Response to the load at the substep start.
    pub g0: [f64; 3],
    /// Response to the load at the midpoint (stages 2 and 3).
    pub gh: [f64; 3],
    /// Response to the load at the substep end.
    pub g1: [f64; 3],
}

/// The motor ODE right-hand side: `(di/dt, dω/dt, dθ_m/dt)` (seed001.fig7).
#[inline(always)]
fn motor_rhs(m: &DcMotor, gb: &Gearbox, x: [f64; 3], v: f64, tau: f64) -> [f64; 3] {
    [
        (v - m.resistance_ohm * x[0] - m.back_emf_constant_v_s_per_rad * x[1]) / m.inductance_h,
        (m.torque_constant_n_m_per_a * x[0] - tau / (gb.ratio * gb.efficiency))
            / m.rotor_inertia_kg_m2,
        x[1],
    ]
}

/// Classic RK4 of the motor ODE over `h` with held `v` and loads at the stage times.
#[inline(always)]
pub(crate) fn motor_rk4(
    m: &DcMotor,
    g: &Gearbox,
    x: [f64; 3],
    v: f64,
    tau: [f64; 3],
    h: f64,
) -> [f64; 3] {
    let add =
        |a: [f64; 3], b: [f64; 3], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
    let k1 = motor_rhs(m, g, x, v, tau[0]);
    let k2 = motor_rhs(m, g, add(x, k1, h / 2.0), v, tau[1]);
    let k3 = motor_rhs(m, g, add(x, k2, h / 2.0), v, tau[1]);
    let k4 = motor_rhs(m, g, add(x, k3, h), v, tau[2]);
    let mut out = x;
    for c in 0..3 {
        out[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
    }
    out
}

/// The four stage states of one RK4 substep of the motor ODE: `x`, `x + h/2 k1`,
/// `x + h/2 k2`, `x + h k3` (for the quadrature of the energy audit).
#[inline(always)]
pub(crate) fn motor_rk4_stages(
    m: &DcMotor,
    g: &Gearbox,
    x: [f64; 3],
    v: f64,
    tau: [f64; 3],
    h: f64,
) -> [[f64; 3]; 4] {
    let add =
        |a: [f64; 3], b: [f64; 3], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
    let k1 = motor_rhs(m, g, x, v, tau[0]);
    let x2 = add(x, k1, h / 2.0);
    let k2 = motor_rhs(m, g, x2, v, tau[1]);
    let x3 = add(x, k2, h / 2.0);
    let k3 = motor_rhs(m, g, x3, v, tau[1]);
    [x, x2, x3, add(x, k3, h)]
}

impl Rk4Map {
    /// The map for `drive`'s motor and gearbox over one substep `h` (s).
    pub fn new(drive: &DriveSpec, h: f64) -> Self {
        let (m, g) = (&drive.motor, &drive.gearbox);
        let z = [0.0; 3];
        let c0 = motor_rk4(m, g, [1.0, 0.0, 0.0], 0.0, z, h);
        let c1 = motor_rk4(m, g, [0.0, 1.0, 0.0], 0.0, z, h);
        Self {
            phi: [[c0[0], c1[0]], [c0[1], c1[1]], [c0[2], c1[2]]],
            gv: motor_rk4(m, g, z, 1.0, z, h),
            g0: motor_rk4(m, g, z, 0.0, [1.0, 0.0, 0.0], h),
            gh: motor_rk4(m, g, z, 0.0, [0.0, 1.0, 0.0], h),
            g1: motor_rk4(m, g, z, 0.0, [0.0, 0.0, 1.0], h),
        }
    }

    /// One substep with the voltage term `γ_v v` already formed (`gvv`).
    #[inline(always)]
    pub(crate) fn apply_held(
        &self,
        x: [f64; 3],
        gvv: &[f64; 3],
        tau0: f64,
        tauh: f64,
        tau1: f64,
    ) -> [f64; 3] {
        let p = &self.phi;
        let mut out = [0.0; 3];
        for c in 0..3 {
            // The input terms do not depend on x: summing them first keeps the state's
            // dependency chain to one multiply and two adds per substep.
            let f = gvv[c] + self.g0[c] * tau0 + self.gh[c] * tauh + self.g1[c] * tau1;
            out[c] = f + (p[c][0] * x[0] + p[c][1] * x[1]);
        }
        out[2] += x[2];
        out
    }

    /// One substep: `x' = Φ x + γ_v v + γ_0 τ0 + γ_½ τh + γ_1 τ1`.
    #[inline(always)]
    pub fn apply(&self, x: [f64; 3], v: f64, tau0: f64, tauh: f64, tau1: f64) -> [f64; 3] {
        let p = &self.phi;
        let mut out = [0.0; 3];
        for c in 0..3 {
            out[c] = p[c][0] * x[0]
                + p[c][1] * x[1]
                + self.gv[c] * v
                + self.g0[c] * tau0
                + self.gh[c] * tauh
                + self.g1[c] * tau1;
        }
        out[2] += x[2];
        out
    }
}

/// A loop whose spectral radius exceeds this is unstable (1 + 1e-9: an integrator without
/// integral gain, radius 1, is marginal, not unstable).
pub const STABLE_RADIUS: f64 = 1.0 + 1e-9;

/// Spectral radius of the unclamped discrete closed loop of one load-disturbance joint: the
/// map of one control period on `(i, ω_m, θ_m, S, e₋, D₋)` (motor state, integrator sum,
/// previous error, previous filtered derivative) with zero reference and load. Below 1 the
/// loop is stable (its responses decay by this factor per sample); above 1 it is unstable,
/// whatever the voltage clamp then makes of it (a limit cycle or a run-away). Independent of
/// the link masses, since the load enters as a disturbance.
pub fn loop_spectral_radius(drive: &DriveSpec, settings: &SimSettings) -> f64 {
    let ts = settings.sample_time_s;
    let map = Rk4Map::new(drive, ts / settings.substeps as f64);
    let g = &drive.gains;
    let gb = drive.gearbox.ratio;
    let tf = settings.derivative_filter_s.unwrap_or(0.0);
    let period = |z: [f64; 6]| -> [f64; 6] {
        let e = -z[2] / gb;
        let de = g.kd_v_s_per_rad * (e - z[4]);
        let d = if tf > 0.0 {
            (tf * z[5] + de) / (tf + ts)
        } else {
            de / ts
        };
        let sum = z[3] + e;
        let v = g.kp_v_per_rad * e + g.ki_v_per_rad_s * ts * sum + d;
        let mut x = [z[0], z[1], z[2]];
        for _ in 0..settings.substeps {
            x = map.apply(x, v, 0.0, 0.0, 0.0);
        }
        [x[0], x[1], x[2], sum, e, d]
    };
    let mut a = nalgebra::Matrix6::<f64>::zeros();
    for c in 0..6 {
        let mut z = [0.0; 6];
        z[c] = 1.0;
        let col = period(z);
        for (r, v) in col.iter().enumerate() {
            a[(r, c)] = *v;
        }
    }
    if a.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    a.complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_map_equals_the_rk4_formula() {
        let d = DriveSpec::ege_kucuk_2023();
        let h = 1e-4;
        let map = Rk4Map::new(&d, h);
        let x = [3.0, -40.0, 12.0];
        let a = map.apply(x, 5.0, 0.7, 0.8, 0.9);
        let b = motor_rk4(&d.motor, &d.gearbox, x, 5.0, [0.7, 0.8, 0.9], h);
        for c in 0..3 {
            assert!(
                (a[c] - b[c]).abs() <= 1e-12 * b[c].abs().max(1.0),
                "{a:?} {b:?}"
            );
        }
        // θ_m integrates ω only: Φ's third row starts (0, h·…) and x[2] passes through.
        assert!(map.phi[2][0].abs() < h);
    }
}
