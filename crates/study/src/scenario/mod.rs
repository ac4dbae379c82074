//! The one parameter set of brakevib, and how it is given.
//!
//! A [`Scenario`] is shared by the CLI (`--set KEY=VALUE`), the URL query of the web
//! app, the tests and the benchmarks. Every key is described once, in [`KEYS`]
//! ([`keys`]): its unit, its allowed range, its default, its slider's span and scale,
//! its group, label and help. Parsing, validation, the `brakevib keys` listing, the URL
//! round trip ([`query`]) and the sliders of the web page are all driven by that table,
//! so they cannot disagree. Each stage takes its own typed input, built from the
//! scenario in one place ([`crate::inputs`]); the stage modules own their enums and
//! constants, which this module re-exports for the key table.
//!
//! Defaults are the paper's cast-iron case ([`Scenario::paper_cast_iron`]). The paper
//! gives no damping for the brake block; brakevib assumes a damping ratio of 0.02 and
//! says so wherever the value is shown.

pub mod keys;
mod presets;
pub mod query;

use serde::Serialize;

use crate::error::ScenarioError;

pub use physics::friction::{FrictionSpeed, MuTable, CAST_IRON_K, COMPOSITE_K};
pub use physics::modal::{BeamTheory, Boundary, Mount, Segments};
pub mod choices;

pub use choices::{
    CompensatorModel, ContactMode, Integrator, Material, ModelKind, SpectrumSignal, WheelMode,
};
pub use keys::{
    fmt_num, Choice, Derived, Group, Hint, KeySpec, Kind, Scale, Slider, Value, KEYS, PRESET_PARAM,
    SLIDER_STEPS,
};
pub use numerics::spectrum::MAX_SAMPLES;
pub use physics::resonance::COMPENSATOR_DAMPING_RATIO;
pub use physics::stopping::{StoppingBasis, G_M_S2};
pub use presets::{Preset, PRESETS};
pub use query::{PageParams, PAGE_PARAMS};

/// Damping of the brake block, given one of two ways.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Damping {
    /// Damping ratio ζ = c / (2√(k m)) [-].
    Ratio(f64),
    /// Viscous damping coefficient c [N·s/m].
    Coefficient(f64),
}

