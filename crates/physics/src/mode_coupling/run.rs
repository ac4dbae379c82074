//! The nonlinear time run of the mode-coupling block on the event driver, and the
//! growth rate fitted to its envelope.

use super::*;

/// Settings of a time run of the nonlinear model on the model driver
/// ([`crate::models::CoupledBlock`]: slip, stick and loss of contact).
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingRun {
    /// μ(v).
    pub friction: FrictionCurve,
    /// The speed μ is evaluated at (the tread's, or the relative speed).
    pub speed: FrictionSpeed,
    /// The tread's motion.
    pub wheel: WheelMotion,
    /// Stick and slip, or the run ends at the first v_rel = 0.
    pub contact: Contact,
    /// Length of the run [s], in (0, ∞).
    pub duration_s: f64,
    /// Output sample rate [Hz], at least [`MIN_SAMPLES_PER_PERIOD`] per period of the
    /// fastest mode and at most [`MAX_RUN_SAMPLES`] samples in all.
    pub sample_rate_hz: f64,
    /// Initial disturbance: amplitude of the least stable mode in its larger coordinate
    /// [m], in (0, ∞).
    pub disturbance_m: f64,
    /// Solver options (defaults: rtol 1e-10, atol 1e-15).
    pub ode: Options,
}

impl CouplingRun {
    /// A 1 s run at 20 kHz from a 1 µm disturbance on a tread at constant
    /// `wheel_speed_m_s` [m/s], μ at the relative speed, stick with μ_s = μ(0), tight
    /// tolerances.
    pub fn new(friction: FrictionCurve, wheel_speed_m_s: f64) -> Self {
        CouplingRun {
            friction,
            speed: FrictionSpeed::Relative,
            wheel: WheelMotion::Constant {
                v_m_s: wheel_speed_m_s,
            },
            contact: Contact::StickSlip { static_ratio: 1.0 },
            duration_s: 1.0,
            sample_rate_hz: 20_000.0,
            disturbance_m: 1e-6,
            ode: Options {
                rtol: 1e-10,
                atol: 1e-15,
                max_steps: 2_000_000,
                ..Options::default()
            },
        }
    }
}

/// A time run of the nonlinear model, uniformly sampled at t_k = k / f_s.
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingResponse {
    /// The run: the [`CoupledColumn`]s, phases and events.
    pub run: Run<Phase, CoupledColumn>,
    /// Steady-sliding x at t = 0 [m].
    pub equilibrium_x_m: f64,
    /// Steady-sliding y at t = 0 [m].
    pub equilibrium_y_m: f64,
    /// Steady-sliding N at t = 0 [N].
    pub equilibrium_normal_force_n: f64,
    /// μ of steady sliding at t = 0 [-].
    pub mu_steady: f64,
    /// Re λ of the least stable mode of the linearisation at t = 0 [1/s] (the
    /// disturbed mode).
    pub predicted_growth_rate_1_s: f64,
    /// |Im λ|/2π of that mode [Hz].
    pub predicted_frequency_hz: f64,
    /// Growth rate fitted to the envelope while the amplitude is small and the block
    /// still in its first phase, before it first sticks or leaves the tread [1/s]
    /// (module doc); `None` with fewer than [`MIN_FIT_PEAKS`] peaks in the window.
    pub measured_growth_rate_1_s: Option<f64>,
    /// Peaks used by the fit.
    pub fit_peaks: usize,
    /// Time of the last peak used by the fit [s].
    pub fit_end_s: Option<f64>,
    /// When the block first left the tread [s].
    pub contact_lost_s: Option<f64>,
    /// When it first stuck [s] (with `Contact::StopAtStick`, where the run ended).
    pub first_stick_s: Option<f64>,
    /// Stick intervals.
    pub stick_count: usize,
    /// Share of the record spent in stick [-].
    pub stick_fraction: f64,
    /// Share of the record spent out of contact [-].
    pub separated_fraction: f64,
}

impl CouplingResponse {
    /// Column `c` of the run.
    pub fn col(&self, c: CoupledColumn) -> &[f64] {
        self.run.series.col(c)
    }
}

