//! The one parameter set of brakevib.
//!
//! A [`Scenario`] is shared by the CLI (`--set KEY=VALUE`), the URL query of the web
//! app, the tests and the benchmarks. Every key is described once, in [`KEYS`]: its
//! unit, its allowed range, its default and its meaning. Parsing, validation, the
//! `brakevib keys` listing, the URL round trip and the sliders of the web page are all
//! driven by that table, so they cannot disagree.
//!
//! Defaults are the paper's cast-iron case ([`Scenario::paper_cast_iron`]). The paper
//! gives no damping for the brake block; brakevib assumes a damping ratio of 0.02 and
//! says so wherever the value is shown.

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::error::ScenarioError;

/// Standard gravity g₀ [m/s²], the value behind the paper's 3.924 m/s² = 0.4 g.
pub const G_M_S2: f64 = 9.81;

/// Largest uniform record the spectrum stage accepts [samples] (duration × rate).
pub const MAX_SAMPLES: usize = 1 << 20;

/// Friction law of the brake shoe.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Material {
    /// Karwatzki law for cast iron, paper Eq. (16).
    CastIron,
    /// Karwatzki law for composite shoes, paper Eq. (17).
    Composite,
    /// Constant coefficient `mu_constant`.
    Constant,
    /// Karwatzki form with the user's coefficients `mu_k1` … `mu_k5`.
    Custom,
}

/// At which speed the friction coefficient is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionSpeed {
    /// μ at the wheel tread speed: the paper's §5.1 and Eq. (11).
    Wheel,
    /// μ at the relative sliding speed v_rel = v_wheel − ẏ, as Eq. (9) writes it.
    Relative,
}

/// Which signal the spectrum stage analyses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumSignal {
    /// Block velocity ẏ [m/s] (the paper's §4.5 names this signal).
    BlockVelocity,
    /// Relative sliding velocity v_rel [m/s] (what reproduces the paper's 0.3531 Hz).
    RelativeVelocity,
    /// Friction force F_u [N].
    FrictionForce,
}

impl SpectrumSignal {
    /// Unit of the signal.
    pub fn unit(self) -> &'static str {
        match self {
            SpectrumSignal::BlockVelocity | SpectrumSignal::RelativeVelocity => "m/s",
            SpectrumSignal::FrictionForce => "N",
        }
    }
}

/// Supports of the compensator rod.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Boundary {
    /// Clamped at x = 0, free at x = L (the paper's "one end fixed").
    ClampedFree,
    /// Pinned at both ends.
    PinnedPinned,
    /// Clamped at x = 0, pinned at x = L.
    ClampedPinned,
    /// Clamped at both ends.
    ClampedClamped,
}

/// Beam theory of the compensator's bending elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeamTheory {
    /// Shear deformation (Cowper coefficient) and rotary inertia.
    Timoshenko,
    /// Classical thin-beam theory.
    EulerBernoulli,
}

/// Where the deceleration of the vehicle comes from when it is not given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StoppingBasis {
    /// The paper's Table 4: deceleration = braking efficiency × g.
    Efficiency,
    /// From the brake force: blocks × μ_design × F_b,actual / vehicle mass.
    BrakeForce,
}

/// Damping of the brake block, given one of two ways.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Damping {
    /// Damping ratio ζ = c / (2√(k m)) [-].
    Ratio(f64),
    /// Viscous damping coefficient c [N·s/m].
    Coefficient(f64),
}

