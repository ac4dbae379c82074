//! The linear analysis of the mode-coupling model: K(μ), the 4×4 state matrix and its
//! eigenvalues, the undamped and damped onsets, the locus, steady sliding.

use nalgebra::{Complex, Matrix4, Schur};

use super::*;

/// The linearised system with any (also negative) damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Linear {
    pub(super) m: f64,
    pub(super) k11: f64,
    pub(super) k12: f64,
    pub(super) k22: f64,
    pub(super) kc: f64,
    pub(super) cx: f64,
    pub(super) cy: f64,
}

impl Linear {
    pub(super) fn stiffness(&self, mu: f64) -> [[f64; 2]; 2] {
        [
            [self.k11, self.k12 - mu * self.kc],
            [self.k12, self.k22 + self.kc],
        ]
    }

    pub(super) fn det_k(&self, mu: f64) -> f64 {
        self.k11 * (self.k22 + self.kc) - self.k12 * self.k12 + mu * self.kc * self.k12
    }

    /// Time scale of the balancing: √(S/2m), S = k11 + k22 + k_c, the merging
    /// frequency [rad/s].
    pub(super) fn omega_ref(&self) -> f64 {
        ((self.k11 + self.k22 + self.kc) / (2.0 * self.m)).sqrt()
    }

    pub(super) fn eigenvalues(&self, mu: f64) -> [Eigen; 4] {
        let fields = [
            self.m, self.k11, self.k12, self.k22, self.kc, self.cx, self.cy,
        ];
        let w = self.omega_ref();
        if !mu.is_finite() || !(w > 0.0) || !w.is_finite() || fields.iter().any(|v| !v.is_finite())
        {
            return [Eigen::nan(); 4];
        }
        // In the time τ = ω t the stiffness and damping blocks are of order one, so the
        // Schur iteration sees a balanced matrix; λ = ω λ̃. nalgebra's double-shift QR
        // has no exceptional shifts and can stall (about 1 in 40 000 random geometries
        // at ω² = max(k11, k22 + k_c)/m, none of 200 000 at S/2m); it is retried at
        // that second time scale, then on the matrix turned by a fixed rotation.
        let k = self.stiffness(mu);
        let state = |w: f64| {
            let sk = 1.0 / (self.m * w * w);
            let sc = 1.0 / (self.m * w);
            #[rustfmt::skip]
            let a = Matrix4::new(
                0.0, 0.0, 1.0, 0.0,
                0.0, 0.0, 0.0, 1.0,
                -k[0][0] * sk, -k[0][1] * sk, -self.cx * sc, 0.0,
                -k[1][0] * sk, -k[1][1] * sk, 0.0, -self.cy * sc,
            );
            a
        };
        let w2 = (self.k11.max(self.k22 + self.kc) / self.m).sqrt();
        #[rustfmt::skip]
        let turn = Matrix4::new(
            0.6, 0.0, 0.8, 0.0,
            0.0, 0.6, 0.0, 0.8,
            -0.8, 0.0, 0.6, 0.0,
            0.0, -0.8, 0.0, 0.6,
        );
        let attempts = [
            (w, state(w)),
            (w2, state(w2)),
            (w, turn * state(w) * turn.transpose()),
        ];
        let Some((scale, schur)) = attempts.into_iter().find_map(|(s, a)| {
            Schur::try_new(a, f64::EPSILON, SCHUR_MAX_ITERATIONS).map(|t| (s, t))
        }) else {
            return [Eigen::nan(); 4];
        };
        let ev = schur.complex_eigenvalues();
        let mut out: [Eigen; 4] =
            std::array::from_fn(|i| Eigen::new(scale * ev[i].re, scale * ev[i].im));
        out.sort_by(|a, b| {
            a.im_rad_s
                .total_cmp(&b.im_rad_s)
                .then(a.re_1_s.total_cmp(&b.re_1_s))
        });
        out
    }

