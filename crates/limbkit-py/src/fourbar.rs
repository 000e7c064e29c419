//! `limbkit.fourbar.FourBar`: the four-bar knee linkage of seed 000 (Section 3.2, Eqs 4–20)
//! as a knee: poses, ratios and the crank schedule by inversion. Lengths m, angles rad
//! (absolute angles counter-clockwise from the ground frame's +x), torques N·m.

use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use limbkit::mechanism::fourbar::analysis::{self, AnalysisOptions};
use limbkit::mechanism::fourbar::schedule::{ScheduleOptions, schedule as lib_schedule};
use limbkit::mechanism::fourbar::{
    Branch, Flexion, FourBar as LibFourBar, KneeLink, KneeLinkage, KneeMap, KneeSweep,
};
use limbkit::units::Dimension;

use crate::convert::{Vector, quantity, slice1, to_py};
use crate::errors::{input, lib_err};

/// A four-bar linkage used as a knee (seed 000 Eqs 4–20), with its conventions stated.
#[pyclass(module = "limbkit.fourbar", name = "FourBar", frozen)]
pub(crate) struct FourBar {
    linkage: KneeLinkage,
    options: AnalysisOptions,
}

fn parse_enum<T: std::str::FromStr<Err = String>>(field: &str, text: &str) -> PyResult<T> {
    text.parse::<T>()
        .map_err(|e| input(format!("{field}: {e}")))
}

fn opt_quantity(
    obj: Option<&Bound<'_, PyAny>>,
    field: &str,
    dim: Dimension,
    default: f64,
) -> PyResult<f64> {
    obj.map_or(Ok(default), |o| quantity(o, field, dim))
}

