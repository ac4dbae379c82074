//! The numerics' own failures, each in the terms of its method: the integrator, the
//! event driver, the eigen-solvers and the spectra. They name their own fields and
//! none of the scenario's keys; the study layer adds the key to change.

use thiserror::Error;

/// The ODE solver could not finish.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OdeError {
    /// The step budget was used up.
    #[error(
        "the ODE solver used its budget of {max_steps} steps at t = {t_s:.6} s of {t_end_s:.6} s{}",
        substeps_share(*exact_substeps)
    )]
    StepBudget {
        /// Budget.
        max_steps: u32,
        /// Of the budget, the exact step's sub-steps: the steps beyond one per output
        /// interval where the block's own frequency is far above the sample rate [-].
        exact_substeps: u32,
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

impl OdeError {
    /// The error of one segment of a run that restarts (at events or kinks) restated
    /// for the whole run: the step budget and the end time are the run's, and the
    /// stiffness dates from when the run first detected it (`stiff_since_s`).
    /// `exact_substeps` are those of the run's earlier segments.
    pub fn for_whole_run(
        self,
        max_steps: u32,
        t_end_s: f64,
        stiff_since_s: Option<f64>,
        exact_substeps: u32,
    ) -> Self {
        match self {
            OdeError::StepBudget {
                t_s,
                exact_substeps: here,
                ..
            } => OdeError::StepBudget {
                max_steps,
                exact_substeps: exact_substeps + here,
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

/// What of a used budget went to the exact step's sub-steps, for the message.
fn substeps_share(exact_substeps: u32) -> String {
    if exact_substeps == 0 {
        String::new()
    } else {
        format!(" ({exact_substeps} of them the exact step's sub-steps of output intervals)")
    }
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

/// The spectrum could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpectrumError {
    /// Too few samples.
    #[error("a spectrum needs at least {min} samples ({:.6} s of record at {sample_rate_hz} Hz), and the record has {samples}", *min as f64 / sample_rate_hz)]
    TooShort {
        /// Samples available.
        samples: usize,
        /// Sample rate [Hz].
        sample_rate_hz: f64,
        /// Samples needed.
        min: usize,
    },
    /// The samples are not finite.
    #[error("the signal contains non-finite samples")]
    NonFinite,
}

/// An eigen-solver could not deliver.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EigenError {
    /// A matrix that must be positive definite is not.
    #[error("the {matrix} matrix is not positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        matrix: &'static str,
    },
    /// Subspace iteration did not converge.
    #[error("subspace iteration did not converge in {iterations} iterations")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
    },
    /// More eigenvalues lie below the limit than a problem may return.
    #[error(
        "{count} eigenvalues lie below the limit, more than the {limit} allowed: lower the limit"
    )]
    TooManyModes {
        /// Eigenvalues below the limit (Sturm count).
        count: usize,
        /// The limit on their number.
        limit: usize,
    },
    /// The Lanczos solver's eigenvalues below the limit disagree with the Sturm count.
    #[error("the Lanczos solver found {found} eigenvalues below the limit but the Sturm count says {sturm_count}: move the limit or the mesh slightly")]
    SturmMismatch {
        /// Converged values below the limit.
        found: usize,
        /// Eigenvalues below the limit by the Sturm count.
        sturm_count: usize,
    },
}

/// An interpolant's knots are not usable.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InterpError {
    /// Knots and values differ in number.
    #[error("{knots} knots but {values} values")]
    Lengths {
        /// Knots given.
        knots: usize,
        /// Values given.
        values: usize,
    },
    /// Too few knots.
    #[error("{count} points, at least {min} needed")]
    TooFew {
        /// Knots given.
        count: usize,
        /// Fewest accepted.
        min: usize,
    },
    /// A knot or value is NaN or infinite.
    #[error("point {index} is not finite")]
    NotFinite {
        /// Index of the point (from 0).
        index: usize,
    },
    /// The knots do not increase strictly.
    #[error("point {index}'s abscissa {value} does not exceed the previous {previous}")]
    NotIncreasing {
        /// Index of the point (from 0).
        index: usize,
        /// The previous knot.
        previous: f64,
        /// This knot.
        value: f64,
    },
}
