//! The cycloid study's run: the disc built and validated, its load case and efficiency, and
//! the [`CycloidOutcome`] in report units (mm, MPa, degrees).

use serde::Serialize;

use super::spec::CycloidStudy;
use crate::mechanism::cycloid::load::{self as cload, worst_over_pitch};
use crate::mechanism::cycloid::validate::default_samples;
use crate::mechanism::cycloid::{
    Configuration, CycloidDisc, EfficiencyModel, Finding, LoadCase, Material, Validation, validate,
};
use crate::study::error::Error;

/// The disc parameters as evaluated, in mm.
#[derive(Debug, Clone, Serialize)]
pub struct DiscSummary {
    /// Lobes `n`.
    pub lobes: u32,
    /// Ring pins `N`.
    pub pins: u32,
    /// `D` (mm).
    pub pin_circle_diameter_mm: f64,
    /// `d = nD/N` (mm).
    pub base_circle_diameter_mm: f64,
    /// `e` (mm).
    pub eccentricity_mm: f64,
    /// `ε` (mm).
    pub pin_radius_mm: f64,
    /// Thickness (mm).
    pub thickness_mm: f64,
    /// Output pins `m`.
    pub output_pins: u32,
    /// Output pin diameter (mm).
    pub output_pin_diameter_mm: f64,
    /// `d_h` (mm).
    pub output_hole_diameter_mm: f64,
    /// Output hole circle diameter (mm).
    pub output_hole_circle_diameter_mm: f64,
    /// Bore diameter (mm).
    pub bore_diameter_mm: f64,
    /// Minimum web asked for (mm).
    pub min_web_mm: f64,
    /// The configuration.
    pub configuration: Configuration,
    /// Ratio in that configuration (`ω_in/ω_out`).
    pub ratio: f64,
    /// Ratio ring fixed (`−n`).
    pub ratio_ring_fixed: f64,
    /// Ratio carrier fixed (`N`).
    pub ratio_carrier_fixed: f64,
    /// The second disc's profile rotation against its holes (deg).
    pub second_disc_profile_rotation_deg: f64,
    /// The turn that makes the second disc an identical part (deg), if any.
    pub second_disc_same_part_rotation_deg: Option<f64>,
}

/// The validation in mm.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationSummary {
    /// No error finding.
    pub valid: bool,
    /// The findings.
    pub findings: Vec<Finding>,
    /// `K1 = eN/R`.
    pub k1: f64,
    /// `1/K1 − 1`.
    pub eq3_denominator_min: f64,
    /// Closed-form `ρ_min` (mm).
    pub rho_min_mm: f64,
    /// `ρ_min` of the sampled locus (mm).
    pub rho_min_sampled_mm: f64,
    /// Whether the locus has concave parts.
    pub has_concave_parts: bool,
    /// `|R − eN|` (mm).
    pub min_locus_speed_mm: f64,
    /// Samples used.
    pub samples: usize,
    /// Profile self-intersections.
    pub profile_self_intersections: usize,
    /// Profile cusps.
    pub tangent_reversals: usize,
    /// Profile jumps.
    pub jumps: usize,
    /// Locus self-intersections.
    pub locus_self_intersections: usize,
    /// Smallest profile radius (mm).
    pub r_min_mm: f64,
    /// Largest profile radius (mm).
    pub r_max_mm: f64,
    /// Web between output holes (mm).
    pub web_between_holes_mm: Option<f64>,
    /// Web from holes to the profile (mm).
    pub web_hole_to_profile_mm: Option<f64>,
    /// Web from holes to the bore (mm).
    pub web_hole_to_bore_mm: Option<f64>,
    /// Web from the bore to the profile (mm).
    pub web_bore_to_profile_mm: Option<f64>,
    /// Gap between adjacent ring pins (mm).
    pub ring_pin_gap_mm: f64,
}

/// One pin's load, in report units.
#[derive(Debug, Clone, Serialize)]
pub struct PinLoad {
    /// Pin index.
    pub pin: u32,
    /// Force (N).
    pub force_n: f64,
    /// Lever arm about the disc centre (mm).
    pub lever_arm_mm: f64,
    /// Profile radius of curvature at the contact (mm).
    pub profile_radius_mm: f64,
    /// Hertz peak pressure (MPa).
    pub hertz_pressure_mpa: Option<f64>,
}

/// The load analysis, in report units.
#[derive(Debug, Clone, Serialize)]
pub struct LoadSummary {
    /// Output torque (N·m).
    pub output_torque_nm: f64,
    /// Per disc (N·m).
    pub torque_per_disc_nm: f64,
    /// Crank angle (deg).
    pub crank_angle_deg: f64,
    /// Ring pin material.
    pub pin_material: Material,
    /// Disc material.
    pub disc_material: Material,
    /// Loaded pins at the crank angle.
    pub loaded_pins: usize,
    /// Largest pin force at the crank angle (N).
    pub max_force_n: f64,
    /// `4 T_disc/(N e n)` (N).
    pub textbook_max_force_n: f64,
    /// Largest Hertz pressure at the crank angle (MPa).
    pub max_hertz_pressure_mpa: Option<f64>,
    /// Largest pin force over one pin pitch of crank angle (N).
    pub worst_force_over_pitch_n: f64,
    /// Largest Hertz pressure over one pin pitch (MPa).
    pub worst_hertz_pressure_over_pitch_mpa: Option<f64>,
    /// Every pin at the crank angle.
    pub pins: Vec<PinLoad>,
}

