//! Cycloidal disc geometry: the corrected Eqs 1–3 of seed 000 (`seed000.eq1`, `seed000.eq2`,
//! `seed000.eq3`), ratios by configuration, the disc pair, output holes and centre bore (all SI:
//! metres and radians); [`DiscSpec::table4`] is Table 4 (`seed000.table4`).
//!
//! See [`CycloidDisc`] for the frames and sign conventions, and the [module
//! docs](super) for the corrections to the paper's equations (ERRATA.md, cycloid items 1–3).

use std::f64::consts::{PI, TAU};

use serde::Serialize;

use super::error::CycloidError;
use crate::papers::al_kouzbary_2022::cycloid::{
    TABLE4_ECCENTRICITY, TABLE4_LOBES, TABLE4_PIN_CIRCLE_DIAMETER, TABLE4_ROLLER_RADIUS,
};

/// Which member of the reducer is held; the input is always the eccentric (crank) shaft.
///
/// "Carrier" is the output-pin carrier (the flange whose pins run in the disc's holes), not the
/// eccentric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Configuration {
    /// Ring pins fixed, output through the disc's holes and the pin carrier:
    /// ratio `ω_in/ω_out = −n` (output reversed). The paper's configuration (`i = n/(N − n) = 12`).
    RingFixed,
    /// Pin carrier fixed (the disc does not turn), output through the ring: ratio `+N`.
    CarrierFixed,
}

impl Configuration {
    /// Both configurations, the paper's first.
    pub const ALL: [Configuration; 2] = [Configuration::RingFixed, Configuration::CarrierFixed];

    /// The name used in study files and flags (`ring-fixed`, `carrier-fixed`).
    pub fn name(self) -> &'static str {
        match self {
            Configuration::RingFixed => "ring-fixed",
            Configuration::CarrierFixed => "carrier-fixed",
        }
    }

    /// One line saying what is held, where the output is and the ratio.
    pub fn description(self) -> &'static str {
        match self {
            Configuration::RingFixed => {
                "Ring pins fixed, output through the disc pins: ratio −n (the paper's)"
            }
            Configuration::CarrierFixed => {
                "Output-pin carrier fixed, output through the ring: ratio N"
            }
        }
    }
}

impl std::str::FromStr for Configuration {
    type Err = CycloidError;
    /// A [`Configuration::name`]; anything else is [`CycloidError::InvalidParameter`] on
    /// `configuration`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| CycloidError::InvalidParameter {
                parameter: "configuration",
                value: s.to_string(),
                reason: "use ring-fixed or carrier-fixed".into(),
            })
    }
}

/// What a user specifies for a cycloidal disc (SI: metres). `None` fields take the documented
/// defaults in [`CycloidDisc::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct DiscSpec {
    /// Number of lobes `n` (≥ 2); the ring has `N = n + 1` pins.
    pub lobes: u32,
    /// Diameter `D` of the circle through the ring-pin centres (m).
    pub pin_circle_diameter: f64,
    /// Eccentricity `e` of the crank (m), > 0.
    pub eccentricity: f64,
    /// Ring pin (roller) radius `ε` (m), 0 < ε < R.
    pub pin_radius: f64,
    /// Disc thickness (m), for the STL and the Hertz contact length. Default 6 mm.
    pub thickness: f64,
    /// Number of output pins / holes (0 = no output holes). Default 8.
    pub output_pins: u32,
    /// Output pin radius (m). Default: the ring pin radius `ε`, as in the paper.
    pub output_pin_radius: Option<f64>,
    /// Diametral clearance added to the output holes (m): `d_h = d_pin + 2e + clearance`.
    /// Default 0.
    pub output_hole_clearance: f64,
    /// Diameter of the circle through the output hole centres (m). Default: the hole circle
    /// centred between the bore and the profile root `R − e − ε`.
    pub output_hole_circle_diameter: Option<f64>,
    /// Centre bore diameter (m), for the eccentric bearing; 0 = no bore. Default `0.3 D`.
    pub bore_diameter: Option<f64>,
    /// Minimum material web between holes, bore and profile (m). Default 2 mm.
    pub min_web: f64,
}

