//! The key table: every scenario key's name, unit, range, default, slider, group, label
//! and help, with the parsing and checking they drive. Nothing outside this module
//! names a scenario key.

use serde::Serialize;
use std::fmt;

use super::{
    BeamTheory, Boundary, CompensatorModel, ContactMode, Damping, FrictionSpeed, Integrator,
    Material, ModelKind, Mount, MuTable, Scenario, Segments, SpectrumSignal, StoppingBasis,
    WheelMode,
};
use crate::error::ScenarioError;

mod table;
pub use physics::choice::Choice;
use table::lin;
pub use table::KEYS;

/// A key's value in typed form.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A real number.
    Real(f64),
    /// A whole number.
    Count(u32),
    /// One of the key's choices.
    Choice(&'static str),
    /// Free text in the key's syntax (checked by its [`Kind::Text`] parser).
    Text(String),
    /// `auto`: derived from other stages.
    Auto,
    /// Not given this way (the other damping key is in use).
    Absent,
}

/// What values a key takes.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// Real number in a range; `open_min`/`open_max` exclude the bound; `auto` allows the
    /// text `auto`.
    Real {
        min: f64,
        max: f64,
        open_min: bool,
        open_max: bool,
        auto: bool,
    },
    /// Whole number in `min..=max`.
    Count { min: u32, max: u32 },
    /// One of the names.
    Choice(&'static [&'static str]),
    /// Text in a syntax of its own: `check` returns the canonical text or why it is
    /// refused; `syntax` describes the form (for the range column and messages).
    Text {
        check: fn(&str) -> Result<String, String>,
        syntax: &'static str,
    },
}

/// The query parameter that names a preset (`preset=paper-composite`).
pub const PRESET_PARAM: &str = "preset";

/// The span of the constant friction coefficient's slider (the mode-coupling locus).
pub fn friction_coefficient_slider() -> Slider {
    KEYS.iter()
        .find(|k| k.key == "mu_constant")
        .map_or(lin(0.0, 1.0), |k| k.slider)
}

/// The largest constant μ a scenario accepts [-] (`mu_constant`'s range): the mode-
/// coupling onset is searched up to here, beyond the slider's span.
pub fn friction_coefficient_max() -> f64 {
    KEYS.iter()
        .find(|k| k.key == "mu_constant")
        .and_then(|k| match k.kind {
            Kind::Real { max, .. } => Some(max),
            _ => None,
        })
        .unwrap_or(2.0)
}

/// The default axes of the stability map of the paper's block (x, y).
pub const MAP_AXES: [&str; 2] = ["damping_ratio", "normal_force_kn"];

/// The default axes of the mode-coupling model's stability map (x, y): the friction
/// coefficient against the normal damping, whose unequal share with c_x moves the onset
/// (the damping paradox).
pub const MODE_COUPLING_MAP_AXES: [&str; 2] = ["mu_constant", "mc_damping_y_ns_m"];

/// The mode-coupling map's default axes where μ comes from a law (`material` other than
/// `constant`, so `mu_constant` does nothing): the two dampers, whose ratio moves the
/// onset below or above the law's μ (the damping paradox).
pub const MODE_COUPLING_LAW_MAP_AXES: [&str; 2] = ["mc_damping_x_ns_m", "mc_damping_y_ns_m"];

/// The two keys that give the block's damping (one or the other, not both).
pub(super) const DAMPING_KEYS: [&str; 2] = ["damping_ratio", "damping_ns_m"];

/// A value a key shows when it is `auto` (from the results) or given the other way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Derived {
    /// ζ from c.
    DampingRatio,
    /// c from ζ.
    DampingCoefficient,
    /// The deceleration the stopping stage settled on.
    Deceleration,
    /// The simulated time (the braking time).
    Duration,
    /// The normal force (the actual block force).
    NormalForce,
    /// The spectrogram's window (10 periods of f_n).
    SpectrogramWindow,
}

/// A value from the results shown beside a key as a hint (not its value).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hint {
    /// The force in the rod line that the brake chain implies.
    RodLineForce,
}

/// How a slider maps its position to a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    /// Equal steps of value.
    Linear,
    /// Equal steps of ln(value) (wide spans: stiffness, tolerances).
    Log,
}

/// A key's slider on the page: `lo..=hi` on `scale` (inside the key's valid range).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slider {
    /// Value at the left end.
    pub lo: f64,
    /// Value at the right end.
    pub hi: f64,
    /// Linear or logarithmic.
    pub scale: Scale,
}

/// Positions of a slider (0 … STEPS).
pub const SLIDER_STEPS: f64 = 1000.0;

impl Slider {
    /// The slider position (0 … [`SLIDER_STEPS`]) of value `v`, clamped to the span.
    pub fn position(&self, v: f64) -> f64 {
        let p = match self.scale {
            Scale::Log => (v.max(self.lo).ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln()),
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
        };
        (p.clamp(0.0, 1.0) * SLIDER_STEPS).round()
    }

    /// The value at slider position `pos`, rounded to three significant digits (whole
    /// numbers when `count`) so that slider values read well and keep the URL short.
    pub fn value(&self, pos: f64, count: bool) -> f64 {
        let p = (pos / SLIDER_STEPS).clamp(0.0, 1.0);
        let v = match self.scale {
            Scale::Log => (self.lo.ln() + p * (self.hi.ln() - self.lo.ln())).exp(),
            Scale::Linear => self.lo + p * (self.hi - self.lo),
        };
        if count {
            return v.round();
        }
        let mag = 10f64.powf(v.abs().log10().floor() - 2.0);
        if v == 0.0 || !mag.is_finite() {
            v
        } else {
            (v / mag).round() * mag
        }
    }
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
    /// The mode-coupling model.
    ModeCoupling,
}

