//! The contact's invariants, checked on every sample of a record by code that shares
//! nothing with the models: it reads only the output columns.
//!
//! ```text
//! slip      (phase 0): F · v_rel ≥ 0 wherever |v_rel| > tol_v   friction opposes the slide
//! stick     (phase 1): v_rel = 0 and |F| ≤ μ_h N + tol_F         the contact carries F
//!   μ_h = μ_s, or max(μ_s, μ(v_w)) with μ read at the wheel speed: a law that rises
//!   above μ_s holds the block in Filippov's sliding mode up to its kinetic value
//! separated (phase 2): F = 0 (and N = 0)                          no contact, no friction
//! tol_v = 10 (atol + rtol |ẏ|)       ten times the event's noise level
//! tol_F = 10 k (atol + rtol |y|) + 10⁻⁹ μ_s N
//! ```
//! Ten, because the dense output is as accurate as the tolerances make it, and a few
//! times ν is what a loose atol allows right after a restart at a tangency (measured:
//! 4.2 ν at atol = 0.023 m/s); a phase the driver got wrong breaks it by orders of
//! magnitude (10⁹ ν in the bug this guards against).
//!
//! With [`Forces`], the sizes too, from the law written out in `common::block` and the
//! record's own columns:
//!
//! ```text
//! slip:   |F| = μ(v_s) N,  v_s = v_rel or v_w          to 10⁻⁹ μ N
//! stick:  F = R = m dv_w/dt + c v_w + k y               to 10⁻⁹ of its terms' sizes summed
//! ```

use numerics::series::{Columns, Series};

/// What a record must satisfy, and the solver tolerances that set the slack.
pub struct Contact<'a> {
    /// Static limit μ_s [-] (μ_s N is the largest force a stick carries).
    pub mu_static: f64,
    /// μ as a function of the wheel speed [m/s], where the law is read there: a stick
    /// then carries up to max(μ_s, μ(v_w)) N.
    pub kinetic_at_wheel: Option<&'a dyn Fn(f64) -> f64>,
    /// Normal force N [N] when the record has no `normal_force_n` column.
    pub normal_force_n: f64,
    /// Stiffness seen by the stick limit [N/m] (its noise is k times that of y).
    pub stiffness_n_m: f64,
    /// Solver rtol [-].
    pub rtol: f64,
    /// Solver atol [m, m/s].
    pub atol: f64,
    /// Name of the velocity column whose noise sets tol_v (`ydot_m_s` or `xdot_m_s`).
    pub velocity: &'static str,
    /// Name of the displacement column whose noise sets tol_F (`y_m` or `x_m`).
    pub displacement: &'static str,
}

/// A column by its CSV header: the checker reads the record as a CSV reader would.
fn col<'a, C: Columns>(s: &'a Series<C>, name: &str) -> Result<&'a [f64], String> {
    s.by_name(name).ok_or_else(|| format!("no column {name}"))
}

/// Every violated sample as a line of text (empty when the record is sound).
pub fn violations<C: Columns>(s: &Series<C>, c: &Contact) -> Result<Vec<String>, String> {
    let t = col(s, "t_s")?;
    let v_rel = col(s, "v_rel_m_s")?;
    let f = col(s, "friction_n")?;
    let phase = col(s, "phase")?;
    let v = col(s, c.velocity)?;
    let y = col(s, c.displacement)?;
    let normal = s.by_name("normal_force_n");
    let v_wheel = col(s, "v_wheel_m_s")?;
    let mut out = Vec::new();
    for k in 0..s.len() {
        let n = normal.map_or(c.normal_force_n, |col| col[k]);
        let tol_v = 10.0 * (c.atol + c.rtol * v[k].abs());
        let hold = c
            .kinetic_at_wheel
            .map_or(c.mu_static, |mu| c.mu_static.max(mu(v_wheel[k])));
        let limit = hold * n;
        let tol_f = 10.0 * c.stiffness_n_m * (c.atol + c.rtol * y[k].abs()) + 1e-9 * limit;
        let p = phase[k];
        let bad = if p == 0.0 {
            v_rel[k].abs() > tol_v && f[k] * v_rel[k] < 0.0
        } else if p == 1.0 {
            v_rel[k] != 0.0 || f[k].abs() > limit + tol_f
        } else if p == 2.0 {
            f[k] != 0.0 || normal.is_some_and(|col| col[k] != 0.0)
        } else {
            true
        };
        if bad {
            out.push(format!(
                "t = {} s, phase {}: v_rel = {:e} m/s, F = {:e} N, μ_h N = {:e} N",
                t[k], phase[k], v_rel[k], f[k], limit
            ));
        }
    }
    Ok(out)
}