/// Most lobes accepted (real cycloid drives have well under 100; the sampled checks use
/// 400 points per lobe).
pub const MAX_LOBES: u32 = 500;
/// Largest pin-circle diameter accepted (m): a disc of 10 m is far beyond any prosthesis and
/// keeps every sampled check in floating-point range.
pub const MAX_PIN_CIRCLE_DIAMETER: f64 = 10.0;
/// Smallest length accepted for D, e and ε (m): 1 µm.
pub const MIN_LENGTH: f64 = 1e-6;
/// Default disc thickness (m).
pub const DEFAULT_THICKNESS: f64 = 6e-3;
/// Default number of output pins.
pub const DEFAULT_OUTPUT_PINS: u32 = 8;
/// Default bore diameter as a fraction of the pin-circle diameter.
pub const DEFAULT_BORE_FRACTION: f64 = 0.3;
/// Default minimum web (m).
pub const DEFAULT_MIN_WEB: f64 = 2e-3;

impl DiscSpec {
    /// A disc with the four defining parameters and every other field at its default.
    pub fn new(lobes: u32, pin_circle_diameter: f64, eccentricity: f64, pin_radius: f64) -> Self {
        Self {
            lobes,
            pin_circle_diameter,
            eccentricity,
            pin_radius,
            thickness: DEFAULT_THICKNESS,
            output_pins: DEFAULT_OUTPUT_PINS,
            output_pin_radius: None,
            output_hole_clearance: 0.0,
            output_hole_circle_diameter: None,
            bore_diameter: None,
            min_web: DEFAULT_MIN_WEB,
        }
    }

    /// Seed 000's Table 4 (`seed000.table4`): n = 12, D = 54.6 mm, e = 4 mm, ε = 3.175 mm (an
    /// invalid disc, ERRATA item 4), every other field at its default.
    pub fn table4() -> Self {
        Self::new(
            TABLE4_LOBES,
            TABLE4_PIN_CIRCLE_DIAMETER,
            TABLE4_ECCENTRICITY,
            TABLE4_ROLLER_RADIUS,
        )
    }
}

/// One sample of the disc profile, in the disc frame (m, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProfilePoint {
    /// The free parameter `φ` (rad), `2πk/K` for sample `k` of `K`.
    pub phi: f64,
    /// x of the profile point (m).
    pub x: f64,
    /// y of the profile point (m).
    pub y: f64,
}

/// The closed-form minimum radius of curvature of the pin-centre locus.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RhoMin {
    /// Minimum radius of curvature over the convex parts of the locus (m): where it bends
    /// toward the disc centre. The profile is undercut-free when `ε < rho_min`.
    pub rho_min: f64,
    /// A parameter `φ` at which the minimum occurs (rad, in `[0, π/n]`).
    pub phi: f64,
    /// Whether the locus has concave parts (curvature changes sign).
    pub has_concave_parts: bool,
}

/// Where the disc sits in the ring frame at a crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Crank (eccentric) angle `ψ` (rad).
    pub crank_angle: f64,
    /// Disc centre `C = e(cos ψ, sin ψ)` in the ring frame (m).
    pub disc_centre: [f64; 2],
    /// Disc rotation `α = −(ψ + π)/n` (rad), ring fixed.
    pub disc_rotation: f64,
    /// Pitch point `W = eN(cos ψ, sin ψ)` (m): every contact normal passes through it.
    pub pitch_point: [f64; 2],
}

/// A checked cycloidal disc: every length SI (m), every angle in radians.
///
/// # Frames and conventions
/// * **Disc frame**: origin at the disc centre, x axis fixed in the disc, z out of the drawing
///   (right-handed), angles counter-clockwise from +x. The profile [`CycloidDisc::profile_point`]
///   is given in this frame; `φ = 0` is the tip of a lobe on +x, at radius `R + e − ε`, and for
///   a regular disc (K1 < 1) the profile runs counter-clockwise as `φ` increases; the valleys are
///   at `φ = (2k + 1)π/n`, radius `R − e − ε`.
/// * **Drawing pose**: the ring centre sits at `(+e, 0)` in the disc frame and ring pin `j` at
///   `P(2πj/N)` (= `(e, 0) + R(cos 2πj/N, sin 2πj/N)`); every pin touches the profile. Output
///   holes are centred at angles `2πj/m` on the hole circle, and output pin `j` sits at its hole
///   centre `+ (e, 0)`.
/// * **Ring frame** ([`CycloidDisc::pose`]): ring centre at the origin, ring pin `j` at angle
///   `2πj/N`; crank angle `ψ` puts the disc centre at `e(cos ψ, sin ψ)` and, ring fixed, turns
///   the disc by `α = −(ψ + π)/n`; `ψ = π` is the drawing pose. So `dα/dψ = −1/n`: the ratio
///   ring fixed is `−n`, carrier fixed `+N` ([`CycloidDisc::ratio`]).
/// * **Disc pair**: the second disc runs on an eccentric at `ψ + π`; in the common output frame
///   its profile is turned by `π/n` (half a lobe) against the first while its holes are not
///   ([`CycloidDisc::second_disc_profile_rotation`]).
/// * **cycloidgen** (a peer tool used for the reference vectors) writes the profile as
///   `x = R cos t − ε cos(t + ψ) − e cos Nt`, `y = −(R sin t − ε sin(t + ψ) − e sin Nt)`: the
///   same curve mirrored in y and turned by `π/n` (tested).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycloidDisc {
    lobes: u32,
    pin_circle_radius: f64,
    eccentricity: f64,
    pin_radius: f64,
    thickness: f64,
    output_pins: u32,
    output_pin_radius: f64,
    output_hole_clearance: f64,
    output_hole_circle_radius: f64,
    bore_radius: f64,
    min_web: f64,
}