/// Every input of the chain. Field names carry their units; [`KEYS`] gives the ranges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Brake cylinder diameter D_c [mm], 10 ≤ D_c ≤ 1000.
    pub cylinder_diameter_mm: f64,
    /// Brake cylinder pressure P [MPa = N/mm²], 0 < P ≤ 2.
    pub cylinder_pressure_mpa: f64,
    /// Leverage ratio r_L [-], 0 < r_L ≤ 50 (paper: 366/174).
    pub leverage_ratio: f64,
    /// Levers per axle n_L [-], 1 ≤ n_L ≤ 16.
    pub levers_per_axle: u32,
    /// Braked axles of the vehicle [-], 1 ≤ axles ≤ 32 (Table 3 implies 6).
    pub axles: u32,
    /// Brake blocks of the vehicle N_b [-], 1 ≤ N_b ≤ 256.
    pub blocks: u32,
    /// Brake cylinder efficiency η_c [-], 0 < η_c ≤ 1.
    pub cylinder_efficiency: f64,
    /// Rigging efficiency η_r [-], 0 < η_r ≤ 1.
    pub rigging_efficiency: f64,
    /// Design friction coefficient for the brake-force deceleration [-], 0 < μ ≤ 1.
    pub mu_design: f64,
    /// Vehicle mass [kg], 100 ≤ m ≤ 10⁷.
    pub vehicle_mass_kg: f64,
    /// Braking efficiency [-] (paper: 0.4, deceleration = efficiency × g), 0 < η ≤ 1.
    pub braking_efficiency: f64,
    /// Speed at the start of braking [km/h], 0 ≤ v₀ ≤ 400.
    pub initial_speed_kmh: f64,
    /// Wheel–rail adhesion limit as a fraction of g [-], 0 < limit ≤ 1.
    pub adhesion_limit: f64,
    /// What sets the deceleration when `deceleration_m_s2` is `None`.
    pub stopping_basis: StoppingBasis,
    /// Wheel deceleration of the vibration model [m/s²], 0 < a ≤ 20; `None` = from stopping.
    pub deceleration_m_s2: Option<f64>,
    /// Simulated time [s], 0 < T ≤ 100; `None` = the braking time.
    pub duration_s: Option<f64>,
    /// Equivalent block mass m [kg], 0 < m ≤ 1000.
    pub block_mass_kg: f64,
    /// Mounting stiffness k [N/m], 0 < k ≤ 10¹⁰.
    pub stiffness_n_m: f64,
    /// Block damping, as a ratio ζ ∈ [0, 10] or a coefficient c ∈ [0, 10⁸] N·s/m.
    pub damping: Damping,
    /// Normal force on the block N [kN], 0 < N ≤ 1000; `None` = actual block force.
    pub normal_force_kn: Option<f64>,
    /// Friction law of the shoe.
    pub material: Material,
    /// Constant friction coefficient [-] for `material = constant`, 0 < μ ≤ 2.
    pub mu_constant: f64,
    /// Karwatzki coefficients k1…k5 for `material = custom` (see [`crate::friction`]).
    pub mu_coefficients: [f64; 5],
    /// At which speed μ is evaluated.
    pub friction_speed: FrictionSpeed,
    /// Relative tolerance of the ODE solver [-], 10⁻¹³ ≤ rtol ≤ 0.1.
    pub rtol: f64,
    /// Absolute tolerance of the ODE solver [m, m/s], 10⁻¹⁶ ≤ atol ≤ 1.
    pub atol: f64,
    /// Step budget of the ODE solver [steps], 100 ≤ n ≤ 10⁷.
    pub max_steps: u32,
    /// Uniform resampling rate of the solution [Hz], 1 ≤ f_s ≤ 10⁶.
    pub sample_rate_hz: f64,
    /// Signal the spectrum stage analyses.
    pub spectrum_signal: SpectrumSignal,
    /// Compensator rod diameter [mm], 1 ≤ d ≤ 500.
    pub compensator_diameter_mm: f64,
    /// Compensator rod length [mm], 10 ≤ L ≤ 10000.
    pub compensator_length_mm: f64,
    /// Young's modulus of the rod E [GPa], 1 ≤ E ≤ 1000.
    pub youngs_modulus_gpa: f64,
    /// Density of the rod ρ [kg/m³], 100 ≤ ρ ≤ 30000.
    pub density_kg_m3: f64,
    /// Poisson's ratio of the rod ν [-], 0 ≤ ν ≤ 0.499.
    pub poisson_ratio: f64,
    /// Supports of the rod.
    pub boundary: Boundary,
    /// Beam theory of the bending elements.
    pub beam_theory: BeamTheory,
    /// Finite elements along the rod [-], 1 ≤ n ≤ 5000.
    pub elements: u32,
    /// Margin within which an excitation counts as resonant [%], 0 < margin ≤ 100.
    pub resonance_margin_percent: f64,
    /// Modal damping ratio of the compensator ζ_c [-], 0 ≤ ζ_c ≤ 0.5; used for the
    /// amplification of each excitation–mode pair. Not in the paper: 0.005 assumed (see
    /// [`COMPENSATOR_DAMPING_RATIO`]).
    pub compensator_damping_ratio: f64,
}

/// The assumed modal damping ratio of the compensator rod [-].
///
/// Steel's own material damping is a loss factor η of about 10⁻⁴–10⁻³ (ζ = η/2); a rod
/// in a brake rigging also loses energy at its threads, pins and clamped end, which
/// typically brings bolted or clamped steel members to ζ ≈ 0.002–0.02. 0.005 sits low
/// in that range on purpose: less damping means a higher peak amplification, so the
/// verdict errs on the safe side. It is an assumption, shown wherever it is used.
pub const COMPENSATOR_DAMPING_RATIO: f64 = 0.005;

/// Cast-iron Karwatzki coefficients (k1…k5) equivalent to the paper's Eq. (16).
pub const CAST_IRON_K: [f64; 5] = [0.024, 62.5, 12.5, 100.0, 20.0];
/// Composite Karwatzki coefficients (k1…k5) equivalent to the paper's Eq. (17).
pub const COMPOSITE_K: [f64; 5] = [0.055, 200.0, 50.0, 150.0, 75.0];