    pub(super) fn growth_rate(&self, mu: f64) -> f64 {
        self.eigenvalues(mu)
            .iter()
            .map(|e| e.re_1_s)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// (max Re λ [1/s], max |λ| [1/s]).
    pub(super) fn growth_and_scale(&self, mu: f64) -> (f64, f64) {
        let ev = self.eigenvalues(mu);
        let re = ev
            .iter()
            .map(|e| e.re_1_s)
            .fold(f64::NEG_INFINITY, f64::max);
        (re, ev.iter().map(Eigen::modulus_1_s).fold(0.0, f64::max))
    }

    /// Unstable at μ: max Re λ above `tolerance` |λ|.
    pub(super) fn unstable(&self, mu: f64, tolerance: f64) -> bool {
        let (re, abs) = self.growth_and_scale(mu);
        re > tolerance * abs
    }

    /// The least stable eigenvalue with Im ≥ 0, and its eigenvector (x, y), the larger
    /// component scaled to 1.
    pub(super) fn leading_mode(&self, mu: f64) -> (Complex<f64>, [Complex<f64>; 2]) {
        let ev = self.eigenvalues(mu);
        let mut lead = ev[3];
        for e in ev {
            if e.im_rad_s >= 0.0 && e.re_1_s > lead.re_1_s {
                lead = e;
            }
        }
        let l = Complex::new(lead.re_1_s, lead.im_rad_s);
        let k = self.stiffness(mu);
        // (λ² M + λ C + K) φ = 0, from whichever row is the larger.
        let d1 = l * l * self.m + l * self.cx + k[0][0];
        let d2 = l * l * self.m + l * self.cy + k[1][1];
        let from_row1 = [Complex::new(-k[0][1], 0.0), d1];
        let from_row2 = [d2, Complex::new(-k[1][0], 0.0)];
        let norm = |v: &[Complex<f64>; 2]| v[0].norm().max(v[1].norm());
        let mut phi = if norm(&from_row1) >= norm(&from_row2) {
            from_row1
        } else {
            from_row2
        };
        let pivot = if phi[0].norm() >= phi[1].norm() {
            phi[0]
        } else {
            phi[1]
        };
        if pivot.norm() > 0.0 {
            phi = [phi[0] / pivot, phi[1] / pivot];
        } else {
            phi = [Complex::new(1.0, 0.0), Complex::new(0.0, 0.0)];
        }
        (l, phi)
    }
}

impl ModeCouplingInput {
    /// The default geometry: a 1 kg block, k1 = 1 MN/m at α1 = 30°, k2 = 0.5 MN/m at
    /// α2 = 150°, k_c = 1 MN/m, N0 = 10 kN, c_x = 20 N·s/m, c_y = 5 N·s/m.
    ///
    /// These are this module's choice, not numbers printed in [1]: the mass, the
    /// 10⁵–10⁶ N/m springs and the angles below 45° and above 135° are the
    /// configuration [1] studies; k1 ≠ k2 makes k12 = (√3/4)(k1 − k2) > 0, the sign that
    /// lets the modes merge. With these values K(0) has eigenvalues exactly 1.0 and
    /// 1.5 MN/m (159.2 Hz and 194.9 Hz), they merge at S/2 = 1.25 MN/m (177.9 Hz) at
    /// μ* = 0.2887 undamped. c_x, c_y are about 1 % and 0.25 % of critical; being
    /// unequal they lower the onset to μ_crit = 0.2633 (the damping paradox; the
    /// vanishing-damping limit at c_x : c_y = 4 is 0.2627). N0 is of
    /// the order of the block force of the Kunla & Suebsomran scenario (10.46 kN).
    pub fn preset() -> Self {
        ModeCouplingInput {
            mass_kg: 1.0,
            k1_n_m: 1.0e6,
            k2_n_m: 0.5e6,
            alpha1_deg: 30.0,
            alpha2_deg: 150.0,
            contact_stiffness_n_m: 1.0e6,
            preload_n: 10.0e3,
            damping_x_ns_m: 20.0,
            damping_y_ns_m: 5.0,
        }
    }