fn check(
    parameter: &'static str,
    value: f64,
    ok: bool,
    reason: impl Into<String>,
) -> Result<(), CycloidError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        let reason = if value.is_finite() {
            reason.into()
        } else {
            "must be a finite number".to_string()
        };
        let value = if (value * 1e3).is_finite() {
            format!("{} mm", value * 1e3)
        } else {
            format!("{value} m")
        };
        Err(CycloidError::InvalidParameter {
            parameter,
            value,
            reason,
        })
    }
}

impl CycloidDisc {
    /// Checks `spec` and resolves its defaults.
    ///
    /// Defaults: output pin radius `ε`; bore diameter `0.3 D`; output hole circle centred between
    /// the bore and the profile root `R − e − ε`.
    ///
    /// # Errors
    /// [`CycloidError::InvalidParameter`] for lobes < 2, a non-finite length, `D` outside
    /// [1 µm, 10 m], `e` or `ε` below 1 µm or at least `R`, more than
    /// [`crate::limits::MAX_OUTPUT_PINS`] output pins, output holes that reach past the pin
    /// circle or cover the centre, thickness ≤ 0, a negative clearance, bore or web, a non-positive
    /// output pin radius or hole circle. Geometric problems of a well-formed design (loops,
    /// undercut, thin webs) are not errors but findings of [`super::validate()`].
    pub fn new(spec: &DiscSpec) -> Result<Self, CycloidError> {
        if !(2..=MAX_LOBES).contains(&spec.lobes) {
            return Err(CycloidError::InvalidParameter {
                parameter: "lobes",
                value: spec.lobes.to_string(),
                reason: format!("a cycloidal disc needs 2 to {MAX_LOBES} lobes"),
            });
        }
        let d = spec.pin_circle_diameter;
        check(
            "pin_circle_diameter",
            d,
            (MIN_LENGTH..=MAX_PIN_CIRCLE_DIAMETER).contains(&d),
            "must lie between 0.001 mm and 10 m",
        )?;
        let r = d / 2.0;
        let e = spec.eccentricity;
        check(
            "eccentricity",
            e,
            e >= MIN_LENGTH && e < r,
            format!(
                "must be at least 0.001 mm and below the pin-circle radius R = {} mm",
                r * 1e3
            ),
        )?;
        let eps = spec.pin_radius;
        check(
            "pin_radius",
            eps,
            eps >= MIN_LENGTH && eps < r,
            format!(
                "must be positive and below the pin-circle radius R = {} mm",
                r * 1e3
            ),
        )?;
        check(
            "thickness",
            spec.thickness,
            spec.thickness > 0.0,
            "must be positive",
        )?;
        let rop = spec.output_pin_radius.unwrap_or(eps);
        check("output_pin_radius", rop, rop > 0.0, "must be positive")?;
        let c = spec.output_hole_clearance;
        check("output_hole_clearance", c, c >= 0.0, "must not be negative")?;
        let bore = spec.bore_diameter.unwrap_or(DEFAULT_BORE_FRACTION * d);
        check(
            "bore_diameter",
            bore,
            bore >= 0.0 && bore < d,
            "must be at least 0 and below the pin-circle diameter",
        )?;
        check(
            "min_web",
            spec.min_web,
            spec.min_web >= 0.0,
            "must not be negative",
        )?;
        let bore_radius = bore / 2.0;
        let root = r - e - eps;
        let hole_circle = match spec.output_hole_circle_diameter {
            Some(dc) => {
                check(
                    "output_hole_circle_diameter",
                    dc,
                    dc > 0.0,
                    "must be positive",
                )?;
                dc / 2.0
            }
            None => 0.5 * (bore_radius + root.max(bore_radius)),
        };
        if spec.output_pins > crate::limits::MAX_OUTPUT_PINS {
            return Err(CycloidError::InvalidParameter {
                parameter: "output_pins",
                value: spec.output_pins.to_string(),
                reason: format!("at most {} output pins", crate::limits::MAX_OUTPUT_PINS),
            });
        }
        if spec.output_pins > 0 {
            // Holes that cannot exist at all (as opposed to thin webs, which are findings):
            // a hole reaching past the pin circle, or covering the disc centre.
            let hole_radius = rop + e + c / 2.0;
            // The hole circle is the culprit when the user placed it beyond the profile root;
            // otherwise the holes are too large.
            let circle_given = spec.output_hole_circle_diameter.is_some() && hole_circle >= root;
            if hole_circle + hole_radius >= r && circle_given {
                return Err(CycloidError::InvalidParameter {
                    parameter: "output_hole_circle_diameter",
                    value: format!("{} mm", 2.0 * hole_circle * 1e3),
                    reason: format!(
                        "output holes of Ø{} mm on it reach past the pin circle R = {} mm: the hole circle plus one hole radius must stay inside the disc",
                        2.0 * hole_radius * 1e3,
                        r * 1e3
                    ),
                });
            }
            if hole_circle + hole_radius >= r {
                return Err(CycloidError::InvalidParameter {
                    parameter: "output_pin_radius",
                    value: format!("{} mm", rop * 1e3),
                    reason: format!(
                        "output holes of Ø{} mm (2 × (pin radius + e) + clearance) on the Ø{} mm hole circle reach past the pin circle R = {} mm",
                        2.0 * hole_radius * 1e3,
                        2.0 * hole_circle * 1e3,
                        r * 1e3
                    ),
                });
            }
            if hole_radius >= hole_circle {
                return Err(CycloidError::InvalidParameter {
                    parameter: "output_pin_radius",
                    value: format!("{} mm", rop * 1e3),
                    reason: format!(
                        "output holes of Ø{} mm (2 × (pin radius + e) + clearance) cover the disc centre: they must be smaller than the hole circle Ø{} mm",
                        2.0 * hole_radius * 1e3,
                        2.0 * hole_circle * 1e3
                    ),
                });
            }
        }
        Ok(Self {
            lobes: spec.lobes,
            pin_circle_radius: r,
            eccentricity: e,
            pin_radius: eps,
            thickness: spec.thickness,
            output_pins: spec.output_pins,
            output_pin_radius: rop,
            output_hole_clearance: c,
            output_hole_circle_radius: hole_circle,
            bore_radius,
            min_web: spec.min_web,
        })
    }

