//! The page's state as a URL carries it, apart from the page itself: the scenario, the
//! preset it started from, and why a link's parameters were not used. Pure, so that the
//! native tests and the fuzzer drive the same code the page runs at load.

use crate::scenario::{Scenario, PRESETS};

/// What the page shows at load.
#[derive(Clone, Debug, PartialEq)]
pub struct PageState {
    /// The scenario to compute.
    pub scenario: Scenario,
    /// The preset named by the link (`preset=`), or the default preset.
    pub preset: &'static str,
    /// Why the link's parameters were not used, if they were not.
    pub notice: Option<String>,
}

impl PageState {
    /// The state of a URL query (`?key=value&…`; a leading `?` is allowed). A query
    /// that does not parse gives the default scenario and a notice that names the key.
    pub fn from_query(query: &str) -> Self {
        let q = query.trim_start_matches('?');
        let default = || PageState {
            scenario: Scenario::default(),
            preset: PRESETS[0].name,
            notice: None,
        };
        if q.is_empty() {
            return default();
        }
        let preset = q
            .split('&')
            .filter_map(|p| p.strip_prefix("preset="))
            .find_map(|name| PRESETS.iter().find(|p| p.name == name))
            .map_or(PRESETS[0].name, |p| p.name);
        match Scenario::from_query(q) {
            Ok(scenario) => PageState {
                scenario,
                preset,
                notice: None,
            },
            Err(e) => PageState {
                notice: Some(format!("The link's parameters were not used: {e}")),
                ..default()
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_gives_its_scenario_or_the_default_with_a_notice() {
        let p = PageState::from_query("?preset=paper-composite&elements=12");
        assert_eq!(p.preset, "paper-composite");
        assert_eq!(p.scenario.elements, 12);
        assert!(p.notice.is_none());
        let bad = PageState::from_query("stiffness_n_m=abc");
        assert_eq!(bad.scenario, Scenario::default());
        assert!(bad.notice.unwrap().contains("stiffness_n_m"));
        assert_eq!(PageState::from_query("").scenario, Scenario::default());
    }
}
