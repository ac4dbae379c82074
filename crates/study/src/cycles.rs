//! Steady states over one key: steady sliding, the Hopf point, the periodic branch and
//! its special points, continued in any numeric key of a scenario
//! ([`physics::cycle`] has the method). Values are in the key's own unit (km/h for
//! `initial_speed_kmh`).
//!
//! Steady states need the surface at a constant speed. A braking scenario is studied
//! frozen: its wheel is held at each speed as a belt (`frozen = true` in the result), so
//! that the diagram over `initial_speed_kmh` says where a stop would enter and leave
//! stick–slip if it braked slowly.

use serde::{Deserialize, Serialize};

use physics::cycle::continuation::{EquilibriumPoint, Hopf};
use physics::cycle::sweep::{run_one, SweepPoint};
use physics::cycle::{Belt, BranchPoint, ContinuationOptions, Continuer, CycleError, Special};

use crate::engine::setup;
use crate::error::Error;
use crate::inputs;
use crate::scenario::{fmt_num, KeySpec, Kind, Scenario, Value, WheelMode};

mod task;
pub use task::{DiagramTask, DiagramTaskError};

/// A continuation asked for: the key and its range.
#[derive(Clone, Copy, Debug)]
pub struct Request {
    /// The key continued in.
    pub key: &'static KeySpec,
    /// Start of the range [the key's unit].
    pub from: f64,
    /// End of the range [the key's unit].
    pub to: f64,
    /// Branch points aimed at.
    pub points: usize,
    /// Runs of each brute-force sweep (up and down), none if 0.
    pub sweep_runs: usize,
}

impl Request {
    /// Parses `KEY=LO:HI` (a numeric key, LO and HI in its range, LO ≠ HI).
    pub fn parse(text: &str, points: usize) -> Result<Self, String> {
        let (k, range) = text
            .split_once('=')
            .ok_or_else(|| format!("`{text}` is not of the form KEY=LO:HI"))?;
        let key = KeySpec::find(k.trim()).map_err(|e| e.to_string())?;
        if !crate::map::is_numeric(key) {
            return Err(format!(
                "{} is not a number: continuation needs a numeric key",
                key.key
            ));
        }
        let (lo, hi) = range
            .split_once(':')
            .ok_or_else(|| format!("`{range}` is not of the form LO:HI"))?;
        let num = |t: &str| match key.parse(t).map_err(|e| e.to_string())? {
            Value::Real(x) => Ok(x),
            Value::Count(c) => Ok(f64::from(c)),
            _ => Err(format!("{} needs numbers, not auto", key.key)),
        };
        let (from, to) = (num(lo)?, num(hi)?);
        if from == to {
            return Err(format!("{}: the range {lo}:{hi} is empty", key.key));
        }
        Ok(Request {
            key,
            from,
            to,
            points,
            sweep_runs: 0,
        })
    }
}

impl Request {
    /// The page's default for `key` around `s`: the belt speed from a twentieth to five
    /// times the scenario's (where sliding turns unstable and where stick–slip ends lie
    /// for the presets), any other key over its slider's span (its lower end above zero
    /// on a log slider).
    pub fn default_for(s: &Scenario, key: &'static KeySpec, points: usize) -> Self {
        let (from, to) = if key.key == "initial_speed_kmh" && s.initial_speed_kmh > 0.0 {
            (
                s.initial_speed_kmh / 20.0,
                (5.0 * s.initial_speed_kmh).min(400.0),
            )
        } else {
            (key.slider.lo, key.slider.hi)
        };
        Request {
            key,
            from,
            to,
            points,
            sweep_runs: 0,
        }
    }
}

/// The Hopf point as reported.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HopfPoint {
    /// The key's value there.
    pub value: f64,
    /// supercritical | subcritical | degenerate, from the first Lyapunov coefficient.
    pub kind: physics::cycle::HopfKind,
    /// The first Lyapunov coefficient a [s/m²].
    pub lyapunov_coefficient: f64,
    /// The kind that the side the branch leaves on says (the cross-check).
    pub branch_kind: Option<physics::cycle::HopfKind>,
}

impl From<Hopf> for HopfPoint {
    fn from(h: Hopf) -> Self {
        HopfPoint {
            value: h.value,
            kind: h.kind,
            lyapunov_coefficient: h.lyapunov_coefficient,
            branch_kind: h.branch_kind,
        }
    }
}

/// A range of the key's values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// From [the key's unit].
    pub from: f64,
    /// To [the key's unit].
    pub to: f64,
}

