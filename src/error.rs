//! Typed errors of every stage. Messages name the key, its unit and its allowed range,
//! or the time and quantity at which a solve failed, and what to change.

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
    #[error("the friction law gives μ = {mu:.4} at {v_kmh:.1} km/h and N = {normal_force_kn:.3} kN; μ must stay in (0, 2] from standstill to initial_speed_kmh: with material = custom, raise mu_k5 [km/h] or lower mu_k1 [-] or mu_k4 [km/h]")]
    FrictionOutOfRange {
        /// μ found [-].
        mu: f64,
        /// At speed [km/h].
        v_kmh: f64,
        /// Normal force [kN].
        normal_force_kn: f64,
    },
    /// Duration × sample rate is too large a record.
    #[error("duration_s × sample_rate_hz = {samples:.0} samples exceeds the limit of {max}: lower sample_rate_hz [Hz] or duration_s [s]")]
    TooManySamples {
        /// Samples requested.
        samples: f64,
        /// The limit.
        max: usize,
    },
}

/// The ODE solver could not finish.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OdeError {
    /// The step budget was used up.
    #[error(
        "the ODE solver used its budget of {max_steps} steps at t = {t_s:.6} s of {t_end_s:.6} s"
    )]
    StepBudget {
        /// Budget.
        max_steps: u32,
        /// Time reached [s].
        t_s: f64,
        /// Intended end time [s].
        t_end_s: f64,
    },
    /// The step size fell below what floating point resolves.
    #[error("the ODE step size fell to {h_s:e} s at t = {t_s:.6} s: the problem is too stiff or singular there")]
    StepSizeUnderflow {
        /// Time [s].
        t_s: f64,
        /// Step [s].
        h_s: f64,
    },
    /// The step budget ran out on a problem Hairer's test found stiff.
    #[error("the problem is stiff from t = {since_s:.6} s on (h·λ ≈ {h_lambda:.2}, the explicit method's stability limit), and the solver used its budget of {max_steps} steps at t = {t_s:.6} s of {t_end_s:.6} s")]
    Stiff {
        /// Time the stiffness was detected [s].
        since_s: f64,
        /// Estimated |h λ|.
        h_lambda: f64,
        /// Budget.
        max_steps: u32,
        /// Time reached [s].
        t_s: f64,
        /// Intended end time [s].
        t_end_s: f64,
    },
    /// The right-hand side produced a NaN or infinity.
    #[error("the solution became non-finite at t = {t_s:.6} s")]
    NonFinite {
        /// Time [s].
        t_s: f64,
    },
    /// The solver options are invalid.
    #[error("invalid solver option: {0}")]
    Options(&'static str),
}

/// The spectrum could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpectrumError {
    /// Too few samples.
    #[error("the record has {samples} samples ({duration_s:.6} s of sliding); a spectrum needs at least {min}")]
    TooShort {
        /// Samples available.
        samples: usize,
        /// Length of the record [s].
        duration_s: f64,
        /// Samples needed.
        min: usize,
    },
    /// The samples are not finite.
    #[error("the signal contains non-finite samples")]
    NonFinite,
}

/// The modal analysis could not be done.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModalError {
    /// No free degree of freedom remains after the supports.
    #[error(
        "{boundary} with {elements} element(s) leaves no free degree of freedom: use more elements"
    )]
    NoFreeDof {
        /// Boundary name.
        boundary: &'static str,
        /// Element count.
        elements: u32,
    },
    /// The mass or stiffness matrix is not positive definite.
    #[error("the {matrix} matrix is not positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        matrix: &'static str,
    },
    /// The block sits on a rod that buckles under its load.
    #[error("the compensator buckles: compensator_axial_force_kn = {axial_force_kn} kN is at or beyond its buckling load of {buckling_load_kn:.4} kN, so with mount = rod-tip the block has no stiffness (no real frequency): lower compensator_axial_force_kn [kN] or set mount = spring")]
    Buckled {
        /// The axial force [kN].
        axial_force_kn: f64,
        /// The buckling load [kN].
        buckling_load_kn: f64,
    },
    /// Subspace iteration did not converge.
    #[error("subspace iteration did not converge in {iterations} iterations")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
    },
    /// The solid model (`compensator_model = solid`) could not be solved.
    #[error("compensator_model = solid: {reason} (solid_mesh_mm [mm] sets the mesh; compensator_model = beam avoids the solid)")]
    SolidFailed {
        /// What the solid model reported.
        reason: String,
    },
    /// The solid mesh is larger than the chain allows for one run.
    #[error("compensator_model = solid with solid_mesh_mm = {mesh_mm} mm needs about {entries} stored entries per matrix, more than the {limit} a run may take: raise solid_mesh_mm [mm] or shorten the rod")]
    SolidTooCostly {
        /// Estimated profile entries of one matrix.
        entries: usize,
        /// The chain's limit.
        limit: usize,
        /// Element size asked for [mm].
        mesh_mm: f64,
    },
    /// A field of the solid model's input is out of range.
    #[error("{field} = {value} is out of range: it must be {range}")]
    SolidOutOfRange {
        /// Field name with unit suffix (e.g. `mesh_mm`, `segments[1].diameter_mm`).
        field: String,
        /// The value given.
        value: f64,
        /// Allowed range with unit.
        range: String,
    },
    /// The solid mesh would need too much memory.
    #[error("a {mesh_mm} mm mesh needs about {entries} stored entries per matrix, more than the {limit} allowed: raise mesh_mm [mm]")]
    SolidTooLarge {
        /// Estimated profile entries of one matrix.
        entries: usize,
        /// The limit.
        limit: usize,
        /// Element size asked for [mm].
        mesh_mm: f64,
    },
    /// More modes lie below the frequency limit than a problem may return.
    #[error("harmonic {harmonic} has {count} modes below max_frequency_hz, more than the {limit} allowed: lower max_frequency_hz [Hz]")]
    TooManyModes {
        /// Harmonic n.
        harmonic: u32,
        /// Modes below the limit (Sturm count).
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// The eigensolver's modes below the limit disagree with the Sturm count.
    #[error("harmonic {harmonic}: the Lanczos solver found {found} modes below max_frequency_hz but the Sturm count says {sturm_count}: change mesh_mm [mm] or max_frequency_hz [Hz] slightly")]
    SturmMismatch {
        /// Harmonic n.
        harmonic: u32,
        /// Converged modes below the limit.
        found: usize,
        /// Eigenvalues below the limit by the Sturm count.
        sturm_count: usize,
    },
}