/// Every input of the chain. Field names carry their units; [`KEYS`] gives the ranges.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scenario {
    /// Brake cylinder diameter D_c [mm], 10 ≤ D_c ≤ 1000.
    pub cylinder_diameter_mm: f64,
    /// Brake cylinder pressure P [MPa = N/mm²], 0 < P ≤ 2.
    pub cylinder_pressure_mpa: f64,
    /// Leverage ratio r_L [-], 0 < r_L ≤ 50 (paper: 366/174).
    pub leverage_ratio: f64,
    /// Levers per axle n_L [-], 1 ≤ n_L ≤ 16.
    pub levers_per_axle: u32,
    /// Braked axles of the vehicle [-], 1 ≤ axles ≤ 32 (Table 3 implies 6).
    pub axles: u32,
    /// Brake blocks of the vehicle N_b [-], 1 ≤ N_b ≤ 256.
    pub blocks: u32,
    /// Brake cylinder efficiency η_c [-], 0 < η_c ≤ 1.
    pub cylinder_efficiency: f64,
    /// Rigging efficiency η_r [-], 0 < η_r ≤ 1.
    pub rigging_efficiency: f64,
    /// Design friction coefficient for the brake-force deceleration [-], 0 < μ ≤ 1.
    pub mu_design: f64,
    /// Vehicle mass [kg], 100 ≤ m ≤ 10⁷.
    pub vehicle_mass_kg: f64,
    /// Braking efficiency [-] (paper: 0.4, deceleration = efficiency × g), 0 < η ≤ 1.
    pub braking_efficiency: f64,
    /// Speed at the start of braking [km/h], 0 ≤ v₀ ≤ 400.
    pub initial_speed_kmh: f64,
    /// Wheel–rail adhesion limit as a fraction of g [-], 0 < limit ≤ 1.
    pub adhesion_limit: f64,
    /// What sets the deceleration when `deceleration_m_s2` is `None`.
    pub stopping_basis: StoppingBasis,
    /// Wheel deceleration of the vibration model [m/s²], 0 < a ≤ 20; `None` = from stopping.
    pub deceleration_m_s2: Option<f64>,
    /// Simulated time [s], 0 < T ≤ 100; `None` = the braking time.
    pub duration_s: Option<f64>,
    /// Equivalent block mass m [kg], 0 < m ≤ 1000.
    pub block_mass_kg: f64,
    /// Mounting stiffness k [N/m], 0 < k ≤ 10¹⁰.
    pub stiffness_n_m: f64,
    /// Block damping, as a ratio ζ ∈ [0, 10] or a coefficient c ∈ [0, 10⁸] N·s/m.
    pub damping: Damping,
    /// Normal force on the block N [kN], 0 < N ≤ 1000; `None` = actual block force.
    pub normal_force_kn: Option<f64>,
    /// The block's displacement y at t = 0 [m], relative to its unloaded rest position,
    /// |y₀| ≤ 10 (0: at rest, as the paper starts).
    pub initial_displacement_m: f64,
    /// The block's velocity ẏ at t = 0 [m/s], relative to the ground, |ẏ₀| ≤ 100.
    pub initial_velocity_m_s: f64,
    /// Friction law of the shoe.
    pub material: Material,
    /// Constant friction coefficient [-] for `material = constant`, 0 < μ ≤ 2.
    pub mu_constant: f64,
    /// Karwatzki coefficients k1…k5 for `material = custom` (see [`physics::friction`]).
    pub mu_coefficients: [f64; 5],
    /// Measured μ(v) for `material = table`: 3 to 1000 points (v [km/h] rising from
    /// ≥ 0, 0 < μ ≤ 2), interpolated by a monotone cubic, held at its ends beyond them.
    pub mu_table: MuTable,
    /// At which speed μ is evaluated.
    pub friction_speed: FrictionSpeed,
    /// Static friction μ_s / μ(v_rel = 0) [-], 1 ≤ ratio ≤ 5.
    pub mu_static_ratio: f64,
    /// How the contact treats v_rel = 0.
    pub contact: ContactMode,
    /// How the wheel tread moves.
    pub wheel_motion: WheelMode,
    /// Stribeck Coulomb level μ_C [-], 0 < μ_C ≤ 2 (`material = stribeck`).
    pub stribeck_mu_coulomb: f64,
    /// Stribeck level at standstill μ_S [-], 0 < μ_S ≤ 2.
    pub stribeck_mu_static: f64,
    /// Stribeck speed v_S [m/s], 0.001 ≤ v_S ≤ 100.
    pub stribeck_speed_m_s: f64,
    /// Stribeck exponent δ [-], 1 ≤ δ ≤ 5 (δ ≥ 1 keeps dμ/dv finite at standstill).
    pub stribeck_exponent: f64,
    /// Viscous slope μ_v [s/m], 0 ≤ μ_v ≤ 1.
    pub stribeck_viscous_s_m: f64,
    /// LuGre bristle stiffness per newton of N, σ₀ [1/m], 1 ≤ σ₀ ≤ 10⁹ (`material = lugre`).
    pub lugre_sigma0_1_m: f64,
    /// LuGre bristle damping per newton, σ₁ [s/m], 0 ≤ σ₁ ≤ 10⁶.
    pub lugre_sigma1_s_m: f64,
    /// LuGre viscous friction per newton, σ₂ [s/m], 0 ≤ σ₂ ≤ 10.
    pub lugre_sigma2_s_m: f64,
    /// Relative tolerance of the ODE solver [-], 10⁻¹³ ≤ rtol ≤ 0.1.
    pub rtol: f64,
    /// Absolute tolerance of the ODE solver [m, m/s], 10⁻¹⁶ ≤ atol ≤ 1.
    pub atol: f64,
    /// Step budget of the ODE solver [steps], 100 ≤ n ≤ 10⁷ (DOPRI5's adaptive steps;
    /// exact steps are bounded by the output grid and not counted).
    pub max_steps: u32,
    /// Integrator of the block's run.
    pub integrator: Integrator,
    /// Uniform resampling rate of the solution [Hz], 1 ≤ f_s ≤ 10⁶.
    pub sample_rate_hz: f64,
    /// Signal the spectrum stage analyses.
    pub spectrum_signal: SpectrumSignal,
    /// Spectrogram window length [s], 0.005 ≤ T_w ≤ 10; `None` = 10 periods of f_n
    /// (at least 50 ms, at most a quarter of the record).
    pub spectrogram_window_s: Option<f64>,
    /// Spectrogram frame overlap [-], 0 ≤ overlap ≤ 0.95.
    pub spectrogram_overlap: f64,
    /// Compensator rod diameter [mm], 1 ≤ d ≤ 500.
    pub compensator_diameter_mm: f64,
    /// Compensator rod length [mm], 10 ≤ L ≤ 10000.
    pub compensator_length_mm: f64,
    /// Stepped or threaded profile from the fixed end (diameters and lengths in mm, at
    /// most 16 segments); empty = the plain rod of the two keys above.
    pub compensator_segments: Segments,
    /// Where the block sits: on its own spring (the paper's) or at the rod's free end.
    pub mount: Mount,
    /// Axial force in the compensator [kN], compression positive, −10⁴ ≤ P ≤ 10⁴.
    pub compensator_axial_force_kn: f64,
    /// Yield strength of the rod [MPa], 0 < σ_y ≤ 5000 (AISI 1045: 589).
    pub yield_strength_mpa: f64,
    /// Young's modulus of the rod E [GPa], 1 ≤ E ≤ 1000.
    pub youngs_modulus_gpa: f64,
    /// Density of the rod ρ [kg/m³], 100 ≤ ρ ≤ 30000.
    pub density_kg_m3: f64,
    /// Poisson's ratio of the rod ν [-], 0 ≤ ν ≤ 0.499.
    pub poisson_ratio: f64,
    /// Supports of the rod.
    pub boundary: Boundary,
    /// Beam theory of the bending elements.
    pub beam_theory: BeamTheory,
    /// Finite elements along the rod [-], 1 ≤ n ≤ 5000.
    pub elements: u32,
    /// Which model gives the compensator's modes: beam (default) or axisymmetric solid.
    pub compensator_model: CompensatorModel,
    /// Element size of the solid model h [mm], 0.5 ≤ h ≤ 50 (the solid's own limits).
    pub solid_mesh_mm: f64,
    /// Margin within which an excitation counts as resonant [%], 0 < margin ≤ 100.
    pub resonance_margin_percent: f64,
    /// Which model: the paper's block, or the mode-coupling model beside it.
    pub model: ModelKind,
    /// Mode-coupling block mass m [kg], 0 < m ≤ 1000.
    pub mc_mass_kg: f64,
    /// Spring 1 stiffness k₁ [N/m], 0 < k₁ ≤ 10¹⁰.
    pub mc_k1_n_m: f64,
    /// Spring 2 stiffness k₂ [N/m], 0 < k₂ ≤ 10¹⁰.
    pub mc_k2_n_m: f64,
    /// Spring 1 angle α₁ from the tangential axis [°], 0 ≤ α₁ ≤ 180.
    pub mc_alpha1_deg: f64,
    /// Spring 2 angle α₂ [°], 0 ≤ α₂ ≤ 180.
    pub mc_alpha2_deg: f64,
    /// Contact stiffness k_c [N/m], 0 < k_c ≤ 10¹⁰.
    pub mc_contact_stiffness_n_m: f64,
    /// Preload N₀ [kN], 0 < N₀ ≤ 1000.
    pub mc_preload_kn: f64,
    /// Tangential damping c_x [N·s/m], 0 ≤ c_x ≤ 10⁶.
    pub mc_damping_x_ns_m: f64,
    /// Normal damping c_y [N·s/m], 0 ≤ c_y ≤ 10⁶.
    pub mc_damping_y_ns_m: f64,
    /// Modal damping ratio of the compensator ζ_c [-], 0 ≤ ζ_c ≤ 0.5; used for the
    /// amplification of each excitation–mode pair. Not in the paper: 0.005 assumed (see
    /// [`COMPENSATOR_DAMPING_RATIO`]).
    pub compensator_damping_ratio: f64,
}

