//! The continuation as a state machine: the equilibrium grid, the start (at a Hopf point
//! or from a time run), pseudo-arclength along sliding orbits, the bisection of a
//! grazing, stick–slip orbits in p; each transition a bounded piece of work.

use super::reading::check_multipliers;
use super::tracer::{settled_section, Eval, Tracer};
use super::{Branch, BranchPoint, EquilibriumPoint, Special, SpecialKind, GRID_PER_STEP};
use crate::cycle::belt::{CycleError, HopfKind};
use crate::cycle::shoot::{find_orbit, Multiplier, Orbit};

/// Where the continuation stands.
pub(super) enum State {
    /// The equilibrium grid up to point `next`.
    Equilibrium { next: usize, from_lo: bool },
    /// The first orbits: at the first Hopf point, or from a time run at the range's
    /// low (`from_lo`) or high end when there is none or `from_run`.
    Start { from_lo: bool, from_run: bool },
    /// Sliding orbits: the last point, its tangent and the step.
    Slip {
        u: f64,
        p: f64,
        e: Eval,
        t: (f64, f64),
        ds: f64,
    },
    /// The grazing ahead, by the secant method on the grazing orbit's mismatch Γ(p)
    /// ([`crate::cycle::graze`]): two (p, Γ), the direction t of the branch and the
    /// iterations.
    Graze {
        pts: [(f64, f64); 2],
        t: (f64, f64),
        iters: u32,
    },
    /// Stick–slip orbits followed in p.
    Stick {
        u: f64,
        p: f64,
        o: Orbit,
        dir: f64,
        du_dp: f64,
    },
    /// The branch is complete.
    Done,
}

/// Bisections of a grazing at most.
const GRAZE_ITERS: u32 = 40;

/// With LuGre, a sliding orbit whose multiplier exceeds this [-] is at the edge of the
/// bristles' creep: there the return map steepens without bound (a slightly larger
/// orbit creeps and forgets its start), the smooth counterpart of the static law's
/// grazing corner. On the laboratory belt the multiplier grows from 1 at the Hopf point
/// to 10³ within 30 % of the belt speed, and then by 1 % per 10⁻⁶ m/s.
const CREEP_WALL: f64 = 1e3;

/// Ends the branch with `why`.
fn done(out: &mut Branch, why: &str) -> State {
    out.end += why;
    State::Done
}

/// One piece of work from `state`.
pub(super) fn advance(
    state: State,
    tr: &mut Tracer<'_>,
    grid: &mut Vec<(f64, f64)>,
    out: &mut Branch,
) -> Result<State, CycleError> {
    Ok(match state {
        State::Equilibrium { next, from_lo } => {
            let n = tr.opts.equilibrium_points.max(2);
            let end = (next + GRID_PER_STEP).min(n);
            for i in next..end {
                let p = tr.lo + tr.span() * i as f64 / (n - 1) as f64;
                let b = tr.belt(p)?;
                // The reach scale: the largest at which a harmonic orbit grazes.
                tr.u_s = tr.u_s.max(b.speed_m_s().abs() / b.omega_rad_s());
                let e = b.equilibrium();
                grid.push((p, b.hopf_indicator()));
                out.equilibrium.push(EquilibriumPoint {
                    value: p,
                    stable: e.stable,
                    growth_rate_1_s: e.growth_rate_1_s,
                    displacement_m: e.displacement_m,
                });
            }
            if end < n {
                State::Equilibrium { next: end, from_lo }
            } else {
                out.hopf = tr.hopf_points(grid);
                out.special.extend(out.hopf.iter().map(|h| Special {
                    value: h.value,
                    kind: SpecialKind::Hopf,
                }));
                State::Start {
                    from_lo,
                    from_run: false,
                }
            }
        }
        State::Start { from_lo, from_run } => {
            if from_run || out.hopf.is_empty() {
                start_from_run(tr, from_lo, out)
            } else {
                start_from_hopf(tr, out)
            }
        }
        State::Slip { u, p, e, t, ds } => slip_step(tr, (u, p, e), t, ds, out),
        State::Graze { pts, t, iters } => graze_step(tr, pts, t, iters, out),
        State::Stick {
            u,
            p,
            o,
            dir,
            du_dp,
        } => stick_step(tr, (u, p, o), dir, du_dp, out),
        State::Done => State::Done,
    })
}