impl Scenario {
    /// The paper's cast-iron case: Tables 1, 2, 5 and 6, Eq. (13), Fig. 8's 9.5147 kN.
    pub fn paper_cast_iron() -> Self {
        Scenario {
            cylinder_diameter_mm: 203.0,
            cylinder_pressure_mpa: 0.38,
            leverage_ratio: 366.0 / 174.0,
            levers_per_axle: 2,
            axles: 6,
            blocks: 24,
            cylinder_efficiency: 0.9,
            rigging_efficiency: 0.9,
            mu_design: 0.3,
            vehicle_mass_kg: 86_500.0,
            braking_efficiency: 0.4,
            initial_speed_kmh: 40.0,
            adhesion_limit: 0.15,
            stopping_basis: StoppingBasis::Efficiency,
            deceleration_m_s2: Some(3.92),
            duration_s: Some(2.832),
            block_mass_kg: 1.3177,
            stiffness_n_m: 6.6040e5,
            damping: Damping::Ratio(0.02),
            normal_force_kn: Some(9.5147),
            material: Material::CastIron,
            mu_constant: 0.3,
            mu_coefficients: CAST_IRON_K,
            friction_speed: FrictionSpeed::Wheel,
            rtol: 1e-6,
            atol: 1e-9,
            max_steps: 200_000,
            sample_rate_hz: 10_000.0,
            spectrum_signal: SpectrumSignal::RelativeVelocity,
            compensator_diameter_mm: 30.0,
            compensator_length_mm: 290.0,
            youngs_modulus_gpa: 200.0,
            density_kg_m3: 7850.0,
            poisson_ratio: 0.29,
            boundary: Boundary::ClampedFree,
            beam_theory: BeamTheory::Timoshenko,
            elements: 40,
            resonance_margin_percent: 10.0,
            compensator_damping_ratio: COMPENSATOR_DAMPING_RATIO,
        }
    }

    /// The paper's composite case: as cast iron, with Eq. (17).
    pub fn paper_composite() -> Self {
        Scenario {
            material: Material::Composite,
            ..Self::paper_cast_iron()
        }
    }

