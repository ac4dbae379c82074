//! Continuation of the block's periodic orbits in a parameter p, beside steady sliding.
//!
//! ```text
//! unknowns   z = (u, p),  u = y₀ − y*(p) the orbit's reach beyond steady sliding on Σ
//! equation   G(u, p) = P(y*(p) + u; p) − (y*(p) + u) = 0
//! scaled     U = u / u_s (u_s = v_b/ω, the size at which a harmonic orbit grazes),
//!            Q = p / (p_hi − p_lo)
//! ```
//! **Sliding orbits** (no stick) are followed by pseudo-arclength continuation [5]: a
//! predictor along the unit tangent t of the branch in (U, Q), then Newton's method on
//! (G = 0, t·(Z − Z_pred) = 0), with ∂G/∂u = P' − 1 from the monodromy matrix and ∂G/∂p
//! by a central difference (h = 10⁻⁷ of the range); the step grows after an easy
//! correction and halves after a failed one. A fold of cycles (P' = 1) is where the
//! tangent's p component changes sign.
//!
//! **Stick–slip orbits** have P' = 0, so ∂G/∂u = −1 and the branch is a graph over p:
//! they are followed in p itself, each point one return map away from any start whose
//! revolution sticks (the stick forgets the start), confirmed by one more revolution.
//!
//! **Grazing** joins the two: a sliding orbit's largest ẏ reaches v_b, the orbit touches
//! v_rel = 0 and from there on sticks. The branch has a corner there (P' jumps to 0),
//! where the corrector fails; the corner is found by the secant method on the mismatch
//! of the orbit through the grazing point ([`crate::cycle::graze`]), which is smooth in
//! p, and the continuation goes on along the stick–slip orbits on the side they exist.
//! Where the branch from a Hopf point finds no stick–slip orbit at all, a second branch
//! (`segment` 1) starts from a time run at an end of the range where sliding is unstable.
//!
//! **LuGre.** Its orbits are the reduced map's ([`crate::cycle::bristle`]); they have
//! no grazing corner, so the sliding branch is followed by pseudo-arclength until its
//! multiplier passes 10³ at the edge of the creep (marked as a grazing), and an orbit
//! that creeps is followed in p as the stick–slip orbits are, by Newton's method from
//! the last one (its P̃' ≈ 0). The Hopf points are the sign changes of the cubic's
//! growth rate ([`crate::cycle::Belt::hopf_indicator`]).
//!
//! **Start.** At a Hopf point in the range (a sign change of c + N μ'(v_b) on the
//! equilibrium grid, bisected): the first orbits at small fixed reach u, each solved for
//! p by the secant method from the normal form's prediction p_H − a r²/α'(p_H). With no
//! Hopf point (Coulomb friction with μ_s > μ_k has none): from the orbit that a time run
//! of the model driver reaches from the given start, at the range's first end.

mod march;
mod reading;
mod tracer;

pub use tracer::settled_section;

use super::belt::{Belt, CycleError, CycleOptions, HopfKind};
use super::shoot::{Multiplier, Orbit};
use march::State;
use tracer::Tracer;

/// Options of a continuation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuationOptions {
    /// Tolerances of each orbit.
    pub cycle: CycleOptions,
    /// Points of the equilibrium grid.
    pub equilibrium_points: usize,
    /// Points of the periodic branch it aims at over the range (more at folds).
    pub points: usize,
    /// Points at most.
    pub max_points: usize,
    /// The block's start (y [m], ẏ [m/s]) for the time run where no Hopf point starts
    /// the branch.
    pub start: (f64, f64),
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            cycle: CycleOptions::default(),
            equilibrium_points: 201,
            points: 100,
            max_points: 400,
            start: (0.0, 0.0),
        }
    }
}

/// A point of steady sliding.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EquilibriumPoint {
    /// The parameter.
    pub value: f64,
    /// max Re λ < 0.
    pub stable: bool,
    /// max Re λ [1/s].
    pub growth_rate_1_s: f64,
    /// y* = μ(v_b) N / k [m].
    pub displacement_m: f64,
}