/// A model's parameters or a run's request are out of range, or the solve failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A parameter is outside its range.
    #[error("{field} = {value} is out of range: it must be {range}")]
    OutOfRange {
        /// Field name with unit suffix.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Allowed range with unit.
        range: &'static str,
    },
    /// The model's initial state has the wrong length.
    #[error("the initial state has {got} components, the model declares {dim}")]
    StateLength {
        /// Declared dimension.
        dim: usize,
        /// Length of the initial state.
        got: usize,
    },
    /// The ODE solver failed.
    #[error(transparent)]
    Ode(#[from] OdeError),
}

impl From<OdeError> for Error {
    fn from(source: OdeError) -> Self {
        let remedy = crate::scenario::keys::ode_remedy(&source);
        Error::Ode { source, remedy }
    }
}

impl From<SpectrumError> for Error {
    fn from(source: SpectrumError) -> Self {
        let remedy = crate::scenario::keys::spectrum_remedy(&source);
        Error::Spectrum { source, remedy }
    }
}

/// Any failure of the chain.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// Bad scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// ODE failure, with what to change (named by the key table).
    #[error("{source}; {remedy}")]
    Ode {
        /// The solver's failure.
        source: OdeError,
        /// Which keys to change.
        remedy: &'static str,
    },
    /// Spectrum failure, with what to change.
    #[error("{source}; {remedy}")]
    Spectrum {
        /// The spectrum's failure.
        source: SpectrumError,
        /// Which keys to change.
        remedy: &'static str,
    },
    /// Modal failure.
    #[error(transparent)]
    Modal(#[from] ModalError),
    /// A study's stage failed (the message says which).
    #[error("{0}")]
    Study(String),
    /// A model's parameters (the solve's own failures are `Ode`).
    #[error(transparent)]
    Model(ModelError),
}

impl OdeError {
    /// The error of one segment of a run that restarts (at events or kinks) restated
    /// for the whole run: the step budget and the end time are the run's, and the
    /// stiffness dates from when the run first detected it (`stiff_since_s`).
    pub fn for_whole_run(self, max_steps: u32, t_end_s: f64, stiff_since_s: Option<f64>) -> Self {
        match self {
            OdeError::StepBudget { t_s, .. } => OdeError::StepBudget {
                max_steps,
                t_s,
                t_end_s,
            },
            OdeError::Stiff {
                since_s,
                h_lambda,
                t_s,
                ..
            } => OdeError::Stiff {
                since_s: stiff_since_s.unwrap_or(since_s),
                h_lambda,
                max_steps,
                t_s,
                t_end_s,
            },
            other => other,
        }
    }
}

impl ModelError {
    /// `Ok` if `value` is finite and `ok`, else the out-of-range error naming `field`
    /// and its allowed `range` (with unit).
    pub fn require(
        field: &'static str,
        value: f64,
        ok: bool,
        range: &'static str,
    ) -> Result<(), ModelError> {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(ModelError::OutOfRange {
                field,
                value,
                range,
            })
        }
    }
}

impl From<ModelError> for Error {
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::Ode(o) => o.into(),
            other => Error::Model(other),
        }
    }
}