/// The efficiency as evaluated.
#[derive(Debug, Clone, Serialize)]
pub struct EfficiencySummary {
    /// The model.
    pub model: EfficiencyModel,
    /// Its description.
    pub description: String,
    /// The efficiency (1).
    pub efficiency: f64,
}

/// The cycloid study's result.
#[derive(Debug, Clone, Serialize)]
pub struct CycloidOutcome {
    /// The disc.
    pub disc: DiscSummary,
    /// The validation.
    pub validation: ValidationSummary,
    /// The load analysis, if the study has a `[load]` and the design is valid.
    pub load: Option<LoadSummary>,
    /// Why there is no load analysis, if there is none.
    pub load_note: Option<String>,
    /// The efficiency.
    pub efficiency: EfficiencySummary,
    #[serde(skip)]
    pub(super) geometry: CycloidDisc,
    #[serde(skip)]
    pub(super) checks: Validation,
}

/// The JSON of `limbkit cycloid design --format json`.
#[derive(Debug, Clone, Serialize)]
pub struct DesignJson {
    /// No error finding.
    pub valid: bool,
    /// The findings.
    pub findings: Vec<Finding>,
    /// `K1 = eN/R`.
    pub k1: f64,
    /// Closed-form `ρ_min` (mm).
    pub rho_min_mm: f64,
    /// Ratio `ω_in/ω_out` of the configuration.
    pub ratio: f64,
    /// `d_h` (mm).
    pub output_hole_diameter_mm: f64,
    /// `[φ_rad, x_mm, y_mm]` when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<Vec<[f64; 3]>>,
}