/// A Hopf point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Hopf {
    /// The parameter.
    pub value: f64,
    /// Its type from the sign of the first Lyapunov coefficient.
    pub kind: HopfKind,
    /// The first Lyapunov coefficient a [s/m²] (module doc of [`super`]).
    pub lyapunov_coefficient: f64,
    /// The branch's own verdict: the side on which the first orbits were found says
    /// supercritical (where sliding is unstable) or subcritical (where it is stable).
    pub branch_kind: Option<HopfKind>,
}

/// A point of the periodic branch.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BranchPoint {
    /// The parameter.
    pub value: f64,
    /// Period [s].
    pub period_s: f64,
    /// Velocity amplitude about steady sliding, max |ẏ| [m/s].
    pub amplitude_m_s: f64,
    /// Largest y [m].
    pub peak_displacement_m: f64,
    /// Floquet multipliers, the trivial one (≈ 1) first (with LuGre: then the return
    /// map's larger in modulus).
    pub multipliers: [Multiplier; 2],
    /// With LuGre: the return map's other multiplier; `None` with a static law.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub bristle_multiplier: Option<Multiplier>,
    /// Largest ẏ [m/s] (v_b where the orbit sticks; below it, the margin to grazing).
    pub max_velocity_m_s: f64,
    /// Smallest ẏ [m/s].
    pub min_velocity_m_s: f64,
    /// |P'| < 1 (with LuGre: both of the return map's multipliers inside the unit
    /// circle).
    pub stable: bool,
    /// The orbit sticks (with LuGre: creeps, |v_rel| < 0.1 v_S, at some time).
    pub has_stick: bool,
    /// Time stuck per period [s] (with LuGre: time creeping).
    pub stick_time_s: f64,
    /// y₀ on the section [m] (to start a run on the orbit).
    pub section_displacement_m: f64,
    /// Which branch the point is on (0: the first followed; 1: one started from a time
    /// run where the first found no stick–slip orbit). Points of one branch join.
    pub segment: u32,
}

impl BranchPoint {
    fn of(value: f64, o: &Orbit) -> Self {
        let creep = o.revolution.bristle.map(|b| b.creep_time_s);
        BranchPoint {
            value,
            period_s: o.period_s(),
            amplitude_m_s: o.amplitude_m_s(),
            peak_displacement_m: o.peak_displacement_m(),
            multipliers: o.multipliers,
            bristle_multiplier: o.bristle_multiplier,
            max_velocity_m_s: o.revolution.max_velocity_m_s,
            min_velocity_m_s: o.revolution.min_velocity_m_s,
            stable: o.stable,
            has_stick: o.has_stick(),
            stick_time_s: creep.unwrap_or(o.revolution.stick_time_s),
            section_displacement_m: o.revolution.y0_m,
            segment: 0,
        }
    }
}

/// A special point of the branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpecialKind {
    /// Steady sliding changes stability, a branch of cycles is born.
    Hopf,
    /// The branch turns back in p (a multiplier through +1).
    Fold,
    /// A sliding orbit touches v_rel = 0 and becomes a stick–slip orbit.
    Grazing,
    /// A multiplier through −1.
    PeriodDoubling,
    /// A complex pair through the unit circle.
    Torus,
}

/// A special point and its parameter value.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Special {
    /// The parameter.
    pub value: f64,
    /// What happens there.
    pub kind: SpecialKind,
}

/// Steady sliding, the periodic branch and what lies on it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Branch {
    /// Steady sliding on a grid over the range.
    pub equilibrium: Vec<EquilibriumPoint>,
    /// The Hopf points in the range.
    pub hopf: Vec<Hopf>,
    /// The periodic branch in the order it was followed.
    pub branch: Vec<BranchPoint>,
    /// Hopf points, folds, grazings (and period doublings or tori, which this model
    /// cannot have).
    pub special: Vec<Special>,
    /// Where stable sliding and a stable cycle coexist, (from, to).
    pub hysteresis: Option<(f64, f64)>,
    /// Why the branch ends.
    pub end: String,
    /// Revolutions integrated in all.
    pub revolutions: u32,
}

/// A continuation in progress: each [`Continuer::step`] does a bounded piece of work (a
/// slice of the equilibrium grid, one branch point, one bisection of a grazing), so that
/// a page can run it between frames and show its progress.
pub struct Continuer<'a> {
    tr: Tracer<'a>,
    state: State,
    grid: Vec<(f64, f64)>,
    out: Branch,
    /// The branch being followed, and whether a time run has started one.
    segment: u32,
    run_tried: bool,
    from_lo: bool,
}