/// The violations of a record as a test failure message (first five and the count).
pub fn check<C: Columns>(s: &Series<C>, c: &Contact) -> Result<(), String> {
    report(
        &violations(s, c)?,
        s.len(),
        "break the contact's invariants",
    )
}

/// `bad` samples of `n` as a failure message: their count and the first five.
fn report(bad: &[String], n: usize, what: &str) -> Result<(), String> {
    if bad.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} of {n} samples {what}, first: {}",
        bad.len(),
        bad[..bad.len().min(5)].join("; ")
    ))
}

/// The force laws a record's friction column must follow, beside [`Contact`]'s bounds.
pub struct Forces<'a> {
    /// μ as a function of the speed it is read at [m/s] (the law written out in
    /// `common::block`, not the model's).
    pub mu: &'a dyn Fn(f64) -> f64,
    /// μ is read at v_rel (else at v_w).
    pub at_relative: bool,
    /// The stick's reaction R [N] at (t [s], v_w [m/s], y [m]), or `None` where the
    /// record's model has more coordinates than the 1-DOF block's.
    pub reaction: Option<&'a dyn Fn(f64, f64, f64) -> (f64, f64)>,
}

/// Every sample whose friction force is not the law's, as a line of text: |F| = μ(v_s) N
/// in slip, and F = R in stick, where `forces.reaction` gives R and the sum of its terms'
/// sizes.
pub fn force_violations<C: Columns>(
    s: &Series<C>,
    c: &Contact,
    forces: &Forces,
) -> Result<Vec<String>, String> {
    let t = col(s, "t_s")?;
    let v_rel = col(s, "v_rel_m_s")?;
    let f = col(s, "friction_n")?;
    let phase = col(s, "phase")?;
    let y = col(s, c.displacement)?;
    let normal = s.by_name("normal_force_n");
    let v_wheel = col(s, "v_wheel_m_s")?;
    let mut out = Vec::new();
    for k in 0..s.len() {
        let n = normal.map_or(c.normal_force_n, |col| col[k]);
        let (want, tol) = if phase[k] == 0.0 {
            let v_s = if forces.at_relative {
                v_rel[k]
            } else {
                v_wheel[k]
            };
            let mu_n = (forces.mu)(v_s) * n;
            (mu_n, 1e-9 * mu_n)
        } else if phase[k] == 1.0 {
            match forces.reaction {
                Some(r) => {
                    let (r, size) = r(t[k], v_wheel[k], y[k]);
                    (r, 1e-9 * size)
                }
                None => continue,
            }
        } else {
            continue;
        };
        let got = if phase[k] == 0.0 { f[k].abs() } else { f[k] };
        if (got - want).abs() > tol + 1e-12 {
            out.push(format!(
                "t = {} s, phase {}: F = {:e} N, the law's {:e} N",
                t[k], phase[k], f[k], want
            ));
        }
    }
    Ok(out)
}

/// [`force_violations`] as a test failure message (first five and the count).
pub fn check_forces<C: Columns>(s: &Series<C>, c: &Contact, forces: &Forces) -> Result<(), String> {
    report(
        &force_violations(s, c, forces)?,
        s.len(),
        "have a friction force that is not the law's",
    )
}