    /// A named preset, or an error listing the known names.
    pub fn preset(name: &str) -> Result<Self, ScenarioError> {
        PRESETS
            .iter()
            .find(|p| p.name == name)
            .map(|p| (p.build)())
            .ok_or_else(|| ScenarioError::UnknownPreset {
                name: name.to_owned(),
                known: PRESETS
                    .iter()
                    .map(|p| p.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Damping coefficient c [N·s/m] whichever way it was given.
    pub fn damping_ns_m(&self) -> f64 {
        match self.damping {
            Damping::Ratio(z) => 2.0 * z * (self.stiffness_n_m * self.block_mass_kg).sqrt(),
            Damping::Coefficient(c) => c,
        }
    }

    /// Damping ratio ζ [-] whichever way it was given.
    pub fn damping_ratio(&self) -> f64 {
        match self.damping {
            Damping::Ratio(z) => z,
            Damping::Coefficient(c) => c / (2.0 * (self.stiffness_n_m * self.block_mass_kg).sqrt()),
        }
    }

    /// Sets one key from its text form, checking type and range.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ScenarioError> {
        let spec = KeySpec::find(key)?;
        let v = spec.parse(value)?;
        (spec.set)(self, v);
        Ok(())
    }

    /// The text form of one key's value (as `set` reads it back).
    pub fn get(&self, key: &str) -> Result<String, ScenarioError> {
        Ok(KeySpec::find(key)?.get_text(self))
    }

    /// Applies `KEY=VALUE` pairs in order. Giving both damping keys is an error.
    pub fn apply_pairs<'a, I>(&mut self, pairs: I) -> Result<(), ScenarioError>
    where
        I: IntoIterator<Item = (&'a str, &'a str)>,
    {
        let (mut ratio, mut coeff) = (false, false);
        for (k, v) in pairs {
            ratio |= k == "damping_ratio";
            coeff |= k == "damping_ns_m";
            if ratio && coeff {
                return Err(ScenarioError::BothDamping);
            }
            self.set(k, v)?;
        }
        self.validate()
    }

    /// Parses one `KEY=VALUE` argument into its two halves.
    pub fn split_pair(arg: &str) -> Result<(&str, &str), ScenarioError> {
        arg.split_once('=')
            .map(|(k, v)| (k.trim(), v.trim()))
            .ok_or_else(|| ScenarioError::Malformed {
                item: arg.to_owned(),
            })
    }

    /// Checks every key's range and the constraints between keys.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for spec in KEYS {
            spec.check((spec.get)(self))?;
        }
        if let Some(t) = self.duration_s {
            let n = t * self.sample_rate_hz;
            if n > MAX_SAMPLES as f64 {
                return Err(ScenarioError::TooManySamples {
                    samples: n,
                    max: MAX_SAMPLES,
                });
            }
        }
        Ok(())
    }

    /// The whole scenario as a URL query (`key=value&…`, every key, CLI names).
    pub fn to_query(&self) -> String {
        KEYS.iter()
            .filter_map(|spec| match (spec.get)(self) {
                Value::Absent => None,
                _ => Some(format!(
                    "{}={}",
                    spec.key,
                    encode_component(&spec.get_text(self))
                )),
            })
            .collect::<Vec<_>>()
            .join("&")
    }

    /// Reads a URL query written by [`Scenario::to_query`] (a leading `?` is allowed).
    ///
    /// Keys missing from the query keep the value of `preset=` (if given first) or the
    /// default; unknown keys and bad values are errors that name the key.
    pub fn from_query(query: &str) -> Result<Self, ScenarioError> {
        let query = query.strip_prefix('?').unwrap_or(query);
        let mut items = Vec::new();
        for part in query.split('&').filter(|p| !p.is_empty()) {
            let (k, v) = part.split_once('=').unwrap_or((part, ""));
            items.push((decode_component(k)?, decode_component(v)?));
        }
        let mut scenario = Scenario::default();
        let mut rest = Vec::with_capacity(items.len());
        for (k, v) in &items {
            if k == "preset" {
                scenario = Scenario::preset(v)?;
            } else {
                rest.push((k.as_str(), v.as_str()));
            }
        }
        // Under `to_query`, both damping keys never appear; a hand-edited link with both
        // is an error like on the CLI. The key that is not given becomes derived.
        scenario.apply_pairs(rest)?;
        Ok(scenario)
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario::paper_cast_iron()
    }
}

/// A named starting point for a scenario.
pub struct Preset {
    /// Name used by `--preset` and `preset=`.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Builds the scenario.
    pub build: fn() -> Scenario,
}

/// The presets, in the order `brakevib presets` lists them.
pub const PRESETS: &[Preset] = &[
    Preset {
        name: "paper-cast-iron",
        description: "Kunla & Suebsomran 2026, cast-iron shoe (Eq. 16), 40 km/h at 3.92 m/s², T = 2.832 s, N = 9.5147 kN; damping ratio 0.02 assumed",
        build: Scenario::paper_cast_iron,
    },
    Preset {
        name: "paper-composite",
        description: "Kunla & Suebsomran 2026, composite shoe (Eq. 17), otherwise as paper-cast-iron; damping ratio 0.02 assumed",
        build: Scenario::paper_composite,
    },
];

/// A key's value in typed form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A real number.
    Real(f64),
    /// A whole number.
    Count(u32),
    /// One of the key's choices.
    Choice(&'static str),
    /// `auto`: derived from other stages.
    Auto,
    /// Not given this way (the other damping key is in use).
    Absent,
}

/// What values a key takes.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// Real number in a range; `open_min`/`open_max` exclude the bound; `log` suggests a
    /// logarithmic slider; `auto` allows the text `auto`.
    Real {
        min: f64,
        max: f64,
        open_min: bool,
        open_max: bool,
        log: bool,
        auto: bool,
    },
    /// Whole number in `min..=max`.
    Count { min: u32, max: u32 },
    /// One of the names.
    Choice(&'static [&'static str]),
}

/// Groups of keys, in the order of the chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Group {
    /// Brake rigging (Eqs. 1–7).
    Rigging,
    /// Vehicle and braking (Table 4).
    Braking,
    /// Friction law.
    Friction,
    /// Brake block model (Eqs. 8–15).
    Block,
    /// ODE solver and resampling.
    Solver,
    /// Spectrum.
    Spectrum,
    /// Compensator modal analysis.
    Compensator,
    /// Resonance verdict.
    Resonance,
}

impl Group {
    /// Every group, in chain order.
    pub const ALL: [Group; 8] = [
        Group::Rigging,
        Group::Braking,
        Group::Friction,
        Group::Block,
        Group::Solver,
        Group::Spectrum,
        Group::Compensator,
        Group::Resonance,
    ];

    /// Heading for the group.
    pub fn title(self) -> &'static str {
        match self {
            Group::Rigging => "Brake rigging",
            Group::Braking => "Vehicle and braking",
            Group::Friction => "Friction",
            Group::Block => "Brake block",
            Group::Solver => "Solver",
            Group::Spectrum => "Spectrum",
            Group::Compensator => "Compensator",
            Group::Resonance => "Resonance",
        }
    }
}

/// One scenario key: name, meaning, unit, range and accessors.
pub struct KeySpec {
    /// Name as used on the CLI and in the URL.
    pub key: &'static str,
    /// Group of the chain it belongs to.
    pub group: Group,
    /// Short label with the symbol, e.g. "Normal force N".
    pub label: &'static str,
    /// Unit, e.g. "kN" (empty for dimensionless).
    pub unit: &'static str,
    /// Allowed values.
    pub kind: Kind,
    /// What `auto` means, or extra notes.
    pub note: &'static str,
    /// Reads the value.
    pub get: fn(&Scenario) -> Value,
    /// Writes an already checked value.
    pub set: fn(&mut Scenario, Value),
}