/// Least-squares growth rate from the peaks of |s| (module doc): (σ [1/s], peaks used,
/// time of the last peak [s]). The peaks run up to `limit` and down to
/// [`FIT_FLOOR_FRACTION`] of the largest before them.
pub(super) fn fit_growth(t: &[f64], s: &[f64], limit: f64) -> (Option<f64>, usize, Option<f64>) {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let mut largest = 0.0f64;
    for k in 1..s.len().saturating_sub(1) {
        let (a, b, c) = (s[k - 1].abs(), s[k].abs(), s[k + 1].abs());
        if !(b >= a && b > c && a > 0.0 && c > 0.0) {
            continue;
        }
        if b > limit || b < FIT_FLOOR_FRACTION * largest {
            break;
        }
        largest = largest.max(b);
        let (la, lb, lc) = (a.ln(), b.ln(), c.ln());
        let den = la - 2.0 * lb + lc;
        let (off, peak) = if den < 0.0 {
            let off = 0.5 * (la - lc) / den;
            (off, lb - 0.25 * (la - lc) * off)
        } else {
            (0.0, lb)
        };
        let dt = t[k + 1] - t[k];
        pts.push((t[k] + off * dt, peak));
    }
    if pts.len() < MIN_FIT_PEAKS {
        return (None, pts.len(), pts.last().map(|p| p.0));
    }
    let n = pts.len() as f64;
    let tm = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let lm = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for &(ti, li) in &pts {
        sxy += (ti - tm) * (li - lm);
        sxx += (ti - tm) * (ti - tm);
    }
    (Some(sxy / sxx), pts.len(), pts.last().map(|p| p.0))
}

/// The speed over which μ(v) bends near `v_m_s` [m/s]: |μ'| / |μ''| (for the
/// exponential fall μ_k + (μ_s − μ_k) e^{−v/v_s} it is v_s), μ'' by a central
/// difference of the closed-form μ'; infinite for a straight law.
fn bend_speed_m_s(curve: &FrictionCurve, v_m_s: f64) -> f64 {
    let h = 1e-4 * v_m_s.abs().max(1e-3);
    let d2 = (curve.dmu_dv(v_m_s + h) - curve.dmu_dv((v_m_s - h).max(0.0)))
        / (v_m_s + h - (v_m_s - h).max(0.0));
    let d1 = curve.dmu_dv(v_m_s).abs();
    if d2 == 0.0 || !d2.is_finite() {
        f64::INFINITY
    } else {
        d1 / d2.abs()
    }
}

