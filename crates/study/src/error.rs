//! The study layer's errors: a scenario that cannot be read, and every stage's own
//! failure wrapped with the keys to change and what to do.
//!
//! Each layer below speaks its own terms — the integrator of steps and times
//! ([`OdeError`]), the rod of its supports and meshes ([`ModalError`]) — and this layer
//! adds the scenario's words: [`Error::keys`] names the keys to change, as a field a
//! test or the page can read, and the message says what to do. Nothing is flattened
//! to a string.

use numerics::error::{ModelError, OdeError, SpectrumError};
use numerics::stft::SpectrogramError;
use physics::block::stability::StabilityError;
use physics::modal::ModalError;
use physics::mode_coupling::ModeCouplingError;
use thiserror::Error;

/// A scenario could not be read or is out of range.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// The key is not a scenario key.
    #[error("unknown key `{key}`{}; `brakevib keys` lists them", hint.as_ref().map(|h| format!(" (did you mean {h}?)")).unwrap_or_default())]
    UnknownKey {
        /// The key as given.
        key: String,
        /// The closest known key, if any is close.
        hint: Option<String>,
    },
    /// The preset is not known.
    #[error("unknown preset `{name}`; known presets: {known}")]
    UnknownPreset {
        /// The name as given.
        name: String,
        /// The known names.
        known: String,
    },
    /// The value is not of the key's type (or not finite).
    #[error("{key} = `{value}` is not a valid value: {label} must be in {range}")]
    Parse {
        /// The key.
        key: &'static str,
        /// Label with symbol.
        label: &'static str,
        /// The text given.
        value: String,
        /// Allowed range with unit.
        range: String,
    },
    /// A text key's value does not parse.
    #[error("{key} = `{value}` is not valid: {label}: {reason}")]
    InvalidText {
        /// The key.
        key: &'static str,
        /// Its label.
        label: &'static str,
        /// The text given.
        value: String,
        /// Why, naming the part, its unit and range.
        reason: String,
    },
    /// `mount = rod-tip` puts the block at a free end the supports do not have.
    #[error("mount = rod-tip puts the block at the compensator's free end, but boundary = {boundary} has none: set boundary = clamped-free or mount = spring")]
    MountNeedsFreeEnd {
        /// The supports.
        boundary: &'static str,
    },
    /// The solid model has a fixed end face, no tip mass and no axial load.
    #[error("compensator_model = solid has a fixed end face, no tip mass and no axial load, so it does not apply to {key} = {value}: set {key} = {needs} or compensator_model = beam")]
    SolidNotApplicable {
        /// The key that rules the solid out.
        key: &'static str,
        /// Its value (with unit).
        value: String,
        /// The value the solid needs.
        needs: &'static str,
    },
    /// The value is outside the key's range.
    #[error("{key} = {value} is out of range: {label} must be in {range}")]
    OutOfRange {
        /// The key.
        key: &'static str,
        /// Label with symbol.
        label: &'static str,
        /// The value given.
        value: String,
        /// Allowed range with unit.
        range: String,
    },
    /// Both ways of giving the damping were used.
    #[error("damping_ratio [-] and damping_ns_m [N·s/m] give the same quantity: set one of them, not both")]
    BothDamping,
    /// An argument is not `KEY=VALUE` or a query part is badly escaped.
    #[error("`{item}` is not of the form KEY=VALUE (or has a bad %-escape)")]
    Malformed {
        /// The item as given.
        item: String,
    },
    /// The friction law leaves (0, 2] within the braking.
    #[error("the friction law gives μ = {mu:.4} at {v_kmh:.1} km/h and N = {normal_force_kn:.3} kN; μ must stay in (0, 2] from standstill to initial_speed_kmh: {remedy}")]
    FrictionOutOfRange {
        /// μ found [-].
        mu: f64,
        /// At speed [km/h].
        v_kmh: f64,
        /// Normal force [kN].
        normal_force_kn: f64,
        /// What to change, naming `keys`: the keys that set μ(v) of the law's material.
        remedy: &'static str,
        /// The keys `remedy` names.
        keys: &'static [&'static str],
    },
    /// μ(v), read at the relative speed, rises within a speed the solver does not resolve.
    #[error("the friction law rises by {height:.3} in μ within {rise_speed_m_s:.2e} m/s, below the {resolution_m_s:.2e} m/s to which the solver follows the slip at rtol = {rtol:e} and atol = {atol:e} (10 (atol + rtol v), v = {v_max_m_s:.3} m/s): its events cannot follow the block held at the rise; lower rtol to at most {rtol_needed:.0e} (and atol with it), or make the rise slower ({remedy})")]
    FrictionUnresolved {
        /// How far μ rises above its standstill value [-].
        height: f64,
        /// Rise height over the steepest slope [m/s].
        rise_speed_m_s: f64,
        /// The slip's resolution 10 (atol + rtol v_max) [m/s].
        resolution_m_s: f64,
        /// The speed scale v_max [m/s].
        v_max_m_s: f64,
        /// The scenario's rtol [-].
        rtol: f64,
        /// The scenario's atol [m, m/s].
        atol: f64,
        /// An rtol (and atol) that resolves the rise [-].
        rtol_needed: f64,
        /// What to change in the law.
        remedy: &'static str,
        /// The law's keys the remedy names.
        keys: &'static [&'static str],
    },
    /// Duration × sample rate is too large a record.
    #[error("duration_s{} × sample_rate_hz = {samples:.0} samples exceeds the limit of {max}: lower sample_rate_hz [Hz] or duration_s [s]", auto_duration_s.map_or(String::new(), |t| format!(" (auto: the braking time v₀/a, {t:.1} s)")))]
    TooManySamples {
        /// Samples requested.
        samples: f64,
        /// The limit.
        max: usize,
        /// The duration `auto` gave, where it was auto [s].
        auto_duration_s: Option<f64>,
    },
}