/// The steady states over the key (`brakevib continue --json` prints it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Continuation {
    /// The key (not read back from JSON: [`DiagramTask::read`] sets it).
    #[serde(skip_deserializing)]
    pub key: &'static str,
    /// Its unit (as the key).
    #[serde(skip_deserializing)]
    pub unit: &'static str,
    /// A braking scenario studied with its wheel frozen at each speed.
    pub frozen: bool,
    /// Steady sliding over the range.
    pub equilibrium: Vec<EquilibriumPoint>,
    /// The first Hopf point in the range, if any.
    pub hopf: Option<HopfPoint>,
    /// Every Hopf point in the range.
    pub hopf_points: Vec<HopfPoint>,
    /// The periodic branch, in the order it was followed.
    pub branch: Vec<BranchPoint>,
    /// Hopf points, folds, grazings (period doubling and tori cannot occur here).
    pub special: Vec<Special>,
    /// Where stable sliding and a stable cycle coexist.
    pub hysteresis: Option<Range>,
    /// Why the branch ends.
    pub end: String,
    /// Revolutions integrated.
    pub revolutions: u32,
    /// The brute-force sweeps, where asked for.
    pub sweep: Option<Sweeps>,
}

/// Time runs over the range, each from the state the previous one ended in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sweeps {
    /// From the range's low end up.
    pub up: Vec<SweepPoint>,
    /// From the high end down.
    pub down: Vec<SweepPoint>,
}

/// Natural periods each sweep run lasts at least.
pub const SWEEP_PERIODS: f64 = 60.0;

/// The scenario at `value` of `key`, as a belt.
pub fn point_scenario(base: &Scenario, key: &KeySpec, value: f64) -> Result<Scenario, Error> {
    let mut s = base.clone();
    let text = match key.kind {
        Kind::Count { .. } => format!("{}", value.round()),
        _ => fmt_num(value),
    };
    s.set(key.key, &text)?;
    s.wheel_motion = WheelMode::Constant;
    s.validate()?;
    Ok(s)
}

/// The block on its belt at `value` of `key`.
pub fn belt_at(base: &Scenario, key: &KeySpec, value: f64) -> Result<Belt, Error> {
    let s = point_scenario(base, key, value)?;
    let st = setup(&s)?;
    Belt::of(&inputs::oscillator(&s, &st.model)).map_err(|source| Error::Cycle { source })
}

/// The continuation `req` around scenario `s`, at once (the command line's).
pub fn continuation(s: &Scenario, req: &Request) -> Result<Continuation, Error> {
    let mut job = Job::new(s, *req)?;
    while job.step()? {}
    Ok(job.snapshot())
}

/// A continuation and its sweeps computed a bounded piece at a time, so that the page
/// can run it between frames with a progress bar: [`Job::step`] does one piece (a
/// slice of the equilibrium grid, one branch point, one bisection, one sweep run).
pub struct Job {
    req: Request,
    frozen: bool,
    start: (f64, f64),
    make: std::rc::Rc<dyn Fn(f64) -> Result<Belt, CycleError>>,
    continuer: Continuer<'static>,
    done: bool,
    up: Vec<f64>,
    down: Vec<f64>,
    sweeps: Sweeps,
}

impl Job {
    /// A job for `req` around `s`; refused, with the keys to change, where an end of the
    /// range has no valid block.
    pub fn new(s: &Scenario, req: Request) -> Result<Self, Error> {
        belt_at(s, req.key, req.from)?;
        belt_at(s, req.key, req.to)?;
        let base = s.clone();
        let key = req.key;
        let make: std::rc::Rc<dyn Fn(f64) -> Result<Belt, CycleError>> =
            std::rc::Rc::new(move |v: f64| {
                belt_at(&base, key, v).map_err(|e| CycleError::Parameter {
                    value: v,
                    message: e.to_string(),
                })
            });
        let opts = ContinuationOptions {
            points: req.points.max(2),
            max_points: 4 * req.points.max(2),
            start: (s.initial_displacement_m, s.initial_velocity_m_s),
            ..ContinuationOptions::default()
        };
        let m = make.clone();
        let continuer = Continuer::new(Box::new(move |v| m(v)), req.from, req.to, &opts)
            .map_err(|source| Error::Cycle { source })?;
        let (lo, hi) = (req.from.min(req.to), req.from.max(req.to));
        let n = req.sweep_runs;
        let up: Vec<f64> = if n >= 2 {
            (0..n)
                .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                .collect()
        } else {
            Vec::new()
        };
        let down = up.iter().rev().copied().collect();
        Ok(Job {
            req,
            frozen: s.wheel_motion == WheelMode::Braking,
            start: opts.start,
            make,
            continuer,
            done: false,
            up,
            down,
            sweeps: Sweeps {
                up: Vec::new(),
                down: Vec::new(),
            },
        })
    }

