//! The URL query: scenario keys and page parameters in one `key=value&…` string.

use super::keys::{KEYS, PRESET_PARAM};
use super::{Scenario, Value};
use crate::error::ScenarioError;

/// Parameters of the page that are not scenario keys (`view=`, `tour=`, plot options).
/// A link may carry them beside the scenario; the scenario parser leaves them alone,
/// and the page reads them.
pub const PAGE_PARAMS: &[&str] = &[
    "view",
    "tour",
    "log_amplitude",
    "map_x",
    "map_y",
    "map_metric",
    "zoom_s",
];

/// The page parameters of a query, as text, in the order given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PageParams {
    /// `(name, value)` for each page parameter present.
    pub items: Vec<(String, String)>,
}

impl PageParams {
    /// The value of page parameter `name`, if given.
    pub fn get(&self, name: &str) -> Option<&str> {
        self.items
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// Splits a query (a leading `?` is allowed) into decoded `(key, value)` pairs: the
/// scenario's (with `preset`) and the page's.
pub fn split(query: &str) -> Result<(Vec<(String, String)>, PageParams), ScenarioError> {
    let query = query.strip_prefix('?').unwrap_or(query);
    let mut scenario = Vec::new();
    let mut page = PageParams::default();
    for part in query.split('&').filter(|p| !p.is_empty()) {
        let (k, v) = part.split_once('=').unwrap_or((part, ""));
        let (k, v) = (decode_component(k)?, decode_component(v)?);
        if PAGE_PARAMS.contains(&k.as_str()) {
            page.items.push((k, v));
        } else {
            scenario.push((k, v));
        }
    }
    Ok((scenario, page))
}

impl Scenario {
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
    /// Page parameters ([`PAGE_PARAMS`]) are skipped: they are not scenario keys.
    pub fn from_query(query: &str) -> Result<Self, ScenarioError> {
        let (items, _) = split(query)?;
        let mut scenario = Scenario::default();
        let mut rest = Vec::with_capacity(items.len());
        for (k, v) in &items {
            if k == PRESET_PARAM {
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