    /// The spec that reproduces this disc with every default resolved.
    pub fn spec(&self) -> DiscSpec {
        DiscSpec {
            lobes: self.lobes,
            pin_circle_diameter: 2.0 * self.pin_circle_radius,
            eccentricity: self.eccentricity,
            pin_radius: self.pin_radius,
            thickness: self.thickness,
            output_pins: self.output_pins,
            output_pin_radius: Some(self.output_pin_radius),
            output_hole_clearance: self.output_hole_clearance,
            output_hole_circle_diameter: Some(2.0 * self.output_hole_circle_radius),
            bore_diameter: Some(2.0 * self.bore_radius),
            min_web: self.min_web,
        }
    }

    /// Number of lobes `n`.
    pub fn lobes(&self) -> u32 {
        self.lobes
    }
    /// Number of ring pins `N = n + 1`.
    pub fn pins(&self) -> u32 {
        self.lobes + 1
    }
    fn n(&self) -> f64 {
        f64::from(self.lobes)
    }
    fn big_n(&self) -> f64 {
        f64::from(self.lobes + 1)
    }
    /// Pin-circle radius `R = D/2` (m).
    pub fn pin_circle_radius(&self) -> f64 {
        self.pin_circle_radius
    }
    /// Eccentricity `e` (m).
    pub fn eccentricity(&self) -> f64 {
        self.eccentricity
    }
    /// Ring pin (roller) radius `ε` (m).
    pub fn pin_radius(&self) -> f64 {
        self.pin_radius
    }
    /// Disc thickness (m).
    pub fn thickness(&self) -> f64 {
        self.thickness
    }
    /// Number of output pins (holes) `m`.
    pub fn output_pins(&self) -> u32 {
        self.output_pins
    }
    /// Output pin radius (m).
    pub fn output_pin_radius(&self) -> f64 {
        self.output_pin_radius
    }
    /// Diametral clearance of the output holes (m).
    pub fn output_hole_clearance(&self) -> f64 {
        self.output_hole_clearance
    }
    /// Output hole diameter `d_h = 2 r_pin + 2e + clearance` (m); with the default pin radius
    /// and no clearance, the paper's `d_h = 2(e + ε)` (Table 4, `seed000.table4`).
    pub fn output_hole_diameter(&self) -> f64 {
        2.0 * self.output_pin_radius + 2.0 * self.eccentricity + self.output_hole_clearance
    }
    /// Radius of the circle through the output hole centres (m).
    pub fn output_hole_circle_radius(&self) -> f64 {
        self.output_hole_circle_radius
    }
    /// Centre bore radius (m); 0 for no bore.
    pub fn bore_radius(&self) -> f64 {
        self.bore_radius
    }
    /// Minimum web the validation asks for (m).
    pub fn min_web(&self) -> f64 {
        self.min_web
    }

