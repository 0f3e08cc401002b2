//! The law cores behind one interface: what a law reads from the plumbing each step
//! ([`LawInput`]) and the command it returns, a net vertical acceleration in m/s^2.

use serde::{Deserialize, Serialize};

use crate::adrc::Adrc;
use crate::closing::ClosingCurve;
use crate::controller::ControllerConfig;
use crate::fuzzy_controller::FuzzyController;
use crate::law::Law;
use crate::paper_fuzzy::PaperFuzzy;
use crate::pid::Pid;
use crate::rule_base::RuleBase;

/// What the plumbing gives a law for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LawInput {
    /// e = r - z, m.
    pub e: f64,
    /// The demand-shaped error e_s = f(e) / lambda, m (e itself on the plain plumbing).
    pub e_shaped: f64,
    /// The closing-speed demand f(e) = lambda e_s, m/s.
    pub demand: f64,
    /// de/dt from the measurement stage, m/s.
    pub de: f64,
    /// The measurement stage's estimate of the acceleration the commands do not explain
    /// (drag, trim and gain errors, payload), m/s^2, when it is an observer.
    pub disturbance: Option<f64>,
    /// dr/dt, filtered, m/s.
    pub reference_rate: f64,
    /// Measured altitude, m.
    pub altitude: f64,
    /// The command the wings are assumed to be giving now (the last clamped command through
    /// the actuator lag), m/s^2: the known input of the observers.
    pub applied: f64,
    /// s, the communication step.
    pub dt: f64,
    /// The command range the actuator can realise now, m/s^2.
    pub lo: f64,
    pub hi: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum LawCore {
    Pid(Pid),
    /// The fixed or the adaptive fuzzy law.
    Fuzzy(FuzzyController),
    Adrc(Adrc),
    Paper(PaperFuzzy),
}

impl LawCore {
    /// The law `config.law` with its initial state; `curve` is the plumbing's demand and
    /// `authority` the level-attitude command range (both place the fuzzy sets).
    pub fn new(config: &ControllerConfig, curve: &ClosingCurve, authority: (f64, f64)) -> Self {
        match config.law {
            Law::Pid => LawCore::Pid(Pid::new(config.pid.clone())),
            Law::AdaptiveFuzzy | Law::FixedFuzzy => {
                let rules = config.fuzzy.initial_rule_base(curve, authority);
                LawCore::Fuzzy(FuzzyController::new(
                    config.fuzzy.clone(),
                    config.law == Law::AdaptiveFuzzy,
                    rules,
                ))
            }
            Law::Adrc => LawCore::Adrc(Adrc::new(config.adrc.clone())),
            Law::PaperFuzzy => {
                LawCore::Paper(PaperFuzzy::new(config.paper.clone(), curve, authority))
            }
        }
    }

    pub fn update(&mut self, x: &LawInput) -> f64 {
        match self {
            LawCore::Pid(l) => l.update(x),
            LawCore::Fuzzy(l) => l.update(x),
            LawCore::Adrc(l) => l.update(x),
            LawCore::Paper(l) => l.update(x),
        }
    }

    pub fn reset(&mut self) {
        match self {
            LawCore::Pid(l) => l.reset(),
            LawCore::Fuzzy(l) => l.reset(),
            LawCore::Adrc(l) => l.reset(),
            LawCore::Paper(l) => l.reset(),
        }
    }

    /// The rule base as it is now, for the fuzzy laws.
    pub fn rule_base(&self) -> Option<&RuleBase> {
        match self {
            LawCore::Fuzzy(l) => Some(l.rule_base()),
            LawCore::Paper(l) => Some(l.rule_base()),
            LawCore::Pid(_) | LawCore::Adrc(_) => None,
        }
    }

    /// The rule base as built, for the fuzzy laws.
    pub fn initial_rule_base(&self) -> Option<&RuleBase> {
        match self {
            LawCore::Fuzzy(l) => Some(l.initial_rule_base()),
            LawCore::Paper(l) => Some(l.initial_rule_base()),
            LawCore::Pid(_) | LawCore::Adrc(_) => None,
        }
    }
}
