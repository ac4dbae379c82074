//! The key table: every scenario key once, with its unit, range, default, slider,
//! group, label and help. The CLI, the URL, the sliders and the property tests all
//! read it.

use super::*;

const fn real(min: f64, max: f64, open_min: bool, open_max: bool) -> Kind {
    Kind::Real {
        min,
        max,
        open_min,
        open_max,
        auto: false,
    }
}
const fn real_auto(min: f64, max: f64, open_min: bool, open_max: bool) -> Kind {
    Kind::Real {
        min,
        max,
        open_min,
        open_max,
        auto: true,
    }
}
pub(super) const fn lin(lo: f64, hi: f64) -> Slider {
    Slider {
        lo,
        hi,
        scale: Scale::Linear,
    }
}
const fn log(lo: f64, hi: f64) -> Slider {
    Slider {
        lo,
        hi,
        scale: Scale::Log,
    }
}
/// Choices and texts have no slider.
const NO_SLIDER: Slider = lin(0.0, 1.0);

/// The `compensator_segments` syntax: the canonical text of a valid profile.
fn segments_check(text: &str) -> Result<String, String> {
    text.parse::<Segments>()
        .map(|s| s.to_string())
        .map_err(|e| e.to_string())
}

/// The `mu_table` syntax: the canonical key form of a valid table (CSV is accepted too).
fn mu_table_check(text: &str) -> Result<String, String> {
    text.parse::<MuTable>()
        .map(|t| t.to_string())
        .map_err(|e| e.to_string())
}

macro_rules! key {
    (real $key:literal, $g:ident, $label:literal, $unit:literal, $kind:expr, $sl:expr, $note:literal, $($f:tt)+) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: $unit, kind: $kind, slider: $sl, note: $note, derived: None, hint: None,
            get: |s| Value::Real(s.$($f)+),
            set: |s, v| if let Value::Real(x) = v { s.$($f)+ = x },
        }
    };
    (opt $key:literal, $g:ident, $label:literal, $unit:literal, $kind:expr, $sl:expr, $note:literal, $f:ident, $d:ident) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: $unit, kind: $kind, slider: $sl, note: $note, derived: Some(Derived::$d), hint: None,
            get: |s| s.$f.map_or(Value::Auto, Value::Real),
            set: |s, v| s.$f = if let Value::Real(x) = v { Some(x) } else { None },
        }
    };
    (count $key:literal, $g:ident, $label:literal, $kind:expr, $sl:expr, $note:literal, $f:ident) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: "", kind: $kind, slider: $sl, note: $note, derived: None, hint: None,
            get: |s| Value::Count(s.$f),
            set: |s, v| if let Value::Count(n) = v { s.$f = n },
        }
    };
    (choice $key:literal, $g:ident, $label:literal, $t:ty, $note:literal, $f:ident) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: "", kind: Kind::Choice(<$t>::NAMES), slider: NO_SLIDER, note: $note, derived: None, hint: None,
            get: |s| Value::Choice(s.$f.name()),
            set: |s, v| if let Value::Choice(c) = v { if let Some(x) = <$t>::from_name(c) { s.$f = x } },
        }
    };
}