    /// Shortening coefficient `K1 = eN/R`; a loop-free locus needs `K1 < 1`.
    pub fn k1(&self) -> f64 {
        self.eccentricity * self.big_n() / self.pin_circle_radius
    }
    /// Base circle radius `a = d/2 = nR/N` (m), the paper's `d/2` of Eqs 1–2 (`seed000.eq1`,
    /// `seed000.eq2`; Table 4's d, `seed000.table4`).
    pub fn base_circle_radius(&self) -> f64 {
        self.n() * self.pin_circle_radius / self.big_n()
    }
    /// Rolling circle radius `b = R/N` (m).
    pub fn rolling_circle_radius(&self) -> f64 {
        self.pin_circle_radius / self.big_n()
    }
    /// Reduction ratio `ω_in/ω_out` for `config`: `−n` ring fixed, `N` carrier fixed (Table 4's
    /// `i = n/(N − n) = 12`, `seed000.table4`, is the ring-fixed ratio unsigned).
    pub fn ratio(&self, config: Configuration) -> f64 {
        match config {
            Configuration::RingFixed => -self.n(),
            Configuration::CarrierFixed => self.big_n(),
        }
    }

    /// Eq 3's denominator `R/(eN) + cos nφ` (`seed000.eq3`; the paper's `d/(2ne)` equals
    /// `R/(eN)`).
    pub fn eq3_denominator(&self, phi: f64) -> f64 {
        self.pin_circle_radius / (self.eccentricity * self.big_n()) + (self.n() * phi).cos()
    }
    /// Minimum of Eq 3's denominator over φ, `1/K1 − 1` (`seed000.eq3`); it keeps its sign iff
    /// `K1 < 1`.
    pub fn eq3_denominator_min(&self) -> f64 {
        1.0 / self.k1() - 1.0
    }
    /// The contact angle `Γ = atan2(sin nφ, R/(eN) + cos nφ)` of Eq 3 (`seed000.eq3`, with
    /// `atan2` for the paper's `arctan`, ERRATA.md cycloid item 2) (rad).
    pub fn gamma(&self, phi: f64) -> f64 {
        (self.n() * phi).sin().atan2(self.eq3_denominator(phi))
    }

    /// Pin-centre locus `P(φ) = R(cos φ, sin φ) + e(cos Nφ, sin Nφ)` in the disc frame (m): the
    /// first two terms of Eqs 1–2 (`seed000.eq1`, `seed000.eq2`), led by the pin-circle radius
    /// `R = D/2` where the paper prints `d/2` (ERRATA.md cycloid item 1).
    pub fn locus(&self, phi: f64) -> [f64; 2] {
        let (r, e, nn) = (self.pin_circle_radius, self.eccentricity, self.big_n());
        [
            r * phi.cos() + e * (nn * phi).cos(),
            r * phi.sin() + e * (nn * phi).sin(),
        ]
    }
    /// `dP/dφ` of the locus of Eqs 1–2 (`seed000.eq1`, `seed000.eq2`) (m/rad).
    pub fn locus_derivative(&self, phi: f64) -> [f64; 2] {
        let (r, e, nn) = (self.pin_circle_radius, self.eccentricity, self.big_n());
        [
            -r * phi.sin() - e * nn * (nn * phi).sin(),
            r * phi.cos() + e * nn * (nn * phi).cos(),
        ]
    }
    /// Minimum of `|dP/dφ|` over φ, `|R − eN|` (m); zero would be a cusp of the locus.
    pub fn min_locus_speed(&self) -> f64 {
        (self.pin_circle_radius - self.eccentricity * self.big_n()).abs()
    }

    /// Profile point `X(φ) = P(φ) − ε(cos(φ + Γ), sin(φ + Γ))` in the disc frame (m): Eq 1 (x,
    /// `seed000.eq1`) and Eq 2 (y, `seed000.eq2`) with `Γ` of Eq 3 (`seed000.eq3`), corrected
    /// to `R = D/2` and `atan2` (ERRATA.md cycloid items 1–2).
    pub fn profile_point(&self, phi: f64) -> [f64; 2] {
        let p = self.locus(phi);
        let g = phi + self.gamma(phi);
        [
            p[0] - self.pin_radius * g.cos(),
            p[1] - self.pin_radius * g.sin(),
        ]
    }

