//! An arm of a study: what the UAVs plan on (SWS, the paper's system, or SWE, the assimilating
//! ensemble) and which planner steers them.
//!
//! Names: `paper`, `circulate`, `uncertainty` plan on SWS (the names studies have always had,
//! so their records still read); `ensemble:paper`, `ensemble:circulate`, `ensemble:uncertainty`
//! plan on SWE. `sws:paper` is accepted for `paper`, `swe:` for `ensemble:`.

use crate::mission::swe::SweConfig;
use crate::mission::PlannerKind;

/// What the UAVs of an arm plan on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PlanOn {
    Sws,
    Swe,
}

/// One arm of a study's grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Arm {
    pub plan_on: PlanOn,
    pub planner: PlannerKind,
}

impl Arm {
    /// The arm that plans on SWS with `planner`.
    pub const fn sws(planner: PlannerKind) -> Self {
        Self { plan_on: PlanOn::Sws, planner }
    }

    /// The arm that plans on SWE with `planner`.
    pub const fn swe(planner: PlannerKind) -> Self {
        Self { plan_on: PlanOn::Swe, planner }
    }

    /// `paper`, `ensemble:uncertainty`, … (see the module docs).
    pub fn name(self) -> &'static str {
        match (self.plan_on, self.planner) {
            (PlanOn::Sws, PlannerKind::Paper) => "paper",
            (PlanOn::Sws, PlannerKind::Circulate) => "circulate",
            (PlanOn::Sws, PlannerKind::Uncertainty) => "uncertainty",
            (PlanOn::Sws, PlannerKind::UncertaintyWaypoints) => "uncertainty-waypoints",
            (PlanOn::Swe, PlannerKind::Paper) => "ensemble:paper",
            (PlanOn::Swe, PlannerKind::Circulate) => "ensemble:circulate",
            (PlanOn::Swe, PlannerKind::Uncertainty) => "ensemble:uncertainty",
            (PlanOn::Swe, PlannerKind::UncertaintyWaypoints) => "ensemble:uncertainty-waypoints",
        }
    }

    /// Parse a name; `default` is what a bare planner name plans on.
    pub fn parse_with(s: &str, default: PlanOn) -> Option<Self> {
        let s = s.trim();
        let (on, planner) = match s.split_once(':') {
            Some((e, p)) => {
                let on = match e.trim().to_ascii_lowercase().as_str() {
                    "sws" => PlanOn::Sws,
                    "swe" | "ensemble" => PlanOn::Swe,
                    _ => return None,
                };
                (on, p)
            }
            None => (default, s),
        };
        PlannerKind::parse(planner.trim()).map(|planner| Self { plan_on: on, planner })
    }

    /// Parse a name as the records and the manifest spell it.
    pub fn parse(s: &str) -> Option<Self> {
        Self::parse_with(s, PlanOn::Sws)
    }

    /// Does a run of this arm carry the assimilating ensemble?
    pub fn has_ensemble(self) -> bool {
        self.plan_on == PlanOn::Swe || self.planner.needs_spread()
    }

    /// The ensemble of a run of this arm (`None` when it has none).
    pub fn ensemble(self) -> Option<SweConfig> {
        self.has_ensemble().then(|| SweConfig { plan_on_swe: self.plan_on == PlanOn::Swe, ..SweConfig::default() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for on in [PlanOn::Sws, PlanOn::Swe] {
            for p in [
                PlannerKind::Paper,
                PlannerKind::Circulate,
                PlannerKind::Uncertainty,
                PlannerKind::UncertaintyWaypoints,
            ] {
                let a = Arm { plan_on: on, planner: p };
                assert_eq!(Arm::parse(a.name()), Some(a));
            }
        }
        assert_eq!(Arm::parse("sws:paper"), Some(Arm::sws(PlannerKind::Paper)));
        assert_eq!(Arm::parse("swe:circulate"), Some(Arm::swe(PlannerKind::Circulate)));
        assert_eq!(Arm::parse_with("uncertainty", PlanOn::Swe), Some(Arm::swe(PlannerKind::Uncertainty)));
        assert_eq!(Arm::parse("gpu:paper"), None);
        assert!(Arm::sws(PlannerKind::Uncertainty).has_ensemble() && !Arm::sws(PlannerKind::Paper).has_ensemble());
        assert!(!Arm::sws(PlannerKind::Uncertainty).ensemble().unwrap().plan_on_swe);
    }
}