impl ScenarioError {
    /// The keys the error names (the one out of range, the pair that clashes, …).
    pub fn keys(&self) -> Vec<&'static str> {
        match self {
            ScenarioError::UnknownKey { .. }
            | ScenarioError::UnknownPreset { .. }
            | ScenarioError::Malformed { .. } => Vec::new(),
            ScenarioError::Parse { key, .. }
            | ScenarioError::InvalidText { key, .. }
            | ScenarioError::OutOfRange { key, .. } => vec![*key],
            ScenarioError::MountNeedsFreeEnd { .. } => vec!["mount", "boundary"],
            ScenarioError::SolidNotApplicable { key, .. } => vec![*key, "compensator_model"],
            ScenarioError::BothDamping => vec!["damping_ratio", "damping_ns_m"],
            ScenarioError::FrictionOutOfRange { keys, .. } => keys.to_vec(),
            ScenarioError::FrictionUnresolved { keys, .. } => ["rtol", "atol"]
                .into_iter()
                .chain(keys.iter().copied())
                .collect(),
            ScenarioError::TooManySamples { .. } => vec!["sample_rate_hz", "duration_s"],
        }
    }
}

/// What to change when the solid model fails.
fn solid_remedy(e: &ModalError) -> &'static str {
    match e {
        ModalError::SolidBeyondBeam { .. } => {
            "lengthen compensator_length_mm [mm] or set compensator_model = beam"
        }
        _ => "solid_mesh_mm [mm] sets the mesh; compensator_model = beam avoids the solid",
    }
}