    /// `K` profile samples of Eqs 1–2 (`seed000.eq1`, `seed000.eq2`) at `φ = 2πk/K`, `k = 0..K`
    /// (the closed curve without repeating the first point).
    pub fn profile(&self, samples: usize) -> Vec<ProfilePoint> {
        let k_total = samples.max(3);
        (0..k_total)
            .map(|k| {
                let phi = TAU * k as f64 / k_total as f64;
                let [x, y] = self.profile_point(phi);
                ProfilePoint { phi, x, y }
            })
            .collect()
    }

    /// Curvature coefficients `(A, B, C, D)`: `|P'|² = A + B cos nφ` and
    /// `P' × P'' = C + D cos nφ`.
    fn curvature_coefficients(&self) -> (f64, f64, f64, f64) {
        let (r, e, nn) = (self.pin_circle_radius, self.eccentricity, self.big_n());
        (
            r * r + e * e * nn * nn,
            2.0 * r * e * nn,
            r * r + e * e * nn * nn * nn,
            r * e * nn * (nn + 1.0),
        )
    }

    /// Signed curvature of the locus at `φ` (1/m): positive where it bends toward the disc
    /// centre (convex), `(C + D cos nφ)/(A + B cos nφ)^{3/2}`.
    pub fn locus_curvature(&self, phi: f64) -> f64 {
        let (a, b, c, d) = self.curvature_coefficients();
        let cn = (self.n() * phi).cos();
        (c + d * cn) / (a + b * cn).powf(1.5)
    }

    /// Signed curvature of the profile at the point `X(φ)` (1/m): the inward offset by `ε` of a
    /// curve of curvature `κ` has curvature `κ/(1 − εκ)`.
    pub fn profile_curvature(&self, phi: f64) -> f64 {
        let k = self.locus_curvature(phi);
        k / (1.0 - self.pin_radius * k)
    }

    /// Closed-form minimum radius of curvature over the convex parts of the locus.
    ///
    /// With `c = cos nφ`, `ρ(c) = (A + Bc)^{3/2}/(C + Dc)` on `C + Dc > 0`; its only stationary
    /// point is `c* = (DA − 1.5BC)/(0.5BD)`, so the minimum is at `c*` (if inside) or at an end.
    pub fn rho_min(&self) -> RhoMin {
        let (a, b, c, d) = self.curvature_coefficients();
        let rho = |cn: f64| (a + b * cn).powf(1.5) / (c + d * cn);
        let mut best = (rho(1.0), 1.0);
        let has_concave_parts = c - d < 0.0;
        if !has_concave_parts {
            let v = rho(-1.0);
            if v < best.0 {
                best = (v, -1.0);
            }
        }
        let cs = (d * a - 1.5 * b * c) / (0.5 * b * d);
        if cs > -1.0 && cs < 1.0 && c + d * cs > 0.0 {
            let v = rho(cs);
            if v < best.0 {
                best = (v, cs);
            }
        }
        RhoMin {
            rho_min: best.0,
            phi: best.1.clamp(-1.0, 1.0).acos() / self.n(),
            has_concave_parts,
        }
    }

    /// Ring pin centres at the drawing pose, in the disc frame (m): `P(2πj/N)`.
    pub fn ring_pins_disc_frame(&self) -> Vec<[f64; 2]> {
        (0..self.pins())
            .map(|j| self.locus(TAU * f64::from(j) / self.big_n()))
            .collect()
    }

    /// Ring centre at the drawing pose, in the disc frame: `(e, 0)` (m).
    pub fn ring_centre_disc_frame(&self) -> [f64; 2] {
        [self.eccentricity, 0.0]
    }

    /// Output hole centres in the disc frame (m): angles `2πj/m` on the hole circle.
    pub fn output_hole_centres(&self) -> Vec<[f64; 2]> {
        let m = f64::from(self.output_pins);
        (0..self.output_pins)
            .map(|j| {
                let a = TAU * f64::from(j) / m;
                [
                    self.output_hole_circle_radius * a.cos(),
                    self.output_hole_circle_radius * a.sin(),
                ]
            })
            .collect()
    }

    /// Output pin centres at the drawing pose, in the disc frame (m): hole centre `+ (e, 0)`.
    pub fn output_pins_disc_frame(&self) -> Vec<[f64; 2]> {
        self.output_hole_centres()
            .into_iter()
            .map(|[x, y]| [x + self.eccentricity, y])
            .collect()
    }