impl fmt::Debug for KeySpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("KeySpec").field("key", &self.key).finish()
    }
}

impl KeySpec {
    /// Looks a key up by name.
    pub fn find(key: &str) -> Result<&'static KeySpec, ScenarioError> {
        KEYS.iter()
            .find(|s| s.key == key)
            .ok_or_else(|| ScenarioError::UnknownKey {
                key: key.to_owned(),
                hint: closest_key(key).map(str::to_owned),
            })
    }

    /// The allowed range as text, e.g. `(0, 1000] kg` or `cast-iron|composite`.
    pub fn range_text(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        match self.kind {
            Kind::Real {
                min,
                max,
                open_min,
                open_max,
                auto,
                ..
            } => format!(
                "{}{}, {}{}{}{}",
                if open_min { "(" } else { "[" },
                fmt_num(min),
                fmt_num(max),
                if open_max { ")" } else { "]" },
                unit,
                if auto { " or auto" } else { "" }
            ),
            Kind::Count { min, max } => format!("{min}..={max}{unit} (whole number)"),
            Kind::Choice(names) => names.join("|"),
        }
    }

    fn range_error(&self, value: String) -> ScenarioError {
        ScenarioError::OutOfRange {
            key: self.key,
            label: self.label,
            value,
            range: self.range_text(),
        }
    }

    /// Parses text into a checked value.
    pub fn parse(&self, text: &str) -> Result<Value, ScenarioError> {
        let text = text.trim();
        let bad = || ScenarioError::Parse {
            key: self.key,
            label: self.label,
            value: text.to_owned(),
            range: self.range_text(),
        };
        let v = match self.kind {
            Kind::Real { auto, .. } => {
                if auto && text.eq_ignore_ascii_case("auto") {
                    Value::Auto
                } else {
                    let x: f64 = text.parse().map_err(|_| bad())?;
                    if !x.is_finite() {
                        return Err(bad());
                    }
                    Value::Real(x)
                }
            }
            Kind::Count { .. } => Value::Count(text.parse().map_err(|_| bad())?),
            Kind::Choice(names) => {
                Value::Choice(names.iter().copied().find(|n| *n == text).ok_or_else(bad)?)
            }
        };
        self.check(v)?;
        Ok(v)
    }

    /// Checks a typed value against the range.
    pub fn check(&self, v: Value) -> Result<(), ScenarioError> {
        match (self.kind, v) {
            (_, Value::Absent) => Ok(()),
            (Kind::Real { auto: true, .. }, Value::Auto) => Ok(()),
            (
                Kind::Real {
                    min,
                    max,
                    open_min,
                    open_max,
                    ..
                },
                Value::Real(x),
            ) => {
                let lo = if open_min { x > min } else { x >= min };
                let hi = if open_max { x < max } else { x <= max };
                if x.is_finite() && lo && hi {
                    Ok(())
                } else {
                    Err(self.range_error(fmt_num(x)))
                }
            }
            (Kind::Count { min, max }, Value::Count(n)) => {
                if (min..=max).contains(&n) {
                    Ok(())
                } else {
                    Err(self.range_error(n.to_string()))
                }
            }
            (Kind::Choice(names), Value::Choice(c)) if names.contains(&c) => Ok(()),
            (_, other) => Err(self.range_error(format!("{other:?}"))),
        }
    }

    /// The current value as text (`auto` for derived values).
    pub fn get_text(&self, s: &Scenario) -> String {
        match (self.get)(s) {
            Value::Real(x) => fmt_num(x),
            Value::Count(n) => n.to_string(),
            Value::Choice(c) => c.to_owned(),
            Value::Auto | Value::Absent => "auto".to_owned(),
        }
    }
}

/// Shortest text that reads back to the same f64.
pub fn fmt_num(x: f64) -> String {
    let s = format!("{x}");
    if s.len() > 12 {
        let e = format!("{x:e}");
        if e.len() < s.len() {
            return e;
        }
    }
    s
}

fn closest_key(key: &str) -> Option<&'static str> {
    // A small edit-distance hint for typos ("stifness_n_m" → "stiffness_n_m").
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let cur = row[j + 1];
                row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
                prev = cur;
            }
        }
        row[b.len()]
    }
    KEYS.iter()
        .map(|s| (distance(key, s.key), s.key))
        .filter(|(d, _)| *d <= 3)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