/// `v` with NaN for `None`.
fn or_nan(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

#[pymethods]
impl FourBar {
    /// Crank `r1`, coupler `r2`, rocker `r3`, ground `rb` (m, or strings "30 mm") and ground
    /// angle `theta0` (rad or "12 deg": direction of the rocker pivot C from the crank pivot O).
    /// `branch` "plus"/"minus" (assembly branch, fixed for every pose), `knee_link`
    /// "coupler"/"rocker" (the link carrying the shank), `knee_zero` (its absolute angle at the
    /// straight knee), `knee_flexion` "ccw"/"cw" (its sense in flexion), `efficiency` (0, 1]
    /// on both torque ratios, `mu_min` (transmission-angle flag limit), `toggle_tolerance`.
    /// Every argument defaults to seed 000 Table 5 and `limbkit fourbar analyze`'s defaults.
    #[new]
    #[pyo3(signature = (r1=None, r2=None, r3=None, rb=None, theta0=None, *, branch="plus", knee_link="coupler", knee_zero=None, knee_flexion="ccw", efficiency=None, mu_min=None, toggle_tolerance=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        r1: Option<&Bound<'_, PyAny>>,
        r2: Option<&Bound<'_, PyAny>>,
        r3: Option<&Bound<'_, PyAny>>,
        rb: Option<&Bound<'_, PyAny>>,
        theta0: Option<&Bound<'_, PyAny>>,
        branch: &str,
        knee_link: &str,
        knee_zero: Option<&Bound<'_, PyAny>>,
        knee_flexion: &str,
        efficiency: Option<&Bound<'_, PyAny>>,
        mu_min: Option<&Bound<'_, PyAny>>,
        toggle_tolerance: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let t5 = LibFourBar::al_kouzbary_2022();
        let d = AnalysisOptions::default();
        let len = Dimension::Length;
        let fb = LibFourBar::new(
            opt_quantity(r1, "r1", len, t5.r1())?,
            opt_quantity(r2, "r2", len, t5.r2())?,
            opt_quantity(r3, "r3", len, t5.r3())?,
            opt_quantity(rb, "rb", len, t5.rb())?,
            opt_quantity(theta0, "theta0", Dimension::Angle, t5.theta0())?,
        )
        .map_err(lib_err)?;
        let options = AnalysisOptions {
            branch: parse_enum::<Branch>("branch", branch)?,
            knee: KneeMap {
                link: parse_enum::<KneeLink>("knee_link", knee_link)?,
                zero: opt_quantity(knee_zero, "knee_zero", Dimension::Angle, d.knee.zero)?,
                flexion: parse_enum::<Flexion>("knee_flexion", knee_flexion)?,
            },
            efficiency: opt_quantity(efficiency, "efficiency", Dimension::Ratio, d.efficiency)?,
            mu_min: opt_quantity(mu_min, "mu_min", Dimension::Angle, d.mu_min)?,
            toggle_tolerance: opt_quantity(
                toggle_tolerance,
                "toggle_tolerance",
                Dimension::Angle,
                d.toggle_tolerance,
            )?,
            input_torque: None,
            theta1: d.theta1,
        };
        let linkage = KneeLinkage::new(fb, options.branch, options.knee)
            .and_then(|l| l.with_efficiency(options.efficiency))
            .and_then(|l| l.with_mu_min(options.mu_min))
            .and_then(|l| l.with_toggle_tolerance(options.toggle_tolerance))
            .map_err(lib_err)?;
        Ok(Self { linkage, options })
    }

    /// Link lengths (m) and ground angle (rad): {"r1", "r2", "r3", "rb", "theta0"}.
    #[getter]
    fn dimensions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let fb = &self.linkage.fourbar;
        let d = PyDict::new(py);
        for (k, v) in [
            ("r1", fb.r1()),
            ("r2", fb.r2()),
            ("r3", fb.r3()),
            ("rb", fb.rb()),
            ("theta0", fb.theta0()),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The linkage at crank angles `theta1` (rad; default 360 angles over (−π, π]), on its
    /// branch: a dict of arrays, one entry per angle: "theta1", "theta2", "theta3" (rad),
    /// "mu" (transmission angle, rad), "knee_angle" (rad, flexion positive),
    /// "velocity_ratio" (d knee / d θ1), "torque_ratio" (τ_knee / τ1 by virtual work, η
    /// included), "torque_ratio_eq19" (the paper's Eq 19 as printed), "knee_torque" (N·m, when
    /// `input_torque` (N·m) is given), and the booleans "assembles", "low_transmission",
    /// "input_dead_point", "output_toggle". Where the linkage does not assemble, or a ratio is
    /// infinite (a toggle), the float entries are NaN.
    #[pyo3(signature = (theta1 = None, input_torque = None))]
    fn analyze<'py>(
        &self,
        py: Python<'py>,
        theta1: Option<Vector<'py>>,
        input_torque: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let angles = match &theta1 {
            Some(a) => slice1(a, "theta1")?.into_owned(),
            None => KneeSweep::uniform_angles(360),
        };
        limbkit::limits::at_most(
            "theta1",
            angles.len() as u64,
            limbkit::limits::MAX_SWEEP_POINTS as u64,
            "points",
        )
        .map_err(lib_err)?;
        let tau_in = input_torque
            .map(|t| quantity(t, "input_torque", Dimension::Torque))
            .transpose()?;
        let sweep = self.linkage.sweep(&angles);
        let n = angles.len();
        let mut f: Vec<Vec<f64>> = (0..8).map(|_| Vec::with_capacity(n)).collect();
        let mut b: Vec<Vec<bool>> = (0..4).map(|_| Vec::with_capacity(n)).collect();
        for s in &sweep.states {
            let row = match s {
                Some(s) => [
                    s.assembly.theta2,
                    s.assembly.theta3,
                    s.mu,
                    s.knee_angle,
                    or_nan(s.velocity_ratio),
                    or_nan(s.torque_ratio),
                    s.torque_ratio_eq19,
                    tau_in.map_or(f64::NAN, |t| or_nan(s.knee_torque(t))),
                ],
                None => [f64::NAN; 8],
            };
            for (col, v) in f.iter_mut().zip(row) {
                col.push(v);
            }
            let flags = match s {
                Some(s) => [
                    true,
                    s.low_transmission,
                    s.input_dead_point,
                    s.output_toggle,
                ],
                None => [false; 4],
            };
            for (col, v) in b.iter_mut().zip(flags) {
                col.push(v);
            }
        }
        let d = PyDict::new(py);
        d.set_item("theta1", PyArray1::from_slice(py, &angles))?;
        let names = [
            "theta2",
            "theta3",
            "mu",
            "knee_angle",
            "velocity_ratio",
            "torque_ratio",
            "torque_ratio_eq19",
            "knee_torque",
        ];
        for (name, col) in names.iter().zip(f) {
            if *name == "knee_torque" && tau_in.is_none() {
                continue;
            }
            d.set_item(*name, col.into_pyarray(py))?;
        }
        for (name, col) in [
            "assembles",
            "low_transmission",
            "input_dead_point",
            "output_toggle",
        ]
        .iter()
        .zip(b)
        {
            d.set_item(*name, col.into_pyarray(py))?;
        }
        Ok(d)
    }

    /// Everything `limbkit fourbar analyze --format json` prints for this linkage (Grashof
    /// class, exact input range, swings, transmission, the pose table at `theta1` (rad;
    /// default its 36 angles), dense curves), as the same document.
    #[pyo3(signature = (theta1 = None, input_torque = None))]
    fn report<'py>(
        &self,
        py: Python<'py>,
        theta1: Option<Vector<'py>>,
        input_torque: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut opts = self.options.clone();
        if let Some(a) = &theta1 {
            opts.theta1 = slice1(a, "theta1")?.into_owned();
        }
        opts.input_torque = input_torque
            .map(|t| quantity(t, "input_torque", Dimension::Torque))
            .transpose()?;
        let out = analysis::analyze(&self.linkage.fourbar, &opts).map_err(lib_err)?;
        to_py(py, &out)
    }

    /// The crank schedule that makes the knee follow `knee` (rad, flexion positive, one stride)
    /// exactly, by inverting the linkage (`limbkit.schedule.inversion`, seed000.eq20's intent).
    /// Samples at `time` (s, strictly increasing in [0, `period`)), by default equally spaced
    /// over `period` (s, default 1). Returns a dict: arrays "time_s", "knee_target_rad",
    /// "knee_rad" (the target clipped to the swing), "theta1_rad" (unwrapped crank angle),
    /// "omega1_rad_s", "alpha1_rad_s2", "arc"; and "period_s", "reversals", "turns",
    /// "rom_error_rms_rad", "rom_error_max_rad", "max_pass_deviation_rad", "cost_rad2_s3".
    #[pyo3(signature = (knee, time = None, period = 1.0))]
    fn schedule<'py>(
        &self,
        py: Python<'py>,
        knee: Vector<'py>,
        time: Option<Vector<'py>>,
        period: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let knee = slice1(&knee, "knee")?;
        let time: Vec<f64> = match &time {
            Some(t) => slice1(t, "time")?.into_owned(),
            None => (0..knee.len())
                .map(|k| period * k as f64 / knee.len() as f64)
                .collect(),
        };
        let s = py
            .detach(|| {
                lib_schedule(
                    &self.linkage,
                    &time,
                    &knee,
                    period,
                    &ScheduleOptions::default(),
                )
            })
            .map_err(lib_err)?;
        let d = PyDict::new(py);
        d.set_item("time_s", s.time_s.into_pyarray(py))?;
        d.set_item("knee_target_rad", s.knee_target_rad.into_pyarray(py))?;
        d.set_item("knee_rad", s.knee_rad.into_pyarray(py))?;
        d.set_item("theta1_rad", s.theta1_rad.into_pyarray(py))?;
        d.set_item("omega1_rad_s", s.omega1_rad_s.into_pyarray(py))?;
        d.set_item("alpha1_rad_s2", s.alpha1_rad_s2.into_pyarray(py))?;
        let arc: Vec<i64> = s.arc.iter().map(|&a| a as i64).collect();
        d.set_item("arc", arc.into_pyarray(py))?;
        d.set_item("period_s", s.period_s)?;
        d.set_item("reversals", s.reversals)?;
        d.set_item("turns", s.turns)?;
        d.set_item("rom_error_rms_rad", s.rom_error_rms_rad)?;
        d.set_item("rom_error_max_rad", s.rom_error_max_rad)?;
        d.set_item("max_pass_deviation_rad", s.max_pass_deviation_rad)?;
        d.set_item("cost_rad2_s3", s.cost_rad2_s3)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let fb = &self.linkage.fourbar;
        format!(
            "FourBar(r1={}, r2={}, r3={}, rb={}, theta0={}, branch={:?})",
            fb.r1(),
            fb.r2(),
            fb.r3(),
            fb.rb(),
            fb.theta0(),
            self.linkage.branch.name()
        )
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<FourBar>()
}