/// Any failure of the chain: a stage's own error, with the keys to change.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// Bad scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The ODE solver failed.
    #[error("{source}; {}", ode_remedy(source))]
    Ode {
        /// The solver's failure.
        source: OdeError,
    },
    /// LuGre's laboratory experiments could not be integrated (their tolerances, spans
    /// and budget are fixed: the law, N and m decide).
    #[error("LuGre's laboratory experiments failed: {source}; give the bristles damping (lugre_sigma1_s_m) or change normal_force_kn or block_mass_kg")]
    Laboratory {
        /// The solver's failure.
        source: OdeError,
    },
    /// A model's parameters are out of range (the solve's own failures are `Ode`).
    #[error("{source}; change {}", model_keys(source).join(" or "))]
    Model {
        /// The model's failure.
        source: ModelError,
    },
    /// The spectrum could not be computed.
    #[error("{source}; {}", spectrum_remedy(source))]
    Spectrum {
        /// The spectrum's failure.
        source: SpectrumError,
    },
    /// The spectrogram could not be computed.
    #[error("the spectrogram: {source}; change spectrogram_window_s [s] or spectrogram_overlap")]
    Spectrogram {
        /// The STFT's failure.
        source: SpectrogramError,
    },
    /// The stability of sliding could not be computed.
    #[error("the stability of sliding: {source}; change {}", stability_keys(source).join(" or "))]
    Stability {
        /// The stability stage's failure.
        source: StabilityError,
    },
    /// The beam model of the compensator failed.
    #[error("{source}; change elements, boundary or the rod's keys")]
    Modal {
        /// The rod's failure.
        source: ModalError,
    },
    /// The solid model of the compensator failed.
    #[error("compensator_model = solid: {source} ({})", solid_remedy(source))]
    Solid {
        /// The solid's failure.
        source: ModalError,
    },
    /// The block sits at the tip of a rod that buckles under its load.
    #[error("the compensator buckles: compensator_axial_force_kn = {axial_force_kn} kN is at or beyond its buckling load of {buckling_load_kn:.4} kN, so with mount = rod-tip the block has no stiffness (no real frequency): lower compensator_axial_force_kn [kN] or set mount = spring")]
    RodTipBuckled {
        /// The axial force [kN].
        axial_force_kn: f64,
        /// The buckling load [kN].
        buckling_load_kn: f64,
    },
    /// The mode-coupling model failed.
    #[error("mode coupling: {source}; change {}", coupling_keys(source).join(" or "))]
    ModeCoupling {
        /// The mode-coupling stage's failure.
        source: ModeCouplingError,
    },
    /// The steady states on the belt could not be computed.
    #[error("steady states: {source}; change {}", cycle_keys(source).join(" or "))]
    Cycle {
        /// The continuation's failure.
        source: physics::cycle::CycleError,
    },
    /// A map has no two numeric keys to put on its axes.
    #[error("no two numeric keys to put on the map's axes: give --x and --y")]
    NoMapAxes,
    /// A slider move was asked of a key that has no numeric slider.
    #[error("{key} has no numeric slider to move")]
    NoSlider {
        /// The key.
        key: &'static str,
    },
}

impl Error {
    /// The keys to change, as the message names them.
    pub fn keys(&self) -> Vec<&'static str> {
        match self {
            Error::Scenario(e) => e.keys(),
            Error::Ode { source } => ode_keys(source).to_vec(),
            Error::Laboratory { .. } => {
                vec!["lugre_sigma1_s_m", "normal_force_kn", "block_mass_kg"]
            }
            Error::Model { source } => model_keys(source),
            Error::Spectrum { .. } => vec!["sample_rate_hz", "duration_s"],
            Error::Spectrogram { .. } => vec!["spectrogram_window_s", "spectrogram_overlap"],
            Error::Stability { source } => stability_keys(source),
            Error::Modal { .. } => vec!["elements", "boundary"],
            Error::Solid {
                source: ModalError::SolidBeyondBeam { .. },
            } => vec!["compensator_length_mm", "compensator_model"],
            Error::Solid { .. } => vec!["solid_mesh_mm", "compensator_model"],
            Error::RodTipBuckled { .. } => vec!["compensator_axial_force_kn", "mount"],
            Error::ModeCoupling { source } => coupling_keys(source),
            Error::Cycle { source } => cycle_keys(source),
            Error::NoMapAxes => Vec::new(),
            Error::NoSlider { key } => vec![key],
        }
    }
}

/// The scenario keys that set a model's field (the block's, the wheel's, the
/// contact's, the friction law's, the driver's), by the field's own name.
fn model_keys(e: &ModelError) -> Vec<&'static str> {
    match e {
        ModelError::OutOfRange { field, .. } => field_keys(field),
        ModelError::Ode(o) => ode_keys(o).to_vec(),
        ModelError::StateLength { .. } => field_keys(""),
    }
}