/// Every scenario key, in chain order.
pub static KEYS: &[KeySpec] = &[
    key!(real "cylinder_diameter_mm", Rigging, "Cylinder diameter D_c", "mm", real(10.0, 1000.0, false, false), lin(100.0, 400.0), "Table 2: 203 mm", cylinder_diameter_mm),
    key!(real "cylinder_pressure_mpa", Rigging, "Cylinder pressure P", "MPa", real(0.0, 2.0, true, false), lin(0.1, 1.0), "Table 2: 0.38 N/mm²", cylinder_pressure_mpa),
    key!(real "leverage_ratio", Rigging, "Leverage ratio r_L", "", real(0.0, 50.0, true, false), lin(1.0, 6.0), "Table 2: 366:174 = 2.1034", leverage_ratio),
    key!(count "levers_per_axle", Rigging, "Levers per axle n_L", Kind::Count { min: 1, max: 16 }, lin(1.0, 4.0), "Table 2: 2", levers_per_axle),
    key!(count "axles", Rigging, "Braked axles", Kind::Count { min: 1, max: 32 }, lin(1.0, 12.0), "Table 3 implies 6 (Eq. 5 writes ×12)", axles),
    key!(count "blocks", Rigging, "Brake blocks N_b", Kind::Count { min: 1, max: 256 }, lin(4.0, 48.0), "Table 2: 24", blocks),
    key!(real "cylinder_efficiency", Rigging, "Cylinder efficiency η_c", "", real(0.0, 1.0, true, false), lin(0.5, 1.0), "Table 2: 0.9", cylinder_efficiency),
    key!(real "rigging_efficiency", Rigging, "Rigging efficiency η_r", "", real(0.0, 1.0, true, false), lin(0.5, 1.0), "Table 2: 0.9", rigging_efficiency),
    key!(real "mu_design", Rigging, "Design friction μ", "", real(0.0, 1.0, true, false), lin(0.1, 0.6), "Table 2: 0.3; used for the brake-force deceleration", mu_design),
    key!(real "vehicle_mass_kg", Braking, "Vehicle mass", "kg", real(100.0, 1e7, false, false), log(10000.0, 200000.0), "Table 1: 86 500 kg", vehicle_mass_kg),
    key!(real "braking_efficiency", Braking, "Braking efficiency", "", real(0.0, 1.0, true, false), lin(0.05, 1.0), "Table 4: 40 %, the paper's deceleration = efficiency × g", braking_efficiency),
    key!(real "initial_speed_kmh", Braking, "Initial speed v₀", "km/h", real(0.0, 400.0, false, false), lin(0.0, 160.0), "Table 1: 40 km/h", initial_speed_kmh),
    key!(real "adhesion_limit", Braking, "Adhesion limit", "g", real(0.0, 1.0, true, false), lin(0.05, 0.4), "wheel–rail adhesion, roughly 0.1–0.3 g; flags a deceleration above it", adhesion_limit),
    key!(choice "stopping_basis", Braking, "Deceleration basis", StoppingBasis, "what sets the deceleration when deceleration_m_s2 = auto", stopping_basis),
    key!(opt "deceleration_m_s2", Braking, "Wheel deceleration a", "m/s²", real_auto(0.0, 20.0, true, false), lin(0.2, 5.0), "auto = the stopping stage's deceleration; presets: Eq. 13's 3.92", deceleration_m_s2, Deceleration),
    key!(opt "duration_s", Braking, "Simulated time T", "s", real_auto(0.0, 100.0, true, false), log(0.2, 20.0), "auto = the braking time v₀/a; presets: 2.832 s", duration_s, Duration),
    key!(real "block_mass_kg", Block, "Block mass m", "kg", real(0.0, 1000.0, true, false), log(0.1, 20.0), "Table 5: 1.3177 kg", block_mass_kg),
    key!(real "stiffness_n_m", Block, "Stiffness k", "N/m", real(0.0, 1e10, true, false), log(10000.0, 100000000.0), "Table 5: 6.6040e5 N/m", stiffness_n_m),
    KeySpec {
        key: "damping_ratio",
        group: Group::Block,
        label: "Damping ratio ζ",
        unit: "",
        kind: real(0.0, 10.0, false, false),
        slider: lin(0.0, 0.5),
        derived: Some(Derived::DampingRatio),
        hint: None,
        note: "not in the paper: 0.02 assumed; give this or damping_ns_m, not both",
        get: |s| match s.damping {
            Damping::Ratio(z) => Value::Real(z),
            Damping::Coefficient(_) => Value::Absent,
        },
        set: |s, v| {
            if let Value::Real(z) = v {
                s.damping = Damping::Ratio(z)
            }
        },
    },
    KeySpec {
        key: "damping_ns_m",
        group: Group::Block,
        label: "Damping c",
        unit: "N·s/m",
        kind: real(0.0, 1e8, false, false),
        slider: lin(0.0, 2000.0),
        derived: Some(Derived::DampingCoefficient),
        hint: None,
        note: "not in the paper; give this or damping_ratio, not both",
        get: |s| match s.damping {
            Damping::Coefficient(c) => Value::Real(c),
            Damping::Ratio(_) => Value::Absent,
        },
        set: |s, v| {
            if let Value::Real(c) = v {
                s.damping = Damping::Coefficient(c)
            }
        },
    },
    key!(opt "normal_force_kn", Block, "Normal force N", "kN", real_auto(0.0, 1000.0, true, false), lin(1.0, 40.0), "auto = actual block force (10.48 kN); presets: Fig. 8's 9.5147 kN", normal_force_kn, NormalForce),
    key!(real "initial_displacement_m", Block, "Initial displacement y₀", "m", real(-10.0, 10.0, false, false), lin(-0.05, 0.05), "the block's y at t = 0 from its unloaded rest position; 0 = at rest, as the paper starts", initial_displacement_m),
    key!(real "initial_velocity_m_s", Block, "Initial velocity ẏ₀", "m/s", real(-100.0, 100.0, false, false), lin(-2.0, 2.0), "the block's ẏ at t = 0 (ground frame); 0 = at rest", initial_velocity_m_s),
    key!(choice "material", Friction, "Shoe material", Material, "cast-iron = Eq. 16, composite = Eq. 17; table = your own μ(v) points (mu_table)", material),
    key!(real "mu_constant", Friction, "Constant μ", "", real(0.0, 2.0, true, false), lin(0.05, 0.6), "used by material = constant", mu_constant),
    key!(real "mu_k1", Friction, "Karwatzki k1", "", real(0.0, 10.0, true, false), log(0.001, 0.2), "material = custom: μ = k1 (T+k2)/(T+k3) (v+k4)/(v+k5)", mu_coefficients[0]),
    key!(real "mu_k2", Friction, "Karwatzki k2", "kN", real(0.0, 1000.0, false, false), log(1.0, 500.0), "material = custom", mu_coefficients[1]),
    key!(real "mu_k3", Friction, "Karwatzki k3", "kN", real(0.0, 1000.0, true, false), log(1.0, 500.0), "material = custom", mu_coefficients[2]),
    key!(real "mu_k4", Friction, "Karwatzki k4", "km/h", real(0.0, 1000.0, false, false), log(1.0, 500.0), "material = custom", mu_coefficients[3]),
    key!(real "mu_k5", Friction, "Karwatzki k5", "km/h", real(0.0, 1000.0, true, false), log(1.0, 500.0), "material = custom", mu_coefficients[4]),
    key!(choice "friction_speed", Friction, "Friction speed", FrictionSpeed, "wheel = the paper's §5.1; relative = μ(v_rel), Eq. 9", friction_speed),
    key!(real "mu_static_ratio", Friction, "Static friction ratio μ_s/μ(0)", "", real(1.0, 5.0, false, false), lin(1.0, 2.0), "μ_s = ratio × μ(v_rel = 0) of the law; 1 = no static excess", mu_static_ratio),
    key!(choice "contact", Friction, "Contact", ContactMode, "stick-slip: the block sticks while the contact carries the force; stop-at-stick: the paper's model, the run ends at the first v_rel = 0", contact),
    key!(choice "wheel_motion", Braking, "Wheel motion", WheelMode, "braking: v₀ − a t; constant: v₀ throughout (mass on a moving belt)", wheel_motion),
    key!(real "stribeck_mu_coulomb", Friction, "Stribeck μ_C", "", real(0.0, 2.0, true, false), lin(0.05, 0.6), "material = stribeck: μ = μ_C + (μ_S − μ_C) exp(−(|v|/v_S)^δ) + μ_v |v|", stribeck_mu_coulomb),
    key!(real "stribeck_mu_static", Friction, "Stribeck μ_S", "", real(0.0, 2.0, true, false), lin(0.05, 0.8), "material = stribeck: μ at standstill", stribeck_mu_static),
    key!(real "stribeck_speed_m_s", Friction, "Stribeck speed v_S", "m/s", real(0.001, 100.0, false, false), log(0.01, 20.0), "material = stribeck: where μ falls from μ_S to μ_C", stribeck_speed_m_s),
    key!(real "stribeck_exponent", Friction, "Stribeck exponent δ", "", real(1.0, 5.0, false, false), lin(1.0, 3.0), "material = stribeck; δ ≥ 1 keeps dμ/dv finite at standstill", stribeck_exponent),
    key!(real "lugre_sigma0_1_m", Friction, "LuGre bristle stiffness σ₀", "1/m", real(1.0, 1e9, false, false), log(1e3, 1e7), "material = lugre: per newton of N; F = N (σ₀ z + σ₁ ż + σ₂ v), ż = v − σ₀ |v| z / g(v), g the stribeck_* curve", lugre_sigma0_1_m),
    key!(real "lugre_sigma1_s_m", Friction, "LuGre bristle damping σ₁", "s/m", real(0.0, 1e6, false, false), lin(0.0, 1000.0), "material = lugre: per newton of N; Table I: √10⁵ = 316.2", lugre_sigma1_s_m),
    key!(real "lugre_sigma2_s_m", Friction, "LuGre viscous σ₂", "s/m", real(0.0, 10.0, false, false), lin(0.0, 1.0), "material = lugre: per newton of N; Table I: 0.4", lugre_sigma2_s_m),
    key!(real "stribeck_viscous_s_m", Friction, "Viscous slope μ_v", "s/m", real(0.0, 1.0, false, false), lin(0.0, 0.05), "material = stribeck: rising part of the curve", stribeck_viscous_s_m),
    KeySpec {
        key: "mu_table",
        group: Group::Friction,
        label: "μ(v) table",
        unit: "km/h",
        kind: Kind::Text {
            check: mu_table_check,
            syntax: "v_kmh:mu,… (3 to 1000 points, speeds rising, 0 < μ ≤ 2), or two-column CSV",
        },
        slider: NO_SLIDER,
        derived: None,
        hint: None,
        note: "material = table: a measured curve, interpolated by a monotone cubic (Fritsch–Carlson) so that dμ/dv is continuous and rises or falls only where the points do; held at its end values beyond the table; default: Eq. 16 at 9.5147 kN sampled every 10 km/h",
        get: |s| Value::Text(s.mu_table.to_string()),
        set: |s, v| {
            if let Value::Text(t) = v {
                if let Ok(x) = t.parse() {
                    s.mu_table = x
                }
            }
        },
    },
    key!(real "rtol", Solver, "Relative tolerance", "", real(1e-13, 0.1, false, false), log(1e-10, 0.001), "DOPRI5 rtol", rtol),
    key!(real "atol", Solver, "Absolute tolerance", "", real(1e-16, 1.0, false, false), log(1e-14, 1e-06), "DOPRI5 atol (m and m/s)", atol),
    key!(count "max_steps", Solver, "Step budget", Kind::Count { min: 100, max: 10_000_000 }, log(1000.0, 1000000.0), "DOPRI5's (or RODAS4's) accepted + rejected steps, and the exact step's sub-steps beyond one per output interval, before the solver gives up (one exact step per output interval is not counted); where integrator = auto took exact steps and they use the budget, the run is redone with DOPRI5", max_steps),
    key!(choice "integrator", Solver, "Integrator", Integrator, "exact = the exact propagator where the block's equation is linear (μ at the wheel speed, a flat law, stick), DOPRI5 elsewhere; auto = exact where it is the cheaper (rtol ≤ 1e-8, or a mount stiff beside f_s), RODAS4 from the start where the block declares itself stiff (LuGre's bristles, or a law read at v_rel that rises steeply: DOPRI5 overshoots its sliding equilibrium), and the run redone with RODAS4 where DOPRI5 uses its budget held by its stability limit; dopri5 = DOPRI5 throughout; stiff = as auto, with RODAS4 (L-stable, order 4) instead of DOPRI5 in the other phases, for a mount so stiff that DOPRI5 is held by its stability limit", integrator),
    key!(real "sample_rate_hz", Solver, "Sample rate f_s", "Hz", real(1.0, 1e6, false, false), log(500.0, 50000.0), "uniform resampling of the dense output", sample_rate_hz),
    key!(choice "spectrum_signal", Spectrum, "Spectrum signal", SpectrumSignal, "presets: relative-velocity, the signal behind the paper's 0.3531 Hz", spectrum_signal),
    key!(opt "spectrogram_window_s", Spectrum, "Spectrogram window", "s", real_auto(0.005, 10.0, false, false), log(0.01, 1.0), "auto = 10 periods of f_n (≥ 50 ms, ≤ a quarter of the record): long enough to resolve f_n, short enough to follow a ring-down", spectrogram_window_s, SpectrogramWindow),
    key!(real "spectrogram_overlap", Spectrum, "Spectrogram overlap", "", real(0.0, 0.95, false, false), lin(0.0, 0.95), "share of each window that the next one repeats", spectrogram_overlap),
    key!(real "compensator_diameter_mm", Compensator, "Rod diameter d", "mm", real(1.0, 500.0, false, false), lin(10.0, 60.0), "§7: 30 mm", compensator_diameter_mm),
    key!(real "compensator_length_mm", Compensator, "Rod length L", "mm", real(10.0, 10000.0, false, false), lin(100.0, 600.0), "§7: 290 mm", compensator_length_mm),
    key!(real "youngs_modulus_gpa", Compensator, "Young's modulus E", "GPa", real(1.0, 1000.0, false, false), lin(50.0, 400.0), "Table 6: 200 GPa", youngs_modulus_gpa),
    key!(real "density_kg_m3", Compensator, "Density ρ", "kg/m³", real(100.0, 30000.0, false, false), lin(1000.0, 20000.0), "Table 6: 7850 kg/m³", density_kg_m3),
    key!(real "poisson_ratio", Compensator, "Poisson's ratio ν", "", real(0.0, 0.499, false, false), lin(0.0, 0.49), "Table 6: 0.29", poisson_ratio),
    KeySpec {
        key: "compensator_segments",
        group: Group::Compensator,
        label: "Profile (segments)",
        unit: "mm",
        kind: Kind::Text {
            check: segments_check,
            syntax: "DxL[tP],… (e.g. 30x120,24x170t3) or empty",
        },
        slider: NO_SLIDER,
        derived: None,
        hint: None,
        note: "segments from the fixed end, diameter x length [mm], tP = threaded with pitch P [mm] (stiffness from the root diameter, mass from the mean); empty = the plain rod of compensator_diameter_mm × compensator_length_mm",
        get: |s| Value::Text(s.compensator_segments.to_string()),
        set: |s, v| {
            if let Value::Text(t) = v {
                if let Ok(x) = t.parse() {
                    s.compensator_segments = x
                }
            }
        },
    },
    key!(choice "mount", Compensator, "Block mount", Mount, "spring = the paper's (the block on its own k); rod-tip = the block's mass at the compensator's free end (needs boundary = clamped-free)", mount),
    KeySpec {
        key: "compensator_axial_force_kn",
        group: Group::Compensator,
        label: "Axial force P",
        unit: "kN",
        kind: real(-10000.0, 10000.0, false, false),
        slider: lin(-100.0, 300.0),
        derived: None,
        hint: Some(Hint::RodLineForce),
        note: "compression positive, tension negative; beyond the buckling load it is accepted and reported as buckled (no real bending frequency)",
        get: |s| Value::Real(s.compensator_axial_force_kn),
        set: |s, v| {
            if let Value::Real(x) = v {
                s.compensator_axial_force_kn = x
            }
        },
    },
    key!(real "yield_strength_mpa", Compensator, "Yield strength σ_y", "MPa", real(0.0, 5000.0, true, false), lin(200.0, 1500.0), "Table 6: AISI 1045, 589 MPa", yield_strength_mpa),
    key!(choice "boundary", Compensator, "Supports", Boundary, "the paper: one end fixed (clamped-free)", boundary),
    key!(choice "beam_theory", Compensator, "Beam theory", BeamTheory, "timoshenko: shear (Cowper κ) and rotary inertia", beam_theory),
    key!(count "elements", Compensator, "Elements", Kind::Count { min: 1, max: 5000 }, log(1.0, 400.0), "beam elements along the rod", elements),
    key!(choice "compensator_model", Compensator, "Compensator model", CompensatorModel, "beam = Timoshenko/Euler–Bernoulli elements; solid = axisymmetric solid with Fourier harmonics 0–2 (fixed end face: needs mount = spring, boundary = clamped-free, no axial force); its modes then feed the resonance table", compensator_model),
    key!(real "solid_mesh_mm", Compensator, "Solid mesh size h", "mm", real(0.5, 50.0, false, false), lin(2.0, 15.0), "element size of the solid model (compensator_model = solid); the paper's Fig. 17 goes down to 3 mm; finer is slower (about 30 ms at 3 mm, 8 ms at 5 mm for 30 × 290 mm)", solid_mesh_mm),
    key!(real "resonance_margin_percent", Resonance, "Resonance margin", "%", real(0.0, 100.0, true, false), lin(1.0, 50.0), "|f_exc − f_mode| / f_mode within this is resonant", resonance_margin_percent),
    key!(choice "model", ModeCoupling, "Model", ModelKind, "block = the paper's; mode-coupling adds Hoffmann et al.'s 2-DOF analysis and its time response", model),
    key!(real "mc_mass_kg", ModeCoupling, "Block mass m", "kg", real(0.0, 1000.0, true, false), log(0.1, 10.0), "mode coupling (preset: 1 kg)", mc_mass_kg),
    key!(real "mc_k1_n_m", ModeCoupling, "Spring k₁", "N/m", real(0.0, 1e10, true, false), log(1e4, 1e8), "mode coupling: spring at α₁", mc_k1_n_m),
    key!(real "mc_k2_n_m", ModeCoupling, "Spring k₂", "N/m", real(0.0, 1e10, true, false), log(1e4, 1e8), "mode coupling: spring at α₂", mc_k2_n_m),
    key!(real "mc_alpha1_deg", ModeCoupling, "Angle α₁", "°", real(0.0, 180.0, false, false), lin(0.0, 180.0), "from the tangential axis x", mc_alpha1_deg),
    key!(real "mc_alpha2_deg", ModeCoupling, "Angle α₂", "°", real(0.0, 180.0, false, false), lin(0.0, 180.0), "α₂ = 180° − α₁ with k₁ = k₂ is symmetric: no flutter", mc_alpha2_deg),
    key!(real "mc_contact_stiffness_n_m", ModeCoupling, "Contact stiffness k_c", "N/m", real(0.0, 1e10, true, false), log(1e4, 1e8), "normal force N = N₀ + k_c y", mc_contact_stiffness_n_m),
    key!(real "mc_preload_kn", ModeCoupling, "Preload N₀", "kN", real(0.0, 1000.0, true, false), lin(0.5, 40.0), "presses the block on the tread", mc_preload_kn),
    key!(real "mc_damping_x_ns_m", ModeCoupling, "Damping c_x", "N·s/m", real(0.0, 1e6, false, false), lin(0.0, 200.0), "tangential; unequal c_x, c_y can lower μ_crit", mc_damping_x_ns_m),
    key!(real "mc_damping_y_ns_m", ModeCoupling, "Damping c_y", "N·s/m", real(0.0, 1e6, false, false), lin(0.0, 200.0), "normal", mc_damping_y_ns_m),
    key!(real "compensator_damping_ratio", Resonance, "Compensator damping ζ_c", "", real(0.0, 0.5, false, false), lin(0.0, 0.05), "not in the paper: 0.005 assumed (steel rod with clamped end and threads); sets the amplification", compensator_damping_ratio),
];