/// The Hopf point as a branch point of zero amplitude, then two orbits at small fixed
/// reach, each solved for p from the normal form's prediction.
fn start_from_hopf(tr: &mut Tracer<'_>, out: &mut Branch) -> State {
    let h = out.hopf[0];
    let Ok(b) = tr.belt(h.value) else {
        return done(out, "the Hopf point's block is refused");
    };
    let omega = b.omega_rad_s();
    let eq = b.equilibrium();
    // α'(p) by a central difference of the crossing pair's real part.
    let dp = 1e-6 * tr.span();
    let alpha = |p: f64| {
        tr.belt(p)
            .map(|b| b.critical_rate_1_s())
            .unwrap_or(f64::NAN)
    };
    let d_alpha = (alpha(h.value + dp) - alpha(h.value - dp)) / (2.0 * dp);
    out.branch.push(BranchPoint {
        value: h.value,
        period_s: std::f64::consts::TAU / b.pair_frequency_rad_s(),
        amplitude_m_s: 0.0,
        peak_displacement_m: eq.displacement_m,
        multipliers: [Multiplier { re: 1.0, im: 0.0 }; 2],
        bristle_multiplier: None,
        max_velocity_m_s: 0.0,
        min_velocity_m_s: 0.0,
        stable: false,
        has_stick: false,
        stick_time_s: 0.0,
        section_displacement_m: eq.displacement_m,
        segment: 0,
    });
    // Reach u and velocity amplitude r = ω u, small against the grazing's v_b.
    let u0 = b.speed_m_s().abs() / omega;
    let mut pts = Vec::new();
    for frac in [0.02, 0.04] {
        let u = frac * u0;
        let r = omega * u;
        let guess = h.value - h.lyapunov_coefficient * r * r / d_alpha;
        let guess = if guess.is_finite() && guess != h.value {
            guess
        } else {
            h.value + 1e-3 * tr.span()
        };
        match tr.solve_p(u, h.value, guess) {
            Some((p, e)) => pts.push((u, p, e)),
            None => break,
        }
    }
    let [(u1, p1, e1), (u2, p2, e2)] = pts[..] else {
        return done(out, "no orbit was found next to the Hopf point");
    };
    // The side of the first orbits: where sliding is unstable means supercritical.
    out.hopf[0].branch_kind = tr.belt(p1).ok().map(|b| {
        if b.equilibrium().stable {
            HopfKind::Subcritical
        } else {
            HopfKind::Supercritical
        }
    });
    out.branch.push(BranchPoint::of(p1, &e1.orbit));
    out.branch.push(BranchPoint::of(p2, &e2.orbit));
    let (a, c) = ((u2 - u1) / tr.u_s, (p2 - p1) / tr.span());
    let n = a.hypot(c);
    State::Slip {
        u: u2,
        p: p2,
        e: e2,
        t: (a / n, c / n),
        ds: 1.0 / tr.opts.points.max(2) as f64,
    }
}

/// The orbit a time run reaches from the start at the range's first end.
fn start_from_run(tr: &mut Tracer<'_>, from_lo: bool, out: &mut Branch) -> State {
    // The range's first end, and the other where the first gives nothing to follow (a
    // degenerate end such as undamped Coulomb friction with μ_s = μ_k, a centre).
    let first = run_start(tr, from_lo, out);
    match first {
        Ok(state) => state,
        Err(why) => match run_start(tr, !from_lo, out) {
            Ok(state) => state,
            Err(_) => done(out, why),
        },
    }
}