/// The keys behind a failure of the steady states.
fn cycle_keys(e: &physics::cycle::CycleError) -> Vec<&'static str> {
    use physics::cycle::CycleError as C;
    match e {
        C::Model(m) => model_keys(m),
        C::NotABelt => vec!["wheel_motion"],
        C::NoSpring { .. } => vec!["stiffness_n_m"],
        C::Ode(o) => ode_keys(o).to_vec(),
        C::StuckForGood { .. } => vec!["mu_static_ratio", "stiffness_n_m"],
        C::OffSection { .. } | C::NoReturn { .. } | C::NoConvergence { .. } => {
            vec!["initial_displacement_m", "initial_velocity_m_s"]
        }
        C::Range { .. } | C::Parameter { .. } => Vec::new(),
    }
}

/// The keys that set the stability stage's field.
fn stability_keys(e: &StabilityError) -> Vec<&'static str> {
    match e {
        StabilityError::OutOfRange { field, .. } => field_keys(field),
        StabilityError::TooFewPoints { .. } => vec!["duration_s"],
    }
}

/// The keys that set the mode-coupling stage's inputs.
fn coupling_keys(e: &ModeCouplingError) -> Vec<&'static str> {
    match e {
        ModeCouplingError::OutOfRange { field, .. } => match *field {
            "mass_kg" => vec!["mc_mass_kg"],
            "k1_n_m" => vec!["mc_k1_n_m"],
            "k2_n_m" => vec!["mc_k2_n_m"],
            "preload_n" => vec!["mc_preload_kn"],
            "alpha1_deg" => vec!["mc_alpha1_deg"],
            "alpha2_deg" => vec!["mc_alpha2_deg"],
            "contact_stiffness_n_m" => vec!["mc_contact_stiffness_n_m"],
            "damping_x_ns_m" => vec!["mc_damping_x_ns_m"],
            "damping_y_ns_m" => vec!["mc_damping_y_ns_m"],
            "mu" => vec!["mu_constant", "material"],
            "wheel_speed_m_s" => vec!["initial_speed_kmh"],
            "duration_s" => vec!["duration_s"],
            "sample_rate_hz" => vec!["sample_rate_hz"],
            _ => vec![
                "mc_mass_kg",
                "mc_k1_n_m",
                "mc_k2_n_m",
                "mc_contact_stiffness_n_m",
            ],
        },
        ModeCouplingError::NoSteadySliding { .. } => {
            vec!["mu_constant", "mc_alpha1_deg", "mc_alpha2_deg"]
        }
        ModeCouplingError::Ode(o) => ode_keys(o).to_vec(),
        ModeCouplingError::Model(m) => model_keys(m),
    }
}

/// The scenario keys that set a field of the physics' inputs, by its own name.
fn field_keys(field: &str) -> Vec<&'static str> {
    let keys: &[&'static str] = match field {
        "mass_kg" => &["block_mass_kg", "mc_mass_kg"],
        "stiffness_n_m" => &["stiffness_n_m"],
        "damping_ns_m" => &["damping_ratio", "damping_ns_m"],
        "damping_x_ns_m" => &["mc_damping_x_ns_m"],
        "damping_y_ns_m" => &["mc_damping_y_ns_m"],
        "normal_force_n" => &["normal_force_kn"],
        "preload_n" => &["mc_preload_kn"],
        "contact_stiffness_n_m" => &["mc_contact_stiffness_n_m"],
        "contact.static_ratio" => &["mu_static_ratio"],
        "v0_m_s" | "wheel.v0_m_s" | "wheel.v_m_s" => &["initial_speed_kmh"],
        "deceleration_m_s2" | "wheel.deceleration_m_s2" => &["deceleration_m_s2"],
        "duration_s" => &["duration_s"],
        "sample_rate_hz" => &["sample_rate_hz"],
        "y0_m" => &["initial_displacement_m"],
        "ydot0_m_s" => &["initial_velocity_m_s"],
        "friction.mu" => &["mu_constant"],
        "friction.mu_coulomb" => &["stribeck_mu_coulomb"],
        "friction.mu_static" => &["stribeck_mu_static"],
        "friction.stribeck_speed_m_s" => &["stribeck_speed_m_s"],
        "friction.exponent" => &["stribeck_exponent"],
        "friction.viscous_s_m" => &["stribeck_viscous_s_m"],
        "friction.lugre_sigma0_1_m" => &["lugre_sigma0_1_m"],
        "friction.lugre_sigma1_s_m" => &["lugre_sigma1_s_m"],
        "friction.lugre_sigma2_s_m" => &["lugre_sigma2_s_m"],
        "friction.scale" => &["material", "mu_k1"],
        "friction.k4_kmh" => &["mu_k4"],
        "friction.k5_kmh" => &["mu_k5"],
        _ => &[
            "block_mass_kg",
            "stiffness_n_m",
            "normal_force_kn",
            "material",
        ],
    };
    keys.to_vec()
}

