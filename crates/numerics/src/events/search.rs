//! The event search on one accepted step: each event of the phase armed, proved
//! zero-free or located on the dense output (`locate.rs`), the earliest zero over the
//! events, and the phase-invariant net (the driver's module doc gives the scheme).

use super::locate::{self, Arming, Zero};
use super::{Action, Direction, Event, EventShape, Model};
use crate::ode::{DenseStep, Options};

/// Arming state of one event: `Some(s)` once s·g has exceeded the noise level.
pub(super) type Arm = Option<f64>;

/// One accepted step of one phase, as the event search sees it.
pub(super) struct StepContext<'a, 's, M: Model + ?Sized> {
    pub(super) model: &'a M,
    pub(super) phase: M::Phase,
    pub(super) events: &'a [Event],
    pub(super) step: &'a DenseStep<'s>,
    pub(super) opts: &'a Options,
    /// A state-sized buffer the arming scan and the net evaluate into (the caller's
    /// `buf` is the located zero's), kept by the driver for the whole run.
    pub(super) scratch: &'a std::cell::RefCell<Vec<f64>>,
    /// The latest time [s] at which g's time part is read: just below the segment's end
    /// where that is a kink (`f64::INFINITY` otherwise). See [`left_of_kink`].
    pub(super) t_part_until: f64,
}

/// How far below a kink κ [s] g's time part is read at the end of the segment that
/// ends there: 10⁻¹² κ (at least 10⁻¹² s), so that a model reads its left-hand limit.
///
/// g may jump at a kink — the stick's reaction R = m dv_w/dt + c v_w + k y loses
/// m dv_w/dt when the wheel stops — and a model reads its time part on the right of
/// the stop. Read there, the last step before the stop ended with g already on the
/// next segment's side: a heavy block whose reaction passed μ_s N in the last
/// milliseconds of the braking stayed stuck through them (found by the property
/// tests' invariants: |F| above μ_s N in six samples of a 1000 kg block). The
/// state is still taken at the step's end; the time part, affine within a segment,
/// moves by 10⁻¹² of its slope times κ.
pub(super) fn left_of_kink(kink_s: f64) -> f64 {
    kink_s - 1e-12 * kink_s.max(1.0)
}

impl<M: Model + ?Sized> StepContext<'_, '_, M> {
    /// The time g is read at for the state at `t`: the left-hand limit at a segment's
    /// end that is a kink ([`left_of_kink`]).
    #[inline]
    pub(super) fn t_part(&self, t: f64) -> f64 {
        t.min(self.t_part_until)
    }

    /// g and its noise level ν of event `i` at `t`.
    #[inline]
    fn g_and_noise(&self, i: usize, t: f64, buf: &mut [f64]) -> (f64, f64) {
        self.step.eval(t, buf);
        let g = self.model.event_value(self.phase, i, self.t_part(t), buf);
        (g, locate::noise(&self.events[i].shape, buf, self.opts))
    }

    /// Whether event `i` firing at `z` changes the phase: only a boundary can, and
    /// only if the model, asked at the crossing, does not restart in the same phase.
    fn changes_phase(&self, i: usize, z: Zero, buf: &mut [f64]) -> bool {
        if !self.events[i].boundary {
            return false;
        }
        // The model may project the state in `buf`, which the caller evaluates anew.
        self.step.eval(z.0, buf);
        !matches!(
            self.model.on_event(self.phase, i, self.t_part(z.0), buf),
            Action::Switch(q) if q == self.phase
        )
    }

    /// s·g of event `i` at `t`.
    #[inline]
    fn h(&self, i: usize, s: f64, t: f64, buf: &mut [f64]) -> f64 {
        self.step.eval(t, buf);
        s * self.model.event_value(self.phase, i, self.t_part(t), buf)
    }