/// Runs the nonlinear model (module doc; slip, stick and contact loss on the model
/// driver) from steady sliding at t = 0 disturbed along its least stable mode.
pub fn run_response(
    input: &ModeCouplingInput,
    run: &CouplingRun,
) -> Result<CouplingResponse, ModeCouplingError> {
    input.validate()?;
    let positive = |field, label, unit, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(out_of_range(field, label, unit, v, "(0, ∞)"))
        }
    };
    positive("duration_s", "run length", "s", run.duration_s)?;
    positive(
        "disturbance_m",
        "initial disturbance",
        "m",
        run.disturbance_m,
    )?;
    let v_w = run.wheel.speed_m_s(0.0);
    positive("wheel_speed_m_s", "tread speed v_w at t = 0", "m/s", v_w)?;
    let SteadySliding {
        mu: mu0,
        equilibrium_m: [x_eq, y_eq],
        normal_force_n: n_eq,
        lin,
    } = input.steady_sliding(run)?;
    let f_max_hz = lin
        .eigenvalues(mu0)
        .iter()
        .map(|e| e.modulus_1_s())
        .fold(0.0, f64::max)
        / std::f64::consts::TAU;
    let min_rate = MIN_SAMPLES_PER_PERIOD * f_max_hz;
    let max_rate = MAX_RUN_SAMPLES as f64 / run.duration_s;
    if !(run.sample_rate_hz >= min_rate && run.sample_rate_hz <= max_rate) {
        return Err(out_of_range(
            "sample_rate_hz",
            "output sample rate",
            "Hz",
            run.sample_rate_hz,
            format!("[{min_rate:.1}, {max_rate:.1}] (at least {MIN_SAMPLES_PER_PERIOD} samples per period of the fastest mode, {f_max_hz:.2} Hz, and at most {MAX_RUN_SAMPLES} samples)"),
        ));
    }

    let (lambda, phi) = lin.leading_mode(mu0);
    let eps = run.disturbance_m;
    let model = input.block(
        run,
        [
            x_eq + eps * phi[0].re,
            y_eq + eps * phi[1].re,
            eps * (lambda * phi[0]).re,
            eps * (lambda * phi[1]).re,
        ],
    );
    let out = models::simulate(&model, run.duration_s, run.sample_rate_hz, &run.ode).map_err(
        |e| match e {
            ModelError::Ode(o) => ModeCouplingError::Ode(o),
            other => ModeCouplingError::Model(other),
        },
    )?;

    let share = |kind: Phase| {
        out.phases
            .iter()
            .filter(|p| p.kind == kind)
            .map(|p| p.duration_s())
            .fold(0.0, |a, d| a + d)
            / run.duration_s
    };
    let first = |kind: Phase| {
        out.phases
            .iter()
            .find(|p| p.kind == kind)
            .map(|p| p.start_s)
    };
    let stick_count = out.phases.iter().filter(|p| p.kind == Phase::Stick).count();
    let first_stick_s = first(Phase::Stick).or_else(|| {
        out.events
            .iter()
            .find(|e| e.name == "v_rel_zero")
            .map(|e| e.t_s)
    });

    // Amplitude (in the mode's larger coordinate) at which the model stops being
    // linear: N = 0, v_rel = 0, or ẋ of the order of the speed over which μ(v) bends.
    let mut a_lin = f64::INFINITY;
    if phi[1].norm() > 0.0 {
        a_lin = a_lin.min(n_eq / (lin.kc * phi[1].norm()));
    }
    let xdot_per_amp = (lambda * phi[0]).norm();
    if xdot_per_amp > 0.0 {
        a_lin = a_lin.min(v_w / xdot_per_amp);
        let curvature = bend_speed_m_s(&run.friction, v_w);
        if run.speed == FrictionSpeed::Relative && curvature.is_finite() {
            a_lin = a_lin.min(curvature / xdot_per_amp);
        }
    }
    let series = &out.series;
    let (signal, eq) = if phi[0].norm() >= phi[1].norm() {
        (series.col(CoupledColumn::X), x_eq)
    } else {
        (series.col(CoupledColumn::Y), y_eq)
    };
    // The linearisation holds until the first phase change at the latest: a stick or
    // a flight ends it whatever the amplitude (a braked wheel's v_w falls below the
    // limit taken at t = 0 above, so the block may stick at a smaller amplitude).
    let t = series.col(CoupledColumn::Time);
    let linear_until_s = out.phases.first().map_or(f64::INFINITY, |p| p.end_s);
    let n = t.partition_point(|&tk| tk < linear_until_s);
    let dev: Vec<f64> = signal[..n].iter().map(|v| v - eq).collect();
    let (measured, fit_peaks, fit_end_s) =
        fit_growth(&t[..n], &dev, SMALL_AMPLITUDE_FRACTION * a_lin);

    Ok(CouplingResponse {
        equilibrium_x_m: x_eq,
        equilibrium_y_m: y_eq,
        equilibrium_normal_force_n: n_eq,
        mu_steady: mu0,
        predicted_growth_rate_1_s: lambda.re,
        predicted_frequency_hz: lambda.im.abs() / std::f64::consts::TAU,
        measured_growth_rate_1_s: measured,
        fit_peaks,
        fit_end_s,
        contact_lost_s: first(Phase::Separated),
        first_stick_s,
        stick_count,
        stick_fraction: share(Phase::Stick),
        separated_fraction: share(Phase::Separated),
        run: out,
    })
}