fn encode_component(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for b in s.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'~' => {
                out.push(b as char)
            }
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

fn decode_component(s: &str) -> Result<String, ScenarioError> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => {
                let hex = bytes
                    .get(i + 1..i + 3)
                    .and_then(|h| std::str::from_utf8(h).ok());
                let byte = hex.and_then(|h| u8::from_str_radix(h, 16).ok());
                match byte {
                    Some(b) => out.push(b),
                    None => return Err(ScenarioError::Malformed { item: s.to_owned() }),
                }
                i += 2;
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8(out).map_err(|_| ScenarioError::Malformed { item: s.to_owned() })
}

/// Names of an enum's variants as the CLI spells them.
pub trait Choice: Sized + Copy + 'static {
    /// All names, in declaration order.
    const NAMES: &'static [&'static str];
    /// All variants, in the order of `NAMES`.
    const ALL: &'static [Self];
    /// The variant's name.
    fn name(self) -> &'static str;
    /// The variant as a reader sees it ("relative velocity").
    fn label(self) -> &'static str;
    /// The variant with that name.
    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
    }
}

macro_rules! choice_enum {
    ($t:ty, [$($v:ident => $n:literal : $l:literal),+ $(,)?]) => {
        impl Choice for $t {
            const NAMES: &'static [&'static str] = &[$($n),+];
            const ALL: &'static [Self] = &[$(<$t>::$v),+];
            fn name(self) -> &'static str {
                match self { $(<$t>::$v => $n),+ }
            }
            fn label(self) -> &'static str {
                match self { $(<$t>::$v => $l),+ }
            }
        }
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

choice_enum!(Material, [CastIron => "cast-iron": "cast iron (Eq. 16)", Composite => "composite": "composite (Eq. 17)", Constant => "constant": "constant μ", Custom => "custom": "custom Karwatzki law"]);
choice_enum!(FrictionSpeed, [Wheel => "wheel": "wheel speed", Relative => "relative": "relative speed"]);
choice_enum!(SpectrumSignal, [BlockVelocity => "block-velocity": "block velocity", RelativeVelocity => "relative-velocity": "relative velocity", FrictionForce => "friction-force": "friction force"]);
choice_enum!(Boundary, [ClampedFree => "clamped-free": "clamped–free", PinnedPinned => "pinned-pinned": "pinned–pinned", ClampedPinned => "clamped-pinned": "clamped–pinned", ClampedClamped => "clamped-clamped": "clamped–clamped"]);
choice_enum!(BeamTheory, [Timoshenko => "timoshenko": "Timoshenko", EulerBernoulli => "euler-bernoulli": "Euler–Bernoulli"]);
choice_enum!(StoppingBasis, [Efficiency => "efficiency": "braking efficiency × g", BrakeForce => "brake-force": "from the brake force"]);

const fn real(min: f64, max: f64, open_min: bool, open_max: bool, log: bool) -> Kind {
    Kind::Real {
        min,
        max,
        open_min,
        open_max,
        log,
        auto: false,
    }
}
const fn real_auto(min: f64, max: f64, open_min: bool, open_max: bool, log: bool) -> Kind {
    Kind::Real {
        min,
        max,
        open_min,
        open_max,
        log,
        auto: true,
    }
}

macro_rules! key {
    (real $key:literal, $g:ident, $label:literal, $unit:literal, $kind:expr, $note:literal, $($f:tt)+) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: $unit, kind: $kind, note: $note,
            get: |s| Value::Real(s.$($f)+),
            set: |s, v| if let Value::Real(x) = v { s.$($f)+ = x },
        }
    };
    (opt $key:literal, $g:ident, $label:literal, $unit:literal, $kind:expr, $note:literal, $f:ident) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: $unit, kind: $kind, note: $note,
            get: |s| s.$f.map_or(Value::Auto, Value::Real),
            set: |s, v| s.$f = if let Value::Real(x) = v { Some(x) } else { None },
        }
    };
    (count $key:literal, $g:ident, $label:literal, $kind:expr, $note:literal, $f:ident) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: "", kind: $kind, note: $note,
            get: |s| Value::Count(s.$f),
            set: |s, v| if let Value::Count(n) = v { s.$f = n },
        }
    };
    (choice $key:literal, $g:ident, $label:literal, $t:ty, $note:literal, $f:ident) => {
        KeySpec {
            key: $key, group: Group::$g, label: $label, unit: "", kind: Kind::Choice(<$t>::NAMES), note: $note,
            get: |s| Value::Choice(s.$f.name()),
            set: |s, v| if let Value::Choice(c) = v { if let Some(x) = <$t>::from_name(c) { s.$f = x } },
        }
    };
}

