//! The figure and tables of a [`GaitSummary`]: seed000.fig6 for the data (two panels over the
//! gait cycle [%], (a) knee angular speed, mean in black with ±1 SD in grey, (b) knee angle, mean
//! in red with ±1 SD in pink), one row per stride, one row per grid point. Drawing only: the
//! output files are a study's job ([`crate::study::gait`]).

use super::GaitSummary;
use crate::report::{Axis, Band, Figure, Series, Stack, Table};

const BLACK: (u8, u8, u8) = (0, 0, 0);
const RED: (u8, u8, u8) = (200, 0, 0);

fn panel(
    s: &GaitSummary,
    key: &str,
    title: &str,
    quantity: &str,
    unit: &str,
    color: (u8, u8, u8),
) -> Option<Figure> {
    let c = s.curves.get(key)?;
    let x = s.curves.pct.clone();
    let mut fig = Figure::new(
        format!("gait_{key}"),
        title,
        Axis::new("gait cycle", "%"),
        Axis::new(quantity, unit),
    );
    if c.sd.iter().all(Option::is_some) {
        let sd: Vec<f64> = c.sd.iter().map(|v| v.unwrap_or(0.0)).collect();
        fig = fig.with_band_in(
            Band {
                name: "± 1 SD".into(),
                x: x.clone(),
                lo: c.mean.iter().zip(&sd).map(|(m, d)| m - d).collect(),
                hi: c.mean.iter().zip(&sd).map(|(m, d)| m + d).collect(),
            },
            color,
        );
    }
    Some(fig.with_series_in(
        Series::line(
            format!("mean of {} strides", s.n_strides),
            x,
            c.mean.clone(),
        ),
        color,
    ))
}

impl GaitSummary {
    /// Seed 000 Figure 6 for this data: (a) knee angular speed, (b) knee angle, mean ± SD.
    pub fn figure(&self) -> Stack {
        let side = self.side;
        let mut panels = Vec::new();
        if let Some(f) = panel(
            self,
            "knee_speed",
            &format!("(a) {side} knee angular speed"),
            "knee angular speed",
            "deg/s",
            BLACK,
        ) {
            panels.push(f);
        }
        if let Some(f) = panel(
            self,
            "knee",
            &format!("(b) {side} knee flexion angle"),
            "knee flexion",
            "deg",
            RED,
        ) {
            panels.push(f);
        }
        Stack::new("gait_summary", panels)
    }

    /// One row per included stride (with the trial's recording first, when there are several).
    pub fn strides_table(&self) -> Table {
        let several = self.trials.len() > 1;
        let mut header: Vec<&str> = if several { vec!["trial"] } else { Vec::new() };
        header.extend([
            "t_start_s",
            "duration_s",
            "toe_off_s",
            "stance_pct",
            "knee_min_deg",
            "knee_max_deg",
            "knee_rom_deg",
            "peak_swing_knee_flexion_deg",
            "peak_swing_time_pct",
        ]);
        let mut t = Table::new(header);
        let o = |v: Option<f64>, d: usize| v.map_or_else(String::new, |x| format!("{x:.d$}"));
        for s in &self.strides {
            let mut row: Vec<String> = if several {
                vec![self.trials.get(s.trial).cloned().unwrap_or_default()]
            } else {
                Vec::new()
            };
            row.extend([
                format!("{:.4}", s.t_start_s),
                format!("{:.4}", s.duration_s),
                o(s.toe_off_s, 4),
                o(s.stance_pct, 2),
                format!("{:.3}", s.knee_min_deg),
                format!("{:.3}", s.knee_max_deg),
                format!("{:.3}", s.knee_rom_deg),
                format!("{:.3}", s.peak_swing_knee_flexion_deg),
                format!("{:.2}", s.peak_swing_time_pct),
            ]);
            t.push(row);
        }
        t
    }

    /// The mean ± SD curves, one row per grid point.
    pub fn curves_table(&self) -> Table {
        let mut header = vec!["gait_cycle_pct".to_string()];
        for c in &self.curves.curves {
            header.push(format!("{}_mean_{}", c.key, c.unit));
            header.push(format!("{}_sd_{}", c.key, c.unit));
        }
        let mut t = Table::new(header);
        for (i, p) in self.curves.pct.iter().enumerate() {
            let mut row = vec![format!("{p:.2}")];
            for c in &self.curves.curves {
                row.push(format!("{:.5}", c.mean[i]));
                row.push(c.sd[i].map_or_else(String::new, |v| format!("{v:.5}")));
            }
            t.push(row);
        }
        t
    }
}