impl Scenario {
    /// Damping coefficient c [N·s/m] whichever way it was given.
    pub fn damping_ns_m(&self) -> f64 {
        match self.damping {
            Damping::Ratio(z) => 2.0 * z * (self.stiffness_n_m * self.block_mass_kg).sqrt(),
            Damping::Coefficient(c) => c,
        }
    }

    /// Damping ratio ζ [-] whichever way it was given.
    pub fn damping_ratio(&self) -> f64 {
        match self.damping {
            Damping::Ratio(z) => z,
            Damping::Coefficient(c) => c / (2.0 * (self.stiffness_n_m * self.block_mass_kg).sqrt()),
        }
    }

    /// Sets one key from its text form, checking type and range.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ScenarioError> {
        let spec = KeySpec::find(key)?;
        let v = spec.parse(value)?;
        (spec.set)(self, v);
        Ok(())
    }

    /// The text form of one key's value (as `set` reads it back).
    pub fn get(&self, key: &str) -> Result<String, ScenarioError> {
        Ok(KeySpec::find(key)?.get_text(self))
    }

    /// Applies `KEY=VALUE` pairs in order. Giving both damping keys is an error.
    pub fn apply_pairs<'a, I>(&mut self, pairs: I) -> Result<(), ScenarioError>
    where
        I: IntoIterator<Item = (&'a str, &'a str)>,
    {
        let (mut ratio, mut coeff) = (false, false);
        for (k, v) in pairs {
            ratio |= k == keys::DAMPING_KEYS[0];
            coeff |= k == keys::DAMPING_KEYS[1];
            if ratio && coeff {
                return Err(ScenarioError::BothDamping);
            }
            self.set(k, v)?;
        }
        self.validate()
    }

    /// Parses one `KEY=VALUE` argument into its two halves.
    pub fn split_pair(arg: &str) -> Result<(&str, &str), ScenarioError> {
        arg.split_once('=')
            .map(|(k, v)| (k.trim(), v.trim()))
            .ok_or_else(|| ScenarioError::Malformed {
                item: arg.to_owned(),
            })
    }

    /// Checks every key's range and the constraints between keys.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for spec in KEYS {
            spec.check(&(spec.get)(self))?;
        }
        if self.mount == Mount::RodTip && self.boundary != Boundary::ClampedFree {
            return Err(ScenarioError::MountNeedsFreeEnd {
                boundary: self.boundary.name(),
            });
        }
        if self.compensator_model == CompensatorModel::Solid {
            let refuse = |key: &'static str, value: String, needs: &'static str| {
                Err(ScenarioError::SolidNotApplicable { key, value, needs })
            };
            if self.mount != Mount::Spring {
                return refuse("mount", self.mount.name().to_owned(), "spring");
            }
            if self.boundary != Boundary::ClampedFree {
                return refuse("boundary", self.boundary.name().to_owned(), "clamped-free");
            }
            if self.compensator_axial_force_kn != 0.0 {
                return refuse(
                    "compensator_axial_force_kn",
                    format!("{} kN", self.compensator_axial_force_kn),
                    "0",
                );
            }
        }
        if let Some(t) = self.duration_s {
            let n = t * self.sample_rate_hz;
            if n > MAX_SAMPLES as f64 {
                return Err(ScenarioError::TooManySamples {
                    samples: n,
                    max: MAX_SAMPLES,
                    auto_duration_s: None,
                });
            }
        }
        Ok(())
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario::paper_cast_iron()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_belt_speed_is_shown_in_m_s_with_a_slider_that_resolves_one_percent() {
        let belt = Scenario::preset("belt-stick-slip").unwrap();
        let spec = KeySpec::find("initial_speed_kmh").unwrap();
        let shown = spec.shown_as(&belt);
        assert_eq!((shown.label, shown.unit), ("Belt speed v_b", "m/s"));
        let v = belt.initial_speed_kmh * shown.factor;
        assert!((v - 0.1).abs() < 1e-12, "{v}");
        let p = shown.slider.position(v);
        let (a, b) = (
            shown.slider.value(p, false),
            shown.slider.value(p + 1.0, false),
        );
        assert!(
            (b / a - 1.0) < 0.01 && (a / v - 1.0).abs() < 0.01,
            "{a} {b}"
        );
        // A braked wheel keeps the key's own km/h.
        let wheel = spec.shown_as(&Scenario::default());
        assert_eq!((wheel.unit, wheel.factor), ("km/h", 1.0));
        // Every other key is shown as it is.
        for k in KEYS.iter().filter(|k| k.key != "initial_speed_kmh") {
            assert_eq!(k.shown_as(&belt).factor, 1.0);
        }
    }

    #[test]
    fn every_field_round_trips_through_the_query() {
        let mut s = Scenario::paper_composite();
        s.set("stiffness_n_m", "1.5e6").unwrap();
        s.set("damping_ns_m", "55").unwrap();
        s.set("duration_s", "auto").unwrap();
        s.set("boundary", "pinned-pinned").unwrap();
        let back = Scenario::from_query(&s.to_query()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn presets_validate() {
        for p in PRESETS {
            (p.build)().validate().unwrap();
        }
    }

    #[test]
    fn out_of_range_names_key_unit_and_range() {
        let mut s = Scenario::default();
        let e = s.set("normal_force_kn", "0").unwrap_err().to_string();
        assert_eq!(
            e,
            "normal_force_kn = 0 is out of range: Normal force N must be in (0, 1000] kN or auto"
        );
        let e = s.set("block_mass_kg", "nan").unwrap_err().to_string();
        assert!(
            e.contains("block_mass_kg") && e.contains("kg") && e.contains("(0, 1000]"),
            "{e}"
        );
    }

    #[test]
    fn both_damping_keys_is_an_error() {
        let mut s = Scenario::default();
        let e = s
            .apply_pairs([("damping_ratio", "0.1"), ("damping_ns_m", "10")])
            .unwrap_err();
        assert!(matches!(e, ScenarioError::BothDamping));
    }

    #[test]
    fn unknown_key_suggests_the_closest() {
        let e = Scenario::default()
            .set("stifness_n_m", "1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean stiffness_n_m"), "{e}");
    }

    #[test]
    fn query_decoding_rejects_bad_escapes() {
        assert!(Scenario::from_query("rtol=%zz").is_err());
        assert!(Scenario::from_query("preset=nope").is_err());
        let s = Scenario::from_query("?preset=paper-composite&elements=12").unwrap();
        assert_eq!(s.material, Material::Composite);
        assert_eq!(s.elements, 12);
    }

    #[test]
    fn the_solid_keys_parse_check_their_range_and_refuse_what_the_solid_cannot_model() {
        let mut s = Scenario::default();
        assert_eq!(s.compensator_model, CompensatorModel::Beam);
        assert_eq!(s.solid_mesh_mm, 5.0);
        s.set("compensator_model", "solid").unwrap();
        s.set("solid_mesh_mm", "3").unwrap();
        assert_eq!(s.compensator_model, CompensatorModel::Solid);
        assert_eq!(s.solid_mesh_mm, 3.0);
        assert!(s.validate().is_ok());
        let e = s.clone().set("compensator_model", "shell").unwrap_err();
        assert!(e.to_string().contains("compensator_model"), "{e}");
        for bad in ["0.4", "51", "-1", "nan"] {
            let e = s.clone().set("solid_mesh_mm", bad).unwrap_err();
            assert!(e.to_string().contains("solid_mesh_mm"), "{bad}: {e}");
        }
        for (k, v) in [
            ("mount", "rod-tip"),
            ("boundary", "clamped-clamped"),
            ("compensator_axial_force_kn", "-5"),
        ] {
            let mut t = s.clone();
            t.set(k, v).unwrap();
            let e = t.validate().unwrap_err();
            assert!(
                matches!(e, ScenarioError::SolidNotApplicable { key, .. } if key == k),
                "{k}: {e}"
            );
        }
        // The URL keeps both keys.
        let back = Scenario::from_query(&s.to_query()).unwrap();
        assert_eq!(back, s);
    }
}