/// The orbit a time run reaches at one end of the range, and the state that follows it
/// into the range; or why there is none.
fn run_start(tr: &mut Tracer<'_>, at_lo: bool, out: &mut Branch) -> Result<State, &'static str> {
    let p = if at_lo { tr.lo } else { tr.hi };
    let dir = if at_lo { 1.0 } else { -1.0 };
    let b = tr
        .belt(p)
        .map_err(|_| "the range's first block is refused")?;
    let y = settled_section(&b, tr.opts.start).ok_or(
        "no Hopf point in the range, and a time run from the start settles on no orbit round steady sliding",
    )?;
    let y_eq = b.equilibrium().displacement_m;
    // Where sliding is stable the run's last turning point is most likely its decay
    // towards sliding, not an orbit that shooting failed to close.
    let o = find_orbit(&b, y, &tr.opts.cycle).map_err(|_| {
        if b.equilibrium().stable {
            "no Hopf point in the range, and steady sliding is stable at its ends: the time run from the start decays towards it and closes on no orbit"
        } else {
            "the time run's orbit does not close under shooting"
        }
    })?;
    tr.revolutions += o.iterations;
    let u = o.revolution.y0_m - y_eq;
    if o.has_stick() {
        out.branch.push(BranchPoint::of(p, &o));
        return Ok(State::Stick {
            u,
            p,
            o,
            dir,
            du_dp: 0.0,
        });
    }
    let e = tr
        .eval(u, p)
        .map_err(|_| "the time run's orbit cannot be evaluated")?;
    let t = tr
        .tangent(u, p, &e, (0.0, dir))
        .ok_or("the time run's orbit is degenerate (a centre: every orbit near it closes)")?;
    out.branch.push(BranchPoint::of(p, &o));
    Ok(State::Slip {
        u,
        p,
        e,
        t,
        ds: 1.0 / tr.opts.points.max(2) as f64,
    })
}

/// One pseudo-arclength step along sliding orbits.
fn slip_step(
    tr: &mut Tracer<'_>,
    (u, p, e): (f64, f64, Eval),
    t: (f64, f64),
    ds: f64,
    out: &mut Branch,
) -> State {
    if out.branch.len() >= tr.opts.max_points {
        return done(out, "the most points asked for");
    }
    let ds_max = 2.0 / tr.opts.points.max(2) as f64;
    let pred = (u + ds * t.0 * tr.u_s, p + ds * t.1 * tr.span());
    let found = tr.correct(pred, t);
    if let Some((u1, p1, e1, its)) = found {
        if !e1.orbit.has_stick() {
            if p1 < tr.lo || p1 > tr.hi {
                return done(out, "the branch leaves the range");
            }
            let Some(t1) = tr.tangent(u1, p1, &e1, t) else {
                return done(out, "the branch's tangent is undefined");
            };
            if (t1.1 > 0.0) != (t.1 > 0.0) && t.1 != 0.0 {
                out.special.push(Special {
                    value: p1,
                    kind: SpecialKind::Fold,
                });
            }
            check_multipliers(&e.orbit, &e1.orbit, p1, &mut out.special);
            out.branch.push(BranchPoint::of(p1, &e1.orbit));
            if e1.orbit.revolution.bristle.is_some() && e1.orbit.multipliers[1].abs() > CREEP_WALL {
                out.special.push(Special {
                    value: p1,
                    kind: SpecialKind::Grazing,
                });
                return done(
                    out,
                    "the cycle reaches the bristles' creep (its multiplier passes 10³): LuGre's smooth grazing, beyond which the branch turns too steeply to follow",
                );
            }
            if u1 < 1e-3 * tr.u_s {
                return done(out, "the branch returns to steady sliding");
            }
            let ds = if its <= 3 {
                (1.5 * ds).min(ds_max)
            } else {
                0.7 * ds
            };
            return State::Slip {
                u: u1,
                p: p1,
                e: e1,
                t: t1,
                ds,
            };
        }
    }
    // LuGre's orbits have no discrete stick and so no grazing corner: an orbit that
    // creeps is followed on in p as the stick–slip orbits are, and a failed corrector
    // takes a shorter step.
    if tr.belt(p).is_ok_and(|b| b.block.friction.lugre().is_some()) {
        if let Some((u1, p1, e1, _)) = found {
            if (tr.lo..=tr.hi).contains(&p1) && p1 != p {
                out.branch.push(BranchPoint::of(p1, &e1.orbit));
                return State::Stick {
                    u: u1,
                    p: p1,
                    o: e1.orbit,
                    dir: if p1 > p { 1.0 } else { -1.0 },
                    du_dp: (u1 - u) / (p1 - p),
                };
            }
        }
        return shorter_step(out, (u, p, e), t, ds);
    }
    // A stick–slip orbit or none: is the branch at a grazing?
    let v_b = tr.belt(p).map(|b| b.speed_m_s()).unwrap_or(f64::NAN);
    let near = e.orbit.revolution.max_velocity_m_s >= 0.95 * v_b;
    if found.is_none() && !near {
        return shorter_step(out, (u, p, e), t, ds);
    }
    // Two starts for the secant on Γ: this orbit's p, and p where its margin
    // v_b − max ẏ, extrapolated from the orbit before, reaches 0.
    let m = v_b - e.orbit.revolution.max_velocity_m_s;
    let before = out.branch.iter().rev().nth(1).and_then(|b| {
        let belt = tr.belt(b.value).ok()?;
        (b.amplitude_m_s > 0.0 && !b.has_stick)
            .then_some((b.value, belt.speed_m_s() - b.max_velocity_m_s))
    });
    let p_next = match before {
        Some((p0, m0)) if m0 != m && (m0 - m).abs() > 0.0 => p + m * (p - p0) / (m0 - m),
        _ => p + ds * t.1 * tr.span(),
    };
    let Some(g0) = gamma(tr, p) else {
        return done(
            out,
            "the grazing orbit cannot be traced at the last sliding orbit",
        );
    };
    match gamma(tr, p_next) {
        Some(g1) if p_next != p => State::Graze {
            pts: [(p, g0), (p_next, g1)],
            t,
            iters: 0,
        },
        _ => done(
            out,
            "the grazing orbit cannot be traced ahead of the last sliding orbit",
        ),
    }
}

/// The same point again with half the step, or the end where the step is below 10⁻⁷.
fn shorter_step(out: &mut Branch, (u, p, e): (f64, f64, Eval), t: (f64, f64), ds: f64) -> State {
    if ds < 1e-7 {
        return done(
            out,
            "the corrector fails: the branch cannot be followed further",
        );
    }
    State::Slip {
        u,
        p,
        e,
        t,
        ds: 0.5 * ds,
    }
}

/// Γ at p (`None` where its block is refused or the trace fails).
fn gamma(tr: &mut Tracer<'_>, p: f64) -> Option<f64> {
    let b = tr.belt(p).ok()?;
    tr.revolutions += 1;
    crate::cycle::graze::grazing_mismatch(&b, &tr.opts.cycle).map(|g| g.0)
}

/// One secant step on Γ(p); at its end the grazing point and the stick–slip branch that
/// leaves the corner.
fn graze_step(
    tr: &mut Tracer<'_>,
    pts: [(f64, f64); 2],
    t: (f64, f64),
    iters: u32,
    out: &mut Branch,
) -> State {
    let [(p0, g0), (p1, g1)] = pts;
    if (p1 - p0).abs() > 1e-13 * tr.span() && g1 != 0.0 && iters < GRAZE_ITERS {
        let p2 = p1 - g1 * (p1 - p0) / (g1 - g0);
        if !(p2.is_finite() && (tr.lo..=tr.hi).contains(&p2)) {
            return done(out, "the grazing search leaves the range");
        }
        return match gamma(tr, p2) {
            Some(g2) => State::Graze {
                pts: [(p1, g1), (p2, g2)],
                t,
                iters: iters + 1,
            },
            None => done(out, "the grazing orbit cannot be traced"),
        };
    }
    let Ok(b) = tr.belt(p1) else {
        return done(out, "the grazing point's block is refused");
    };
    let Some((_, y_plus)) = crate::cycle::graze::grazing_mismatch(&b, &tr.opts.cycle) else {
        return done(out, "the grazing orbit cannot be traced");
    };
    let best = (y_plus - b.equilibrium().displacement_m, p1);
    out.special.push(Special {
        value: best.1,
        kind: SpecialKind::Grazing,
    });
    // The stick–slip branch leaves the corner on one side in p: straight on, or back
    // (a fold at the grazing).
    let ahead = if t.1 >= 0.0 { 1.0 } else { -1.0 };
    for dir in [-ahead, ahead] {
        let p2 = best.1 + dir * 2e-3 * tr.span();
        if p2 < tr.lo || p2 > tr.hi {
            continue;
        }
        if let Some((u2, o2)) = tr.stick_orbit_at(p2, best.0) {
            if o2.has_stick() && (u2 - best.0).abs() < 0.2 * tr.u_s {
                if dir != ahead {
                    out.special.push(Special {
                        value: best.1,
                        kind: SpecialKind::Fold,
                    });
                }
                out.branch.push(BranchPoint::of(p2, &o2));
                return State::Stick {
                    u: u2,
                    p: p2,
                    o: o2,
                    dir,
                    du_dp: 0.0,
                };
            }
        }
    }
    done(out, "no stick–slip orbit leaves the grazing point")
}

/// One stick–slip orbit further in p.
fn stick_step(
    tr: &mut Tracer<'_>,
    (u, p, o): (f64, f64, Orbit),
    dir: f64,
    du_dp: f64,
    out: &mut Branch,
) -> State {
    if out.branch.len() >= tr.opts.max_points {
        return done(out, "the most points asked for");
    }
    let dp = tr.span() / tr.opts.points.max(2) as f64;
    let mut p1 = p + dir * dp;
    if p1 < tr.lo || p1 > tr.hi {
        let edge = if dir > 0.0 { tr.hi } else { tr.lo };
        if (edge - p).abs() < 1e-9 * tr.span() {
            return done(out, "the branch reaches the end of the range");
        }
        p1 = edge;
    }
    let guess = (u + du_dp * (p1 - p)).max(0.5 * u);
    // A stick–slip orbit first; else whatever orbit Newton's method finds next to the
    // guess (a window of orbits that slip backward instead of sticking, say).
    let near = 0.05 * tr.u_s;
    let found = tr
        .stick_orbit_at(p1, guess)
        .or_else(|| tr.stick_orbit_at(p1, u))
        .or_else(|| tr.stick_orbit_at(p1, 1.1 * u.max(guess)))
        .or_else(|| {
            tr.newton_orbit_at(p1, guess)
                .filter(|(u1, _)| (u1 - guess).abs() < near)
        });
    // With LuGre a creep that outlasts the revolution's time ends the branch; any other
    // failure is the orbit ceasing, bisected below.
    if found.is_none() {
        let outlasts = tr.belt(p1).is_ok_and(|b| {
            b.block.friction.lugre().is_some()
                && matches!(
                    crate::cycle::shoot::revolution(
                        &b,
                        b.equilibrium().displacement_m + guess,
                        &tr.opts.cycle
                    ),
                    Err(CycleError::NoReturn { .. })
                )
        });
        if outlasts {
            return done(
                out,
                "the creep outlasts the natural periods a revolution may take (CycleOptions::max_periods)",
            );
        }
    }
    let Some((u1, o1)) = found else {
        // No orbit continues the branch at p1: bisect for where it ends.
        let (mut a, mut b) = (p, p1);
        for _ in 0..GRAZE_ITERS {
            let m = 0.5 * (a + b);
            match tr.stick_orbit_at(m, u) {
                Some(_) => a = m,
                None => b = m,
            }
            if (b - a).abs() < 1e-9 * tr.span() {
                break;
            }
        }
        out.special.push(Special {
            value: 0.5 * (a + b),
            kind: SpecialKind::Grazing,
        });
        return done(
            out,
            "the stick–slip orbit ceases here (the sliding branch beyond is not followed)",
        );
    };
    if o1.has_stick() != o.has_stick() {
        // The stick appears or vanishes between p and p1: a grazing, bisected.
        let (mut a, mut b) = (p, p1);
        for _ in 0..GRAZE_ITERS {
            let m = 0.5 * (a + b);
            if tr.stick_orbit_at(m, u).is_some() == o.has_stick() {
                a = m;
            } else {
                b = m;
            }
            if (b - a).abs() < 1e-9 * tr.span() {
                break;
            }
        }
        out.special.push(Special {
            value: 0.5 * (a + b),
            kind: SpecialKind::Grazing,
        });
    }
    check_multipliers(&o, &o1, p1, &mut out.special);
    out.branch.push(BranchPoint::of(p1, &o1));
    State::Stick {
        u: u1,
        p: p1,
        o: o1,
        dir,
        du_dp: (u1 - u) / (p1 - p),
    }
}