/// Equilibrium grid points per step.
const GRID_PER_STEP: usize = 50;

impl<'a> Continuer<'a> {
    /// A continuation of the periodic orbits of `make(p)` for p from `from` to `to`.
    pub fn new(
        make: Box<dyn Fn(f64) -> Result<Belt, CycleError> + 'a>,
        from: f64,
        to: f64,
        opts: &ContinuationOptions,
    ) -> Result<Self, CycleError> {
        if !(from.is_finite() && to.is_finite() && from != to) {
            return Err(CycleError::Range { from, to });
        }
        let first = make(from)?;
        Ok(Continuer {
            tr: Tracer {
                make,
                opts: *opts,
                lo: from.min(to),
                hi: from.max(to),
                u_s: first.speed_m_s().abs() / first.omega_rad_s(),
                revolutions: 0,
            },
            state: State::Equilibrium {
                next: 0,
                from_lo: from <= to,
            },
            grid: Vec::new(),
            segment: 0,
            run_tried: false,
            from_lo: from <= to,
            out: Branch {
                equilibrium: Vec::new(),
                hopf: Vec::new(),
                branch: Vec::new(),
                special: Vec::new(),
                hysteresis: None,
                end: String::new(),
                revolutions: 0,
            },
        })
    }

    /// Does the next piece of work; `Ok(false)` once the branch is complete. An error
    /// is a block the parameter's range refuses.
    pub fn step(&mut self) -> Result<bool, CycleError> {
        let state = std::mem::replace(&mut self.state, State::Done);
        if let State::Start { from_run, .. } = state {
            self.run_tried |= from_run || self.out.hopf.is_empty();
        }
        let first_new = self.out.branch.len();
        self.state = march::advance(state, &mut self.tr, &mut self.grid, &mut self.out)?;
        for b in &mut self.out.branch[first_new..] {
            b.segment = self.segment;
        }
        self.out.revolutions = self.tr.revolutions;
        // A branch from a Hopf point that found no stick–slip orbit leaves out the
        // attractor where sliding is unstable: a time run starts a second branch there.
        if matches!(self.state, State::Done)
            && !self.run_tried
            && !self.out.branch.iter().any(|b| b.has_stick)
        {
            let unstable_lo = self.out.equilibrium.first().is_some_and(|e| !e.stable);
            let unstable_hi = self.out.equilibrium.last().is_some_and(|e| !e.stable);
            if unstable_lo || unstable_hi {
                self.run_tried = true;
                self.segment += 1;
                self.out.end += "; a second branch, from a time run: ";
                self.state = State::Start {
                    from_lo: if unstable_lo {
                        true
                    } else {
                        !unstable_hi && self.from_lo
                    },
                    from_run: true,
                };
            }
        }
        if matches!(self.state, State::Done) && self.out.hysteresis.is_none() {
            self.out.hysteresis =
                reading::hysteresis(&self.tr, &self.out.branch, &self.out.special);
        }
        Ok(!matches!(self.state, State::Done))
    }

    /// Share of the work done, 0–1 (an estimate while the branch is followed).
    pub fn progress(&self) -> f64 {
        let n_eq = self.tr.opts.equilibrium_points.max(2) as f64;
        match self.state {
            State::Equilibrium { next, .. } => 0.1 * next as f64 / n_eq,
            State::Done => 1.0,
            _ => {
                let target = 1.5 * self.tr.opts.points.max(2) as f64;
                0.1 + 0.89 * (self.out.branch.len() as f64 / target).min(1.0)
            }
        }
    }

    /// What has been found so far.
    pub fn branch(&self) -> &Branch {
        &self.out
    }

    /// The result, complete once [`Continuer::step`] has returned `Ok(false)`.
    pub fn finish(self) -> Branch {
        self.out
    }
}

/// The continuation of the periodic orbits of `make(p)` for p from `from` to `to`, at
/// once.
pub fn continue_branch(
    make: &dyn Fn(f64) -> Result<Belt, CycleError>,
    from: f64,
    to: f64,
    opts: &ContinuationOptions,
) -> Result<Branch, CycleError> {
    let mut c = Continuer::new(Box::new(make), from, to, opts)?;
    while c.step()? {}
    Ok(c.finish())
}