    /// Checks every field against its range; the error names the field, unit and range.
    pub fn validate(&self) -> Result<(), ModeCouplingError> {
        let positive = |field, label, unit, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(out_of_range(field, label, unit, v, "(0, ∞)"))
            }
        };
        let non_negative = |field, label, unit, v: f64| {
            if v >= 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(out_of_range(field, label, unit, v, "[0, ∞)"))
            }
        };
        let angle = |field, label, v: f64| {
            if (0.0..=180.0).contains(&v) {
                Ok(())
            } else {
                Err(out_of_range(field, label, "deg", v, "[0, 180]"))
            }
        };
        positive("mass_kg", "block mass m", "kg", self.mass_kg)?;
        non_negative("k1_n_m", "spring stiffness k1", "N/m", self.k1_n_m)?;
        non_negative("k2_n_m", "spring stiffness k2", "N/m", self.k2_n_m)?;
        angle("alpha1_deg", "spring angle α1", self.alpha1_deg)?;
        angle("alpha2_deg", "spring angle α2", self.alpha2_deg)?;
        positive(
            "contact_stiffness_n_m",
            "contact stiffness k_c",
            "N/m",
            self.contact_stiffness_n_m,
        )?;
        positive("preload_n", "preload N0", "N", self.preload_n)?;
        non_negative(
            "damping_x_ns_m",
            "tangential damping c_x",
            "N·s/m",
            self.damping_x_ns_m,
        )?;
        non_negative(
            "damping_y_ns_m",
            "normal damping c_y",
            "N·s/m",
            self.damping_y_ns_m,
        )?;
        Ok(())
    }

    /// (k11, k12 = k21, k22) of the two springs [N/m]. A |k12| within
    /// [`COUPLING_ROUND_OFF`] (k1 + k2) is the round-off of sin α cos α (cos 90° is
    /// 6e-17 in floating point; k1 = k2 with α2 = 180° − α1 cancels only to ε) and is
    /// set to 0: otherwise the merging point would come out as ~10¹⁶ instead of none.
    pub fn spring_stiffness_n_m(&self) -> (f64, f64, f64) {
        let (s1, c1) = self.alpha1_deg.to_radians().sin_cos();
        let (s2, c2) = self.alpha2_deg.to_radians().sin_cos();
        let (k1, k2) = (self.k1_n_m, self.k2_n_m);
        let k12 = k1 * s1 * c1 + k2 * s2 * c2;
        let k12 = if k12.abs() <= COUPLING_ROUND_OFF * (k1 + k2) {
            0.0
        } else {
            k12
        };
        (
            k1 * c1 * c1 + k2 * c2 * c2,
            k12,
            k1 * s1 * s1 + k2 * s2 * s2,
        )
    }

    fn linear(&self) -> Linear {
        let (k11, k12, k22) = self.spring_stiffness_n_m();
        let valid = self.validate().is_ok();
        let m = if valid { self.mass_kg } else { f64::NAN };
        Linear {
            m,
            k11,
            k12,
            k22,
            kc: self.contact_stiffness_n_m,
            cx: self.damping_x_ns_m,
            cy: self.damping_y_ns_m,
        }
    }

    /// Steady sliding at constant μ (x [m], y [m]) and its normal force [N]: K(μ) q =
    /// (μ N0, 0). Error where det K(μ) ≤ 0 (no steady sliding; the equilibrium's
    /// N = N0 det K(0)/det K(μ) would be negative).
    pub fn equilibrium(&self, mu: f64) -> Result<([f64; 2], f64), ModeCouplingError> {
        let (k11, k12, k22) = self.spring_stiffness_n_m();
        let kc = self.contact_stiffness_n_m;
        let det = k11 * (k22 + kc) - k12 * (k12 - mu * kc);
        if !(det > 0.0) {
            return Err(ModeCouplingError::NoSteadySliding {
                mu,
                det_n2_m2: det,
                mu_divergence: self.mu_divergence(),
            });
        }
        let f = mu * self.preload_n;
        let x = f * (k22 + kc) / det;
        let y = -k12 * f / det;
        Ok(([x, y], (self.preload_n + kc * y).max(0.0)))
    }

    /// Steady sliding at the start of `run` and its linearisation: μ at v_w(0); for μ
    /// at v_rel, −N_eq dμ/dv_rel folds into c_x (a falling μ(v) is negative damping).
    pub fn steady_sliding(&self, run: &CouplingRun) -> Result<SteadySliding, ModeCouplingError> {
        self.validate()?;
        let v_w = run.wheel.speed_m_s(0.0);
        let (mu, slope) = (run.friction.mu(v_w), run.friction.dmu_dv(v_w));
        if !(0.0..=2.0).contains(&mu) {
            return Err(out_of_range(
                "mu",
                "friction coefficient μ at v_w",
                "-",
                mu,
                "[0, 2]",
            ));
        }
        let (equilibrium_m, normal_force_n) = self.equilibrium(mu)?;
        let mut lin = self.linear();
        if run.speed == FrictionSpeed::Relative {
            lin.cx += slope * normal_force_n;
        }
        Ok(SteadySliding {
            mu,
            equilibrium_m,
            normal_force_n,
            lin,
        })
    }

    /// The nonlinear model of this geometry with the friction, wheel and contact of
    /// `run`, starting from q(0) = `initial` (x [m], y [m], ẋ [m/s], ẏ [m/s]).
    pub fn block(&self, run: &CouplingRun, initial: [f64; 4]) -> CoupledBlock {
        let (k11, k12, k22) = self.spring_stiffness_n_m();
        CoupledBlock {
            mass_kg: self.mass_kg,
            k11_n_m: k11,
            k12_n_m: k12,
            k22_n_m: k22,
            contact_stiffness_n_m: self.contact_stiffness_n_m,
            preload_n: self.preload_n,
            damping_x_ns_m: self.damping_x_ns_m,
            damping_y_ns_m: self.damping_y_ns_m,
            friction: run.friction.clone(),
            speed: run.speed,
            wheel: run.wheel,
            contact: run.contact,
            initial,
        }
    }

    /// K(μ) of the linearised system [N/m]: [[k11, k12 − μ k_c], [k21, k22 + k_c]].
    pub fn stiffness_matrix(&self, mu: f64) -> [[f64; 2]; 2] {
        self.linear().stiffness(mu)
    }

    /// det K(μ) = a0 [N²/m²].
    pub fn stiffness_determinant_n2_m2(&self, mu: f64) -> f64 {
        self.linear().det_k(mu)
    }

    /// The undamped merging point μ* [-] (module doc): `Some` for k21 > 0, `None` where
    /// the two frequencies never merge for μ ≥ 0 (k21 ≤ 0). Ignores the damping fields.
    pub fn mu_critical_undamped(&self) -> Option<f64> {
        let l = self.linear();
        let k21 = l.k12;
        if !(k21 > 0.0) || !l.m.is_finite() {
            return None;
        }
        let d = l.k11 - l.k22 - l.kc;
        Some((d * d / (4.0 * k21) + l.k12) / l.kc)
    }

    /// Frequency at which the undamped modes merge, √(S/2m)/2π [Hz]; `None` where they
    /// never merge.
    pub fn merge_frequency_hz(&self) -> Option<f64> {
        self.mu_critical_undamped()?;
        let l = self.linear();
        Some(((l.k11 + l.k22 + l.kc) / (2.0 * l.m)).sqrt() / std::f64::consts::TAU)
    }

    /// μ_div [-] at which det K(μ) = 0 (static divergence, with or without damping);
    /// `Some` only for k21 < 0.
    pub fn mu_divergence(&self) -> Option<f64> {
        let l = self.linear();
        if !(l.k12 < 0.0) || !l.m.is_finite() {
            return None;
        }
        Some(l.det_k(0.0).max(0.0) / (l.kc * -l.k12))
    }

    /// The undamped onset of instability in the limit of vanishing damping at the given
    /// ratio c_x : c_y [-] (module doc, [2]); `None` for k21 ≤ 0 or no damping.
    pub fn mu_critical_vanishing_damping(&self) -> Option<f64> {
        let l = self.linear();
        let c = l.cx + l.cy;
        if !(l.k12 > 0.0) || !(c > 0.0) || !l.m.is_finite() {
            return None;
        }
        let p = (l.cx * (l.k22 + l.kc) + l.cy * l.k11) / c;
        let s = l.k11 + l.k22 + l.kc;
        Some((p * (s - p) - l.det_k(0.0)) / (l.kc * l.k12))
    }

    /// The four eigenvalues of [[0, I], [−M⁻¹K(μ), −M⁻¹C]], sorted by Im λ, then Re λ
    /// (ascending; conjugate pairs thus sit symmetrically about the middle). From
    /// nalgebra's real Schur form of the matrix in the time ω_ref t,
    /// ω_ref = √(S/2m) (retried at another scale if the QR iteration stalls). All NaN if μ is not finite or the input is
    /// invalid.
    pub fn eigenvalues(&self, mu: f64) -> [Eigen; 4] {
        self.linear().eigenvalues(mu)
    }

    /// max Re λ(μ) [1/s] (NaN as [`Self::eigenvalues`]).
    pub fn max_growth_rate_1_s(&self, mu: f64) -> f64 {
        self.linear().growth_rate(mu)
    }

    /// The smallest μ in [0, `mu_max`] at which max Re λ becomes positive: a scan of
    /// [`MU_SCAN_INTERVALS`] equal intervals for the first grid point with max Re λ >
    /// [`GROWTH_TOLERANCE`] |λ|; back from there over the grid points whose growth is
    /// already above [`GROWTH_NOISE`] |λ| (a lightly damped block's growth can cross zero
    /// and stay below the tolerance for a stretch of μ: with c_y = 0.86 N·s/m on 15.7 kg
    /// it crossed at μ = 0.0048 and passed the tolerance only at 0.021, which was
    /// reported); then bisection of that interval to [`MU_TOLERANCE`]. The bisection
    /// tests max Re λ > 0 where the stable end of the interval is damped (max Re λ <
    /// −[`GROWTH_NOISE`] |λ|: a transversal crossing, found to the round-off of Re λ over
    /// its slope); max Re λ > [`GROWTH_NOISE`] |λ| where it is neutral after the scan
    /// stepped back, or where the grid point below it is damped (a slow crossing at a
    /// grid point within that level, followed up to it: 10⁻¹² |λ| over its slope,
    /// 3.4·10⁻³ of the onset in the case above, whose growth rises at 1.3·10⁻⁴ 1/s per
    /// unit μ); and keeps [`GROWTH_TOLERANCE`] where it is neutral at the first grid
    /// point found and at the one below (no damping, or a mode without a damper:
    /// there the growth rises as √(μ − μ*), so the tolerance moves the result by
    /// ~10⁻¹⁸; the round-off of Re λ next to the double root does, by up to a few
    /// 10⁻⁹ μ*).
    /// `None` if every grid point is stable (an instability window narrower than the
    /// grid step can be missed), if `mu_max` is not finite and positive, or if the input
    /// is invalid. Flutter and divergence are both found.
    pub fn mu_critical(&self, mu_max: f64) -> Option<f64> {
        let l = self.linear();
        if !(mu_max > 0.0) || !mu_max.is_finite() || !l.m.is_finite() {
            return None;
        }
        let grid = |i: usize| mu_max * i as f64 / MU_SCAN_INTERVALS as f64;
        if l.unstable(0.0, GROWTH_TOLERANCE) {
            return Some(0.0);
        }
        let first = (1..=MU_SCAN_INTERVALS).find(|&i| l.unstable(grid(i), GROWTH_TOLERANCE))?;
        let mut i = first;
        while i > 1 && l.unstable(grid(i - 1), GROWTH_NOISE) {
            i -= 1;
        }
        let (mut lo, mut hi) = (grid(i - 1), grid(i));
        let (re_lo, abs_lo) = l.growth_and_scale(lo);
        // A neutral end where the scan did not step back is a merge (the growth rises as
        // √(μ − μ*) and passes the tolerance within the grid step); there the round-off
        // of Re λ next to the double root passes 10⁻¹² |λ| some 10⁻⁸ μ* early, and the
        // tolerance keeps the result within a few 10⁻⁹ μ*.
        // A neutral end with a damped grid point below it is a transversal crossing that
        // falls on a grid point to round-off (a merge is neutral below μ* as well):
        // followed to 10⁻¹² |λ| as where the scan stepped back.
        let damped_below = || {
            let (re, abs) = l.growth_and_scale(grid(i - 2));
            re < -GROWTH_NOISE * abs
        };
        let tolerance = if re_lo < -GROWTH_NOISE * abs_lo {
            0.0
        } else if i < first || (i >= 2 && damped_below()) {
            GROWTH_NOISE
        } else {
            GROWTH_TOLERANCE
        };
        while hi - lo > MU_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if l.unstable(mid, tolerance) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The eigenvalues at `n` equally spaced μ from `mu_min` to `mu_max` (both included;
    /// `n` = 1 gives `mu_min` alone, `n` = 0 nothing).
    pub fn locus(&self, mu_min: f64, mu_max: f64, n: usize) -> Vec<LocusPoint> {
        let l = self.linear();
        (0..n)
            .map(|i| {
                let mu = if n == 1 {
                    mu_min
                } else {
                    mu_min + (mu_max - mu_min) * i as f64 / (n - 1) as f64
                };
                LocusPoint {
                    mu,
                    eigenvalues: l.eigenvalues(mu),
                }
            })
            .collect()
    }

    /// Compares the onset with this damping (searched in [0, `mu_max`]) with the
    /// undamped one ([2]; see [`DampingParadox`]).
    pub fn damping_paradox(&self, mu_max: f64) -> DampingParadox {
        let undamped = self.mu_critical_undamped().or_else(|| self.mu_divergence());
        let damped = self.mu_critical(mu_max);
        let destabilises = match (damped, undamped) {
            (Some(d), Some(u)) => d < u - 10.0 * MU_TOLERANCE,
            (Some(_), None) => true,
            _ => false,
        };
        DampingParadox {
            mu_critical_undamped: undamped,
            mu_critical_damped: damped,
            mu_critical_vanishing_damping: self.mu_critical_vanishing_damping(),
            damping_destabilises: destabilises,
        }
    }
}

/// Steady sliding at t = 0 of a run and its linearisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadySliding {
    /// μ at v_w(0) [-].
    pub mu: f64,
    /// (x, y) of the equilibrium [m].
    pub equilibrium_m: [f64; 2],
    /// Its normal force [N].
    pub normal_force_n: f64,
    pub(super) lin: Linear,
}

impl SteadySliding {
    /// The four eigenvalues of the linearisation (with the law's slope folded into c_x
    /// for μ at the relative speed).
    pub fn eigenvalues(&self) -> [Eigen; 4] {
        self.lin.eigenvalues(self.mu)
    }

    /// max Re λ of the linearisation [1/s].
    pub fn growth_rate_1_s(&self) -> f64 {
        self.lin.growth_rate(self.mu)
    }
}
