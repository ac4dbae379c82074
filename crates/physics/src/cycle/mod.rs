//! Steady states of the block on a belt: steady sliding, the periodic orbits around it
//! (limit cycles, with and without stick), their Floquet multipliers, the Hopf point
//! where they are born and its type, and their continuation in a parameter.
//!
//! ```text
//! m ÿ + c ẏ + k y = F,   v_rel = v_b − ẏ,   v_b constant (the belt, WheelMotion::Constant)
//! slip (d = sgn v_rel):  F = d μ(v_s) N,    v_s = v_rel or v_b (FrictionSpeed)
//! stick:                 ẏ = v_b, F = R = c v_b + k y, while |R| ≤ μ_h N
//! steady sliding         ẏ = 0,  y* = μ(v_b) N / k
//!   linearised           m δÿ + (c + s N μ'(v_b)) δẏ + k δy = 0,  s = 1 (v_s = v_rel), 0
//! section Σ              ẏ = 0 with ÿ < 0 (y > y*): every orbit round y* crosses it once
//!                        per period, at its largest y
//! return map             P: y₀ ↦ y at the next crossing of Σ;  orbit ⇔ P(y₀) = y₀
//! ```
//!
//! **Shooting.** An orbit is a fixed point of P, found by Newton's method on
//! G(y₀) = P(y₀) − y₀ with G' = P' − 1. One revolution is integrated phase by phase
//! (DOPRI5 with rtol 10⁻¹⁰ by default; the stick phase in closed form, y growing at v_b
//! until R reaches μ_h N) together with the variational equations Φ' = J Φ, Φ(0) = I, and
//! at every phase change Φ is multiplied by the saltation matrix [1, 2]
//! ```text
//! S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻)        n: the switching surface's normal
//! slip → stick  (n = (0, 1)):  S = [[1, 0], [0, 0]]         the stick forgets ẏ
//! stick → slip  (n = (k, 0)):  S = [[1, 0], [a⁺/v_b, 1]]    a⁺ = ÿ just after
//! slip → slip   (reversal):    S = [[1, 0], [0, a⁺/a⁻]]
//! ```
//! so that Φ(T) is the monodromy matrix M of the orbit. One multiplier is 1 (the
//! direction along the flow); the other equals P'(y₀) = M₀₀ − (ẏ/ÿ) M₁₀ at the return
//! (ẏ = 0 there, so P' = M₀₀): an orbit with a stick has P' = 0 exactly, its states
//! collapsed onto one. The orbit is stable where |P'| < 1.
//!
//! **No period doubling, no torus.** The block has two states; its flow is planar and
//! orbits cannot cross, so P is monotone (P' ≥ 0) and the only ways a cycle of this
//! model changes are folds (P' = 1) and grazing, where a sliding orbit first touches
//! v_rel = 0 and acquires a stick. The continuation still checks for a multiplier through
//! −1 and a complex pair through the unit circle (a more-state model would show them);
//! here it reports none, as it must.
//!
//! **LuGre** ([`bristle`]). The bristle state w = σ₀ z is a third coordinate: the return
//! map P(y₀, w₀) is two-dimensional. It is reduced to y₀ by solving the bristles' own
//! return w*(y₀) first (Newton's method, one to three revolutions: the bristles forget
//! fast), so that P̃(y₀) = P_y(y₀, w*(y₀)) takes the shooting and the continuation
//! here unchanged; P̃' = 1 exactly where P has a multiplier 1, and the orbit's
//! stability is read from both of DP's multipliers (a 3-state flow can also double its
//! period or shed a torus: the continuation reports both). The flow is continuous
//! across v_rel = 0, so there is no saltation; the contact has no discrete stick, and an
//! orbit "sticks" where it creeps, |v_rel| < 0.1 v_S. Steady sliding's stability is the
//! cubic's ([`stability::lugre`]), the Hopf point where its complex pair crosses, and
//! the first Lyapunov coefficient comes from Kuznetsov's projection formula on
//! (y, ẏ, w) with differences for the multilinear forms ([`normal_form`]). Where a
//! growing cycle reaches the creep its multiplier grows without bound (a slightly
//! larger orbit creeps and forgets its start): the smooth counterpart of grazing, where
//! the continuation stops the sliding branch once the multiplier passes 10³.
//!
//! **The Hopf point.** Where c + N μ'(v_b) = 0 (μ at v_rel) steady sliding loses
//! stability in a pair λ = ±iω, ω = √(k/m). Written as ẋ = −ω y + f(x, y), ẏ = ω x with
//! x = δẏ, y = ω δy and f(x) = (−c x + N (μ(v_b − x) − μ(v_b)))/m, the first Lyapunov
//! coefficient [3, Eq. (3.4.11)] is
//! ```text
//! a = (1/16) [f_xxx + f_xyy + g_xxy + g_yyy]
//!   + (1/(16ω)) [f_xy (f_xx + f_yy) − g_xy (g_xx + g_yy) − f_xx g_xx + f_yy g_yy]
//!   = f_xxx / 16 = −N μ'''(v_b) / (16 m)     [s/m²]   (g = 0, f depends on x only)
//! ```
//! the radial equation of the normal form being ṙ = α r + a r³ in the velocity amplitude
//! r [m/s], α = −(c + N μ'(v_b))/(2m). a < 0: supercritical (a stable cycle of amplitude
//! √(−α/a) where sliding is unstable); a > 0: subcritical (an unstable cycle where
//! sliding is stable, which grows to meet the stick–slip cycle: hysteresis).
//!
//! References:
//! 1. R. I. Leine, D. H. van Campen, B. L. van de Vrande, "Bifurcations in nonlinear
//!    discontinuous systems", Nonlinear Dynamics 23 (2000) 105–164, §3–§5 (saltation
//!    matrices, the stick–slip orbit's multipliers, the belt with Stribeck friction).
//! 2. M. di Bernardo, C. J. Budd, A. R. Champneys, P. Kowalczyk, *Piecewise-smooth
//!    Dynamical Systems*, Springer 2008, §2.5 (the saltation matrix), §7 (grazing).
//! 3. J. Guckenheimer, P. Holmes, *Nonlinear Oscillations, Dynamical Systems, and
//!    Bifurcations of Vector Fields*, Springer 1983, §3.4 (Hopf), Eq. (3.4.11).
//! 4. K. Popp, P. Stelter, "Stick-slip vibrations and chaos", Phil. Trans. R. Soc.
//!    Lond. A 332 (1990) 89–105 (the belt-driven oscillator's stick–slip cycle).
//! 5. H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
//!    problems", in *Applications of Bifurcation Theory*, Academic Press 1977
//!    (pseudo-arclength continuation).

pub mod belt;
pub mod bristle;
pub mod continuation;
pub mod floquet;
pub mod graze;
pub mod normal_form;
pub mod probe;
pub mod shoot;
pub mod sweep;
#[cfg(test)]
mod tests;

pub use belt::{Belt, CycleError, CycleOptions, Equilibrium, HopfKind};
pub use continuation::{
    continue_branch, Branch, BranchPoint, ContinuationOptions, Continuer, Special,
};
pub use shoot::{find_orbit, revolution, Orbit, Revolution};

#[cfg(test)]
mod bristle_tests;