    /// The earliest zero on [t_from, t₁] over the phase's events (arming those that
    /// are not yet armed), and whether every event was proved zero-free by the fast
    /// test (then h(t₁) > B ≥ 0 for each, and the net has nothing to check). `ends`
    /// keeps each event's h at the end of the last step, (t, h), so that the next
    /// step's fast test evaluates g once.
    pub(super) fn earliest_zero(
        &self,
        arms: &mut [Arm],
        ends: &mut [(f64, f64)],
        t_from: f64,
        buf: &mut [f64],
    ) -> (Option<(usize, Zero)>, bool) {
        let t1 = self.step.t1();
        let mut clear = true;
        let mut best: Option<(usize, Zero)> = None;
        let mut keep = |i: usize, z: Zero| {
            if best.is_none_or(|(_, b)| z.0 < b.0) {
                best = Some((i, z));
            }
        };
        for (i, ev) in self.events.iter().enumerate() {
            let (s, a0) = match arms[i] {
                Some(s) => (s, t_from),
                None => {
                    clear = false;
                    let scratch = self.scratch;
                    let mut g = |t: f64| self.g_and_noise(i, t, &mut scratch.borrow_mut());
                    let mut fires = |z: Zero| self.changes_phase(i, z, &mut scratch.borrow_mut());
                    match locate::scan_disarmed(&mut g, ev.direction, t_from, t1, &mut fires) {
                        Arming::Armed { sign, at_s } => {
                            arms[i] = Some(sign);
                            (sign, at_s)
                        }
                        Arming::Fired(z) => {
                            keep(i, z);
                            continue;
                        }
                        Arming::Quiet => continue,
                    }
                }
            };
            let bound = locate::chord_bound(&ev.shape, self.step);
            // Fast path of the zero-free test (most steps end here).
            if let (Some(b), true) = (bound, a0 == self.step.t0) {
                let h0 = match ends[i] {
                    (te, he) if te == a0 => he,
                    _ => self.h(i, s, a0, buf),
                };
                let h1 = self.h(i, s, t1, buf);
                ends[i] = (t1, h1);
                if h0 > 0.0 && h0.min(h1) > b {
                    continue;
                }
            }
            clear = false;
            let mut hfn = |tt: f64| self.h(i, s, tt, buf);
            if let Some(z) = locate::locate(&mut hfn, self.step, a0, bound) {
                keep(i, z);
            }
        }
        (best, clear && best.is_none())
    }

    /// The net: the first boundary event found on its fired side (h < −ν) at the
    /// step's end or, for a general g, at a sample in (t_from, t₁], located on
    /// [t_from, t_fail] by the disarmed scan.
    pub(super) fn missed_boundary(
        &self,
        arms: &[Arm],
        t_from: f64,
        buf: &mut [f64],
        sample_rate_hz: f64,
    ) -> Option<(usize, Zero)> {
        let t1 = self.step.t1();
        let mut best: Option<(usize, Zero)> = None;
        for (i, ev) in self.events.iter().enumerate() {
            let Some(s) = arms[i].or_else(|| locate::phase_sign(ev.direction)) else {
                continue;
            };
            if !ev.boundary {
                continue;
            }
            let fails = |t: f64, buf: &mut [f64]| {
                let (g, nu) = self.g_and_noise(i, t, buf);
                s * g < -nu
            };
            let mut t_fail = None;
            if matches!(ev.shape, EventShape::General) {
                let mut k = (t_from * sample_rate_hz).floor() + 1.0;
                while k / sample_rate_hz <= t1 {
                    if fails(k / sample_rate_hz, buf) {
                        t_fail = Some(k / sample_rate_hz);
                        break;
                    }
                    k += 1.0;
                }
            }
            if t_fail.is_none() && fails(t1, buf) {
                t_fail = Some(t1);
            }
            let Some(tf) = t_fail else { continue };
            // Where it fired on [t_from, tf]: as if disarmed there, with h(t_from)
            // on the phase's side or within the band.
            let scratch = self.scratch;
            let mut g = |t: f64| self.g_and_noise(i, t, &mut scratch.borrow_mut());
            let mut fires = |z: Zero| self.changes_phase(i, z, &mut scratch.borrow_mut());
            let direction = if s > 0.0 {
                Direction::Falling
            } else {
                Direction::Rising
            };
            let z = match locate::scan_disarmed(&mut g, direction, t_from, tf, &mut fires) {
                Arming::Fired(z) => z,
                Arming::Armed { at_s, .. } => {
                    let mut hfn = |tt: f64| self.h(i, s, tt, buf);
                    first_sign_change(&mut hfn, at_s, tf)
                }
                Arming::Quiet => continue,
            };
            if !self.changes_phase(i, z, buf) {
                continue;
            }
            if best.is_none_or(|(_, b)| z.0 < b.0) {
                best = Some((i, z));
            }
        }
        best
    }
}

/// The first zero of h on [a, b] with h(a) > 0 ≥ h(b), by probing at 64 points
/// and closing the first bracket.
fn first_sign_change(h: &mut dyn FnMut(f64) -> f64, a: f64, b: f64) -> Zero {
    const PROBES: usize = 64;
    let mut lo = (a, h(a));
    for p in 1..=PROBES {
        let tp = a + (b - a) * p as f64 / PROBES as f64;
        let hp = h(tp);
        if hp <= 0.0 {
            return locate::bracket(h, lo, (tp, hp));
        }
        lo = (tp, hp);
    }
    (b, 0.0)
}