/// What to change when the ODE solver fails, naming the keys.
pub fn ode_remedy(e: &OdeError) -> &'static str {
    match e {
        OdeError::StepBudget { exact_substeps, .. } if *exact_substeps > 0 => {
            "set integrator = dopri5 (the exact step needs many sub-steps of each output interval where the block rings far above sample_rate_hz), raise max_steps, or shorten duration_s"
        }
        OdeError::StepBudget { .. } => "raise max_steps, loosen rtol/atol, or shorten duration_s",
        OdeError::StepSizeUnderflow { .. } => {
            "loosen rtol, lower stiffness_n_m [N/m] or raise block_mass_kg [kg]"
        }
        OdeError::Stiff { .. } => {
            "set integrator = stiff (an L-stable method for this), or lower stiffness_n_m, raise block_mass_kg, shorten duration_s, or raise max_steps"
        }
        OdeError::NonFinite { .. } => {
            "check stiffness_n_m, block_mass_kg and the friction law (material, mu_k1 … mu_k5)"
        }
        OdeError::Options(_) => "check rtol and atol",
    }
}

fn ode_keys(e: &OdeError) -> &'static [&'static str] {
    match e {
        OdeError::StepBudget { exact_substeps, .. } if *exact_substeps > 0 => {
            &["integrator", "max_steps", "duration_s"]
        }
        OdeError::StepBudget { .. } => &["max_steps", "rtol", "atol", "duration_s"],
        OdeError::StepSizeUnderflow { .. } => &["rtol", "stiffness_n_m", "block_mass_kg"],
        OdeError::Stiff { .. } => &["stiffness_n_m", "block_mass_kg", "duration_s", "max_steps"],
        OdeError::NonFinite { .. } => &["stiffness_n_m", "block_mass_kg", "material"],
        OdeError::Options(_) => &["rtol", "atol"],
    }
}

/// What to change when the spectrum cannot be computed, naming the keys.
pub fn spectrum_remedy(e: &SpectrumError) -> &'static str {
    match e {
        SpectrumError::TooShort { .. } => {
            "raise sample_rate_hz or duration_s, or avoid an immediate stick"
        }
        SpectrumError::NonFinite => "check stiffness_n_m, block_mass_kg and the friction law",
    }
}

impl From<OdeError> for Error {
    fn from(source: OdeError) -> Self {
        Error::Ode { source }
    }
}

impl From<ModelError> for Error {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::Ode(source) => Error::Ode { source },
            source => Error::Model { source },
        }
    }
}

impl From<SpectrumError> for Error {
    fn from(source: SpectrumError) -> Self {
        Error::Spectrum { source }
    }
}

impl From<SpectrogramError> for Error {
    fn from(source: SpectrogramError) -> Self {
        Error::Spectrogram { source }
    }
}

impl From<StabilityError> for Error {
    fn from(source: StabilityError) -> Self {
        Error::Stability { source }
    }
}

impl From<ModalError> for Error {
    fn from(source: ModalError) -> Self {
        match source {
            ModalError::Solid { source } => Error::Solid { source: *source },
            source => Error::Modal { source },
        }
    }
}

impl From<ModeCouplingError> for Error {
    fn from(source: ModeCouplingError) -> Self {
        Error::ModeCoupling { source }
    }
}