    /// The disc's place in the ring frame at crank angle `psi` (rad), ring fixed.
    pub fn pose(&self, psi: f64) -> Pose {
        let (s, c) = psi.sin_cos();
        let e = self.eccentricity;
        let en = e * self.big_n();
        Pose {
            crank_angle: psi,
            disc_centre: [e * c, e * s],
            disc_rotation: -(psi + PI) / self.n(),
            pitch_point: [en * c, en * s],
        }
    }

    /// Rotation of the second disc's profile against its holes, in the output frame (rad):
    /// `π/n`. The second disc runs on an eccentric at crank angle `ψ + π`.
    pub fn second_disc_profile_rotation(&self) -> f64 {
        PI / self.n()
    }

    /// If the second disc can be an identical part, the angle (rad, in `(0, 2π)`) by which it
    /// is turned about its own centre against the first; `None` if the hole pattern does not
    /// allow it (then the second disc is cut with its profile turned by `π/n`).
    ///
    /// An identical part turned by `γ` works iff `γ ≡ π/n (mod 2π/n)` and `γ ≡ 0 (mod 2π/m)`.
    pub fn second_disc_same_part_rotation(&self) -> Option<f64> {
        let (n, m) = (u64::from(self.lobes), u64::from(self.output_pins));
        (0..n)
            .find(|a| m * (2 * a + 1) % (2 * n) == 0)
            .map(|a| (2 * a + 1) as f64 * PI / self.n())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mm(x: f64) -> f64 {
        x * 1e-3
    }

    #[test]
    fn bad_parameters_are_errors_naming_the_parameter() {
        let ok = DiscSpec::new(12, mm(54.6), mm(1.4), mm(3.175));
        assert!(CycloidDisc::new(&ok).is_ok());
        let cases: [(DiscSpec, &str); 8] = [
            (
                DiscSpec {
                    lobes: 1,
                    ..ok.clone()
                },
                "lobes",
            ),
            (
                DiscSpec {
                    lobes: MAX_LOBES + 1,
                    ..ok.clone()
                },
                "lobes",
            ),
            (
                DiscSpec {
                    eccentricity: 0.0,
                    ..ok.clone()
                },
                "eccentricity",
            ),
            (
                DiscSpec {
                    eccentricity: -1e-3,
                    ..ok.clone()
                },
                "eccentricity",
            ),
            (
                DiscSpec {
                    pin_radius: mm(27.3),
                    ..ok.clone()
                },
                "pin_radius",
            ),
            (
                DiscSpec {
                    pin_radius: f64::NAN,
                    ..ok.clone()
                },
                "pin_radius",
            ),
            (
                DiscSpec {
                    pin_circle_diameter: f64::INFINITY,
                    ..ok.clone()
                },
                "pin_circle_diameter",
            ),
            (
                DiscSpec {
                    thickness: 0.0,
                    ..ok.clone()
                },
                "thickness",
            ),
        ];
        for (spec, name) in cases {
            match CycloidDisc::new(&spec) {
                Err(CycloidError::InvalidParameter { parameter, .. }) => {
                    assert_eq!(parameter, name)
                }
                other => panic!("{name}: {other:?}"),
            }
        }
    }

    #[test]
    fn table4_numbers_by_hand() {
        let d = CycloidDisc::new(&DiscSpec::table4()).unwrap();
        // K1 = 4 * 13 / 27.3 (ERRATA item 4: 1.905).
        assert!((d.k1() - 52.0 / 27.3).abs() < 1e-12);
        // d = n D / N = 12 * 54.6 / 13 = 50.4 mm (Table 4's base circle).
        assert!((2.0 * d.base_circle_radius() - mm(50.4)).abs() < 1e-12);
        // d_h = 2 (e + eps) = 14.35 mm (Table 4).
        assert!((d.output_hole_diameter() - mm(14.35)).abs() < 1e-12);
        assert_eq!(d.ratio(Configuration::RingFixed), -12.0);
        assert_eq!(d.ratio(Configuration::CarrierFixed), 13.0);
        // rho at the valley, c = -1: |R - eN|^3 / (R^2 + e^2 N^3 - ReN(N+1)) = 0.9405 mm.
        let r = 27.3_f64;
        let hand = (r - 52.0).abs().powi(3) / (r * r + 16.0 * 2197.0 - r * 52.0 * 14.0);
        assert!((d.rho_min().rho_min - mm(hand)).abs() < 1e-12);
        assert!((hand - 0.94).abs() < 0.005);
    }

    #[test]
    fn pose_convention_every_pin_touches_and_ratio_is_minus_n() {
        let d = CycloidDisc::new(&DiscSpec::new(10, mm(60.0), mm(1.5), mm(3.0))).unwrap();
        // Drawing pose: each ring pin centre lies on the locus, at distance eps from the
        // profile point of the same parameter.
        for (j, p) in d.ring_pins_disc_frame().iter().enumerate() {
            let phi = TAU * j as f64 / 11.0;
            let x = d.profile_point(phi);
            let dist = ((p[0] - x[0]).powi(2) + (p[1] - x[1]).powi(2)).sqrt();
            assert!((dist - mm(3.0)).abs() < 1e-15);
            // ... and at distance R from the ring centre (e, 0).
            let rc = d.ring_centre_disc_frame();
            let rr = ((p[0] - rc[0]).powi(2) + (p[1] - rc[1]).powi(2)).sqrt();
            assert!((rr - mm(30.0)).abs() < 1e-15);
        }
        // Ring frame at arbitrary crank angles: the pins at 2πj/N are on the moved locus.
        for psi in [0.0, 0.3, 2.0, -1.1] {
            let pose = d.pose(psi);
            let (s, c) = pose.disc_rotation.sin_cos();
            for j in 0..11 {
                let th = TAU * f64::from(j) / 11.0;
                let p = d.locus(th - pose.disc_rotation);
                let q = [
                    pose.disc_centre[0] + c * p[0] - s * p[1],
                    pose.disc_centre[1] + s * p[0] + c * p[1],
                ];
                assert!((q[0] - mm(30.0) * th.cos()).abs() < 1e-15);
                assert!((q[1] - mm(30.0) * th.sin()).abs() < 1e-15);
            }
        }
        // Finite difference: dα/dψ = -1/n.
        let h = 1e-6;
        let da = d.pose(0.4 + h).disc_rotation - d.pose(0.4 - h).disc_rotation;
        assert!((da / (2.0 * h) + 0.1).abs() < 1e-9);
    }

    #[test]
    fn curvature_closed_form_matches_finite_differences() {
        let d = CycloidDisc::new(&DiscSpec::new(10, mm(60.0), mm(1.5), mm(3.0))).unwrap();
        let h = 2e-4;
        for k in 0..50 {
            let phi = 0.013 + 0.1 * f64::from(k);
            let p0 = d.locus(phi - h);
            let p1 = d.locus(phi);
            let p2 = d.locus(phi + h);
            let v = [(p2[0] - p0[0]) / (2.0 * h), (p2[1] - p0[1]) / (2.0 * h)];
            let a = [
                (p2[0] - 2.0 * p1[0] + p0[0]) / (h * h),
                (p2[1] - 2.0 * p1[1] + p0[1]) / (h * h),
            ];
            let fd = (v[0] * a[1] - v[1] * a[0]) / (v[0].hypot(v[1])).powi(3);
            let cf = d.locus_curvature(phi);
            // Relative to the curvature scale (the lobe tip): near inflections κ ≈ 0.
            let scale = d.locus_curvature(0.0).abs();
            assert!(
                (fd - cf).abs() < 1e-5 * scale.max(cf.abs()),
                "{phi}: {fd} vs {cf}"
            );
            let dv = d.locus_derivative(phi);
            assert!((dv[0] - v[0]).abs() < 1e-7 && (dv[1] - v[1]).abs() < 1e-7);
        }
    }

    #[test]
    fn second_disc_same_part() {
        // n = 12, m = 8: turn by 45° (3π/12 ≡ π/12 mod π/6 and ≡ 0 mod π/4).
        let mut s = DiscSpec::new(12, mm(54.6), mm(1.4), mm(3.175));
        let d = CycloidDisc::new(&s).unwrap();
        let g = d.second_disc_same_part_rotation().unwrap();
        assert!((g - PI / 4.0).abs() < 1e-15);
        // n = 12, m = 6: 6(2a+1) is never a multiple of 24.
        s.output_pins = 6;
        assert!(
            CycloidDisc::new(&s)
                .unwrap()
                .second_disc_same_part_rotation()
                .is_none()
        );
        // n odd (11), m = 6: a 180° turn works (11 half-lobes = π).
        let s = DiscSpec {
            lobes: 11,
            output_pins: 6,
            ..s
        };
        // 6(2a+1) a multiple of 22 first at a = 5: γ = 11π/11 = π.
        let g = CycloidDisc::new(&s)
            .unwrap()
            .second_disc_same_part_rotation()
            .unwrap();
        assert!((g - PI).abs() < 1e-15);
    }
}