/// Every scenario key, in chain order.
pub static KEYS: &[KeySpec] = &[
    key!(real "cylinder_diameter_mm", Rigging, "Cylinder diameter D_c", "mm", real(10.0, 1000.0, false, false, false), "Table 2: 203 mm", cylinder_diameter_mm),
    key!(real "cylinder_pressure_mpa", Rigging, "Cylinder pressure P", "MPa", real(0.0, 2.0, true, false, false), "Table 2: 0.38 N/mm²", cylinder_pressure_mpa),
    key!(real "leverage_ratio", Rigging, "Leverage ratio r_L", "", real(0.0, 50.0, true, false, false), "Table 2: 366:174 = 2.1034", leverage_ratio),
    key!(count "levers_per_axle", Rigging, "Levers per axle n_L", Kind::Count { min: 1, max: 16 }, "Table 2: 2", levers_per_axle),
    key!(count "axles", Rigging, "Braked axles", Kind::Count { min: 1, max: 32 }, "Table 3 implies 6 (Eq. 5 writes ×12)", axles),
    key!(count "blocks", Rigging, "Brake blocks N_b", Kind::Count { min: 1, max: 256 }, "Table 2: 24", blocks),
    key!(real "cylinder_efficiency", Rigging, "Cylinder efficiency η_c", "", real(0.0, 1.0, true, false, false), "Table 2: 0.9", cylinder_efficiency),
    key!(real "rigging_efficiency", Rigging, "Rigging efficiency η_r", "", real(0.0, 1.0, true, false, false), "Table 2: 0.9", rigging_efficiency),
    key!(real "mu_design", Rigging, "Design friction μ", "", real(0.0, 1.0, true, false, false), "Table 2: 0.3; used for the brake-force deceleration", mu_design),
    key!(real "vehicle_mass_kg", Braking, "Vehicle mass", "kg", real(100.0, 1e7, false, false, true), "Table 1: 86 500 kg", vehicle_mass_kg),
    key!(real "braking_efficiency", Braking, "Braking efficiency", "", real(0.0, 1.0, true, false, false), "Table 4: 40 %, the paper's deceleration = efficiency × g", braking_efficiency),
    key!(real "initial_speed_kmh", Braking, "Initial speed v₀", "km/h", real(0.0, 400.0, false, false, false), "Table 1: 40 km/h", initial_speed_kmh),
    key!(real "adhesion_limit", Braking, "Adhesion limit", "g", real(0.0, 1.0, true, false, false), "wheel–rail adhesion, roughly 0.1–0.3 g; flags a deceleration above it", adhesion_limit),
    key!(choice "stopping_basis", Braking, "Deceleration basis", StoppingBasis, "what sets the deceleration when deceleration_m_s2 = auto", stopping_basis),
    key!(opt "deceleration_m_s2", Braking, "Wheel deceleration a", "m/s²", real_auto(0.0, 20.0, true, false, false), "auto = the stopping stage's deceleration; presets: Eq. 13's 3.92", deceleration_m_s2),
    key!(opt "duration_s", Braking, "Simulated time T", "s", real_auto(0.0, 100.0, true, false, true), "auto = the braking time v₀/a; presets: 2.832 s", duration_s),
    key!(real "block_mass_kg", Block, "Block mass m", "kg", real(0.0, 1000.0, true, false, true), "Table 5: 1.3177 kg", block_mass_kg),
    key!(real "stiffness_n_m", Block, "Stiffness k", "N/m", real(0.0, 1e10, true, false, true), "Table 5: 6.6040e5 N/m", stiffness_n_m),
    KeySpec {
        key: "damping_ratio",
        group: Group::Block,
        label: "Damping ratio ζ",
        unit: "",
        kind: real(0.0, 10.0, false, false, false),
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
        kind: real(0.0, 1e8, false, false, false),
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
    key!(opt "normal_force_kn", Block, "Normal force N", "kN", real_auto(0.0, 1000.0, true, false, false), "auto = actual block force (10.48 kN); presets: Fig. 8's 9.5147 kN", normal_force_kn),
    key!(choice "material", Friction, "Shoe material", Material, "cast-iron = Eq. 16, composite = Eq. 17", material),
    key!(real "mu_constant", Friction, "Constant μ", "", real(0.0, 2.0, true, false, false), "used by material = constant", mu_constant),
    key!(real "mu_k1", Friction, "Karwatzki k1", "", real(0.0, 10.0, true, false, false), "material = custom: μ = k1 (T+k2)/(T+k3) (v+k4)/(v+k5)", mu_coefficients[0]),
    key!(real "mu_k2", Friction, "Karwatzki k2", "kN", real(0.0, 1000.0, false, false, false), "material = custom", mu_coefficients[1]),
    key!(real "mu_k3", Friction, "Karwatzki k3", "kN", real(0.0, 1000.0, true, false, false), "material = custom", mu_coefficients[2]),
    key!(real "mu_k4", Friction, "Karwatzki k4", "km/h", real(0.0, 1000.0, false, false, false), "material = custom", mu_coefficients[3]),
    key!(real "mu_k5", Friction, "Karwatzki k5", "km/h", real(0.0, 1000.0, true, false, false), "material = custom", mu_coefficients[4]),
    key!(choice "friction_speed", Friction, "Friction speed", FrictionSpeed, "wheel = the paper's §5.1; relative = μ(v_rel), Eq. 9", friction_speed),
    key!(real "rtol", Solver, "Relative tolerance", "", real(1e-13, 0.1, false, false, true), "DOPRI5 rtol", rtol),
    key!(real "atol", Solver, "Absolute tolerance", "", real(1e-16, 1.0, false, false, true), "DOPRI5 atol (m and m/s)", atol),
    key!(count "max_steps", Solver, "Step budget", Kind::Count { min: 100, max: 10_000_000 }, "accepted + rejected steps before the solver gives up", max_steps),
    key!(real "sample_rate_hz", Solver, "Sample rate f_s", "Hz", real(1.0, 1e6, false, false, true), "uniform resampling of the dense output", sample_rate_hz),
    key!(choice "spectrum_signal", Spectrum, "Spectrum signal", SpectrumSignal, "presets: relative-velocity, the signal behind the paper's 0.3531 Hz", spectrum_signal),
    key!(real "compensator_diameter_mm", Compensator, "Rod diameter d", "mm", real(1.0, 500.0, false, false, false), "§7: 30 mm", compensator_diameter_mm),
    key!(real "compensator_length_mm", Compensator, "Rod length L", "mm", real(10.0, 10000.0, false, false, false), "§7: 290 mm", compensator_length_mm),
    key!(real "youngs_modulus_gpa", Compensator, "Young's modulus E", "GPa", real(1.0, 1000.0, false, false, false), "Table 6: 200 GPa", youngs_modulus_gpa),
    key!(real "density_kg_m3", Compensator, "Density ρ", "kg/m³", real(100.0, 30000.0, false, false, false), "Table 6: 7850 kg/m³", density_kg_m3),
    key!(real "poisson_ratio", Compensator, "Poisson's ratio ν", "", real(0.0, 0.499, false, false, false), "Table 6: 0.29", poisson_ratio),
    key!(choice "boundary", Compensator, "Supports", Boundary, "the paper: one end fixed (clamped-free)", boundary),
    key!(choice "beam_theory", Compensator, "Beam theory", BeamTheory, "timoshenko: shear (Cowper κ) and rotary inertia", beam_theory),
    key!(count "elements", Compensator, "Elements", Kind::Count { min: 1, max: 5000 }, "beam elements along the rod", elements),
    key!(real "resonance_margin_percent", Resonance, "Resonance margin", "%", real(0.0, 100.0, true, false, false), "|f_exc − f_mode| / f_mode within this is resonant", resonance_margin_percent),
    key!(real "compensator_damping_ratio", Resonance, "Compensator damping ζ_c", "", real(0.0, 0.5, false, false, false), "not in the paper: 0.005 assumed (steel rod with clamped end and threads); sets the amplification", compensator_damping_ratio),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_round_trips_through_the_query() {
        let mut s = Scenario::paper_composite();
        s.set("stiffness_n_m", "1.5e6").unwrap();
        s.set("damping_ns_m", "55").unwrap();
        s.set("duration_s", "auto").unwrap();
        s.set("boundary", "pinned-pinned").unwrap();
        let back = Scenario::from_query(&s.to_query()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn presets_validate() {
        for p in PRESETS {
            (p.build)().validate().unwrap();
        }
    }

    #[test]
    fn out_of_range_names_key_unit_and_range() {
        let mut s = Scenario::default();
        let e = s.set("normal_force_kn", "0").unwrap_err().to_string();
        assert_eq!(
            e,
            "normal_force_kn = 0 is out of range: Normal force N must be in (0, 1000] kN or auto"
        );
        let e = s.set("block_mass_kg", "nan").unwrap_err().to_string();
        assert!(
            e.contains("block_mass_kg") && e.contains("kg") && e.contains("(0, 1000]"),
            "{e}"
        );
    }

    #[test]
    fn both_damping_keys_is_an_error() {
        let mut s = Scenario::default();
        let e = s
            .apply_pairs([("damping_ratio", "0.1"), ("damping_ns_m", "10")])
            .unwrap_err();
        assert!(matches!(e, ScenarioError::BothDamping));
    }

    #[test]
    fn unknown_key_suggests_the_closest() {
        let e = Scenario::default()
            .set("stifness_n_m", "1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean stiffness_n_m"), "{e}");
    }

    #[test]
    fn query_decoding_rejects_bad_escapes() {
        assert!(Scenario::from_query("rtol=%zz").is_err());
        assert!(Scenario::from_query("preset=nope").is_err());
        let s = Scenario::from_query("?preset=paper-composite&elements=12").unwrap();
        assert_eq!(s.material, Material::Composite);
        assert_eq!(s.elements, 12);
    }
}