/// Builds and validates the study's disc (the profile of seed 000 Eqs 1–3, `seed000.eq1`–
/// `seed000.eq3`), and runs its load case and efficiency model.
///
/// # Errors
/// [`Error::Cycloid`] (input) for bad parameters, materials or efficiency values.
pub fn run(study: &CycloidStudy) -> Result<CycloidOutcome, Error> {
    let disc = CycloidDisc::new(&study.spec())?;
    if let Some(l) = &study.load {
        // Checked before the design's validity decides whether the load case runs.
        l.pin_material.material("pin_material")?;
        l.disc_material.material("disc_material")?;
        let t = l.output_torque.si();
        if !(t.is_finite() && t >= 0.0) {
            return Err(crate::error::InvalidInput::new(
                "output_torque",
                format!("{t} N m"),
                "give the output torque's magnitude: finite and >= 0 N m",
            )
            .into());
        }
    }
    let config = study.disc.configuration.unwrap_or(Configuration::RingFixed);
    let v = validate(&disc, default_samples(disc.lobes()));
    let mm = 1e3;
    let summary = DiscSummary {
        lobes: disc.lobes(),
        pins: disc.pins(),
        pin_circle_diameter_mm: 2.0 * disc.pin_circle_radius() * mm,
        base_circle_diameter_mm: 2.0 * disc.base_circle_radius() * mm,
        eccentricity_mm: disc.eccentricity() * mm,
        pin_radius_mm: disc.pin_radius() * mm,
        thickness_mm: disc.thickness() * mm,
        output_pins: disc.output_pins(),
        output_pin_diameter_mm: 2.0 * disc.output_pin_radius() * mm,
        output_hole_diameter_mm: disc.output_hole_diameter() * mm,
        output_hole_circle_diameter_mm: 2.0 * disc.output_hole_circle_radius() * mm,
        bore_diameter_mm: 2.0 * disc.bore_radius() * mm,
        min_web_mm: disc.min_web() * mm,
        configuration: config,
        ratio: disc.ratio(config),
        ratio_ring_fixed: disc.ratio(Configuration::RingFixed),
        ratio_carrier_fixed: disc.ratio(Configuration::CarrierFixed),
        second_disc_profile_rotation_deg: disc.second_disc_profile_rotation().to_degrees(),
        second_disc_same_part_rotation_deg: disc
            .second_disc_same_part_rotation()
            .map(f64::to_degrees),
    };
    let s = &v.sampled;
    let opt_mm = |x: Option<f64>| x.map(|v| v * mm);
    let validation = ValidationSummary {
        valid: v.valid,
        findings: v.findings.clone(),
        k1: v.k1,
        eq3_denominator_min: v.eq3_denominator_min,
        rho_min_mm: v.rho_min.rho_min * mm,
        rho_min_sampled_mm: s.rho_min_sampled * mm,
        has_concave_parts: v.rho_min.has_concave_parts,
        min_locus_speed_mm: v.min_locus_speed * mm,
        samples: s.samples,
        profile_self_intersections: s.profile_self_intersections,
        tangent_reversals: s.tangent_reversals,
        jumps: s.jumps,
        locus_self_intersections: s.locus_self_intersections,
        r_min_mm: s.r_min * mm,
        r_max_mm: s.r_max * mm,
        web_between_holes_mm: opt_mm(v.webs.between_holes),
        web_hole_to_profile_mm: opt_mm(v.webs.hole_to_profile),
        web_hole_to_bore_mm: opt_mm(v.webs.hole_to_bore),
        web_bore_to_profile_mm: opt_mm(v.webs.bore_to_profile),
        ring_pin_gap_mm: v.webs.ring_pin_gap * mm,
    };
    let (load, load_note) = match &study.load {
        None => (
            None,
            Some("no [load] section / --output-torque given".to_string()),
        ),
        Some(_) if !v.valid => (
            None,
            Some("skipped: the design is invalid (contacts are undercut or looped)".to_string()),
        ),
        Some(l) => {
            let case = LoadCase {
                output_torque: l.output_torque.si(),
                crank_angle: l.crank_angle.map_or(0.0, |a| a.si()),
                discs: l.discs,
                pin_material: l.pin_material.material("pin_material")?,
                disc_material: l.disc_material.material("disc_material")?,
            };
            let r = cload::analyse(&disc, &case)?;
            let (worst_p, worst_f) = worst_over_pitch(&disc, &case, 24)?;
            (
                Some(LoadSummary {
                    output_torque_nm: case.output_torque,
                    torque_per_disc_nm: r.torque_per_disc_nm,
                    crank_angle_deg: case.crank_angle.to_degrees(),
                    pin_material: case.pin_material.clone(),
                    disc_material: case.disc_material.clone(),
                    loaded_pins: r.loaded_pins,
                    max_force_n: r.max_force_n,
                    textbook_max_force_n: r.textbook_max_force_n,
                    max_hertz_pressure_mpa: r.max_hertz_pressure_pa.map(|p| p / 1e6),
                    worst_force_over_pitch_n: worst_f,
                    worst_hertz_pressure_over_pitch_mpa: worst_p.map(|p| p / 1e6),
                    pins: r
                        .contacts
                        .iter()
                        .map(|c| PinLoad {
                            pin: c.pin,
                            force_n: c.force_n,
                            lever_arm_mm: c.lever_arm_m * mm,
                            profile_radius_mm: c.profile_radius_m * mm,
                            hertz_pressure_mpa: c.hertz_pressure_pa.map(|p| p / 1e6),
                        })
                        .collect(),
                }),
                None,
            )
        }
    };
    let model = study.efficiency.unwrap_or(EfficiencyModel::PAPER);
    let efficiency = EfficiencySummary {
        model,
        description: model.describe(),
        efficiency: cload::efficiency(&disc, config, model)?,
    };
    Ok(CycloidOutcome {
        disc: summary,
        validation,
        load,
        load_note,
        efficiency,
        geometry: disc,
        checks: v,
    })
}

impl CycloidOutcome {
    /// The checked geometry.
    pub fn geometry(&self) -> &CycloidDisc {
        &self.geometry
    }

    /// The full validation (SI).
    pub fn checks(&self) -> &Validation {
        &self.checks
    }

    /// The JSON of `limbkit cycloid design`, with `points` profile points if asked for.
    pub fn design_json(&self, points: Option<usize>) -> DesignJson {
        DesignJson {
            valid: self.validation.valid,
            findings: self.validation.findings.clone(),
            k1: self.validation.k1,
            rho_min_mm: self.validation.rho_min_mm,
            ratio: self.disc.ratio,
            output_hole_diameter_mm: self.disc.output_hole_diameter_mm,
            profile: points.map(|k| {
                self.geometry
                    .profile(k)
                    .iter()
                    .map(|p| [p.phi, p.x * 1e3, p.y * 1e3])
                    .collect()
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::StudySource;
    use crate::study::cycloid::{DEFAULT_STUDY, load};

    #[test]
    fn bad_study_values_are_input_errors() {
        let src = |t: &str| StudySource::new("s.toml", t);
        let e = load(&src(
            &DEFAULT_STUDY.replace("lobes = 12", "lobes = 12\nteeth = 3")
        ))
        .unwrap_err();
        assert!(e.is_input_error() && e.to_string().contains("teeth"), "{e}");
        let s = load(&src(&DEFAULT_STUDY.replace("\"4 mm\"", "\"0 mm\""))).unwrap();
        let e = run(&s).unwrap_err();
        assert!(
            e.is_input_error() && e.to_string().contains("eccentricity"),
            "{e}"
        );
        let s = load(&src(&DEFAULT_STUDY
            .replace("\"onyx\"", "\"cheese\"")
            .replace("\"4 mm\"", "\"1.4 mm\"")))
        .unwrap();
        let e = run(&s).unwrap_err();
        assert!(
            e.is_input_error() && e.to_string().contains("cheese"),
            "{e}"
        );
    }
}