impl Group {
    /// Every group, in chain order.
    pub const ALL: [Group; 9] = [
        Group::Rigging,
        Group::Braking,
        Group::Friction,
        Group::Block,
        Group::Solver,
        Group::Spectrum,
        Group::Compensator,
        Group::Resonance,
        Group::ModeCoupling,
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
            Group::ModeCoupling => "Mode coupling",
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
    /// The page's slider: a practical span inside the valid range, and its scale.
    pub slider: Slider,
    /// Help: where the default comes from, what `auto` means, what to watch.
    pub note: &'static str,
    /// What the key shows when it is `auto` or absent.
    pub derived: Option<Derived>,
    /// A value from the results shown beside the key.
    pub hint: Option<Hint>,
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

/// How the page shows a key for a scenario: its label and unit, the factor from the
/// key's unit to the shown one, the slider and the range in the shown unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Shown {
    /// The label on screen.
    pub label: &'static str,
    /// The unit on screen.
    pub unit: &'static str,
    /// Shown value = key value × `factor`.
    pub factor: f64,
    /// The slider, in the shown unit.
    pub slider: Slider,
    /// The allowed range, in the shown unit.
    pub range: String,
}

impl KeySpec {
    /// How the page shows the key for scenario `s`. On a belt (`wheel_motion =
    /// constant`) `initial_speed_kmh` is the belt's speed: shown in m/s on a log slider
    /// of 0.01–10 m/s, whose steps are 0.7 % of the value (the belt's 0.1 m/s can be
    /// dragged to). The key, the link and the CLI keep km/h.
    pub fn shown_as(&self, s: &Scenario) -> Shown {
        if self.key == "initial_speed_kmh" && s.wheel_motion == super::WheelMode::Constant {
            let f = 1.0 / 3.6;
            Shown {
                label: "Belt speed v_b",
                unit: "m/s",
                factor: f,
                slider: Slider {
                    lo: 0.01,
                    hi: 10.0,
                    scale: Scale::Log,
                },
                range: format!("[0, {}] m/s", fmt_num((400.0 * f * 10.0).round() / 10.0)),
            }
        } else {
            Shown {
                label: self.label,
                unit: self.unit,
                factor: 1.0,
                slider: self.slider,
                range: self.range_text(),
            }
        }
    }

    /// Whether scenario `s` uses the key: a law's coefficients only with that law, the
    /// solid's mesh only with the solid, the static ratio only with stick and slip, the
    /// mode-coupling keys only with that model. The page folds away the keys that do
    /// not apply; they keep their values and still travel in the link.
    pub fn applies(&self, s: &Scenario) -> bool {
        use super::{CompensatorModel, ContactMode, Material, ModelKind};
        let k = self.key;
        if k == "mu_constant" {
            s.material == Material::Constant
        } else if k.starts_with("mu_k") {
            s.material == Material::Custom
        } else if k == "stribeck_viscous_s_m" {
            s.material == Material::Stribeck
        } else if k.starts_with("stribeck_") {
            s.material == Material::Stribeck || s.material == Material::LuGre
        } else if k.starts_with("lugre_") {
            s.material == Material::LuGre
        } else if k == "friction_speed" {
            // LuGre reads the relative speed by its definition.
            s.material != Material::LuGre
        } else if k == "mu_table" {
            s.material == Material::Table
        } else if k == "solid_mesh_mm" {
            s.compensator_model == CompensatorModel::Solid
        } else if k == "mu_static_ratio" {
            s.contact == ContactMode::StickSlip && s.material != Material::LuGre
        } else if k.starts_with("mc_") {
            s.model == ModelKind::ModeCoupling
        } else {
            true
        }
    }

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
            Kind::Text { syntax, .. } => syntax.to_owned(),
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
            Kind::Text { check, .. } => {
                Value::Text(check(text).map_err(|reason| ScenarioError::InvalidText {
                    key: self.key,
                    label: self.label,
                    value: text.to_owned(),
                    reason,
                })?)
            }
        };
        self.check(&v)?;
        Ok(v)
    }

    /// Checks a typed value against the range.
    pub fn check(&self, v: &Value) -> Result<(), ScenarioError> {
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
                &Value::Real(x),
            ) => {
                let lo = if open_min { x > min } else { x >= min };
                let hi = if open_max { x < max } else { x <= max };
                if x.is_finite() && lo && hi {
                    Ok(())
                } else {
                    Err(self.range_error(fmt_num(x)))
                }
            }
            (Kind::Count { min, max }, &Value::Count(n)) => {
                if (min..=max).contains(&n) {
                    Ok(())
                } else {
                    Err(self.range_error(n.to_string()))
                }
            }
            (Kind::Choice(names), Value::Choice(c)) if names.contains(c) => Ok(()),
            (Kind::Text { check, .. }, Value::Text(t)) => {
                check(t)
                    .map(|_| ())
                    .map_err(|reason| ScenarioError::InvalidText {
                        key: self.key,
                        label: self.label,
                        value: t.clone(),
                        reason,
                    })
            }
            (_, other) => Err(self.range_error(format!("{other:?}"))),
        }
    }

    /// Sets this key in `s` back to its value in `preset`; a key the preset gives the
    /// other way (the damping) switches `s` back to the preset's way.
    pub fn reset(&self, s: &mut Scenario, preset: &Scenario) {
        match (self.get)(preset) {
            Value::Absent => s.damping = preset.damping,
            v => (self.set)(s, v),
        }
    }

    /// The current value as text (`auto` for derived values).
    pub fn get_text(&self, s: &Scenario) -> String {
        match (self.get)(s) {
            Value::Real(x) => fmt_num(x),
            Value::Count(n) => n.to_string(),
            Value::Choice(c) => c.to_owned(),
            Value::Text(t) => t,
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