    /// One piece of work; `Ok(false)` once everything asked for is done.
    pub fn step(&mut self) -> Result<bool, Error> {
        let cycle = |source| Error::Cycle { source };
        if !self.done {
            self.done = !self.continuer.step().map_err(cycle)?;
            return Ok(true);
        }
        // The sweeps, one run per step: up first, then down.
        for (values, got) in [
            (&self.up, &mut self.sweeps.up),
            (&self.down, &mut self.sweeps.down),
        ] {
            if got.len() < values.len() {
                let v = values[got.len()];
                let from = got
                    .last()
                    .map_or(self.start, |p| (p.end_displacement_m, p.end_velocity_m_s));
                let b = (self.make)(v).map_err(cycle)?;
                got.push(run_one(&b, v, from, SWEEP_PERIODS).map_err(cycle)?);
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Share of the work done, 0–1 (the branch is an estimate while it is followed; the
    /// sweeps count a tenth each, being costlier per run).
    pub fn progress(&self) -> f64 {
        let runs = (self.up.len() + self.down.len()) as f64;
        let done_runs = (self.sweeps.up.len() + self.sweeps.down.len()) as f64;
        let w = if runs > 0.0 { 0.5 } else { 0.0 };
        let branch = if self.done {
            1.0
        } else {
            self.continuer.progress()
        };
        (1.0 - w) * branch
            + if runs > 0.0 {
                w * done_runs / runs
            } else {
                0.0
            }
    }

    /// Whether the branch (not the sweeps) is complete.
    pub fn branch_done(&self) -> bool {
        self.done
    }

    /// What has been found so far, as the result's shape.
    pub fn snapshot(&self) -> Continuation {
        let b = self.continuer.branch();
        let hopf_points: Vec<HopfPoint> = b.hopf.iter().copied().map(HopfPoint::from).collect();
        Continuation {
            key: self.req.key.key,
            unit: self.req.key.unit,
            frozen: self.frozen,
            equilibrium: b.equilibrium.clone(),
            hopf: hopf_points.first().copied(),
            hopf_points,
            branch: b.branch.clone(),
            special: b.special.clone(),
            hysteresis: b.hysteresis.map(|(from, to)| Range { from, to }),
            end: b.end.clone(),
            revolutions: b.revolutions,
            sweep: (!self.up.is_empty()).then(|| self.sweeps.clone()),
        }
    }
}

impl Continuation {
    /// The branch as CSV: one row per point, the key's value first.
    pub fn to_csv(&self) -> String {
        let mut o = format!(
            "{},period_s,amplitude_m_s,peak_displacement_m,multiplier_re,multiplier_im,stable,has_stick\n",
            self.key
        );
        for p in &self.branch {
            let m = p.multipliers[1];
            o += &format!(
                "{},{:e},{:e},{:e},{:e},{:e},{},{}\n",
                p.value,
                p.period_s,
                p.amplitude_m_s,
                p.peak_displacement_m,
                m.re,
                m.im,
                p.stable,
                p.has_stick
            );
        }
        o
    }
}

/// Steady sliding's stability over the range in words: where it grows (σ > 0), where it
/// is neutral (σ = 0, an undamped centre) and where it decays, as runs of the grid.
pub fn describe_equilibrium(c: &Continuation) -> String {
    let word = |g: f64| {
        if g > 0.0 {
            "unstable (σ > 0)"
        } else if g == 0.0 {
            "neutral (σ = 0: an undamped centre, every small orbit periodic)"
        } else {
            "stable (σ < 0)"
        }
    };
    let unit = if c.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", c.unit)
    };
    let mut o = String::new();
    let mut i = 0;
    while i < c.equilibrium.len() {
        let w = word(c.equilibrium[i].growth_rate_1_s);
        let mut j = i;
        while j + 1 < c.equilibrium.len() && word(c.equilibrium[j + 1].growth_rate_1_s) == w {
            j += 1;
        }
        o += &format!(
            "steady sliding {w} from {:.6} to {:.6}{unit}\n",
            c.equilibrium[i].value, c.equilibrium[j].value
        );
        i = j + 1;
    }
    o
}
