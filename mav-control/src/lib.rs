//! Altitude controllers for the four-wing flapping MAV, in plain Rust for an FMI 2.0
//! co-simulation FMU (0.01 s step) and a C library.
//!
//! * [`AltitudeController`]: a [`Law`] (adaptive fuzzy, the default; PID; fixed fuzzy; ADRC;
//!   the paper's fuzzy law as written) on a [`Plumbing`] (`plain`: e and a filtered de/dt in,
//!   a collective linear in degrees out; `shared`: climb-rate observer, braking-curve demand,
//!   lift-law inversion and a learned offset, see [`stages`]), with hover-trim feedforward,
//!   tilt compensation, attitude hold and [`Mixer`]. Inputs altitude_ref, altitude, roll,
//!   pitch, w_bx, w_by, w_bz; outputs amp_1..amp_4 (deg, within [-90, 90]), error,
//!   error_rate.
//! * Every law commands a net vertical acceleration (m/s^2) from the same inputs, so each
//!   stage of the plumbing works for each of them ([`laws`]).
//! * The project's fuzzy law ([`fuzzy_controller`]): 5 Gaussian sets per input placed by FCM
//!   ([`partition`]), 25 product rules, weighted-average output (the paper's eq. 7), online
//!   adaptation of centres, widths and consequents on the sliding error ([`adaptation`]).
//!   The paper's law as the paper states it: [`paper_fuzzy`].
//! * Every numeric setting is declared once in a knob table ([`knob`]); [`tuning`] searches
//!   the tuned ones, the same way for every law, and [`tuned`] holds the shipped results.
//!
//! Every controller is `Clone + Debug + Serialize + Deserialize`; its serialized form holds
//! its whole state, so a round trip reproduces the next outputs bit for bit (serde_json needs
//! its `float_roundtrip` feature for that, which the workspace enables).

pub mod adaptation;
pub mod adrc;
pub mod attitude;
pub mod closing;
pub mod controller;
pub mod error;
pub mod filter;
pub mod fuzzy_controller;
pub mod knob;
pub mod law;
pub mod laws;
pub mod lift;
pub mod mixer;
mod named;
pub mod observer;
pub mod paper_fuzzy;
pub mod partition;
pub mod pid;
pub mod reference;
pub mod rule_base;
pub mod signals;
pub mod sim;
pub mod stages;
pub mod tuned;
pub mod tuning;

pub use adrc::{Adrc, AdrcConfig};
pub use attitude::{AttitudeCommand, AttitudeConfig, AttitudeHold};
pub use closing::ClosingCurve;
pub use controller::{AltitudeController, ControllerConfig, DEFAULT_HOVER_AMPLITUDE_DEG};
pub use error::ConfigError;
pub use filter::DerivativeFilter;
pub use fuzzy_controller::{FuzzyConfig, FuzzyController};
pub use knob::{Knob, Search};
pub use law::{Law, Plumbing};
pub use laws::{LawCore, LawInput};
pub use lift::LiftLaw;
pub use mixer::Mixer;
pub use observer::VerticalObserver;
pub use paper_fuzzy::{PaperFuzzy, PaperFuzzyConfig};
pub use pid::{Pid, PidConfig};
pub use reference::{Reference, ReferenceChoice, PAPER_REFERENCE_NAMES};
pub use rule_base::{Inference, RuleBase, RULES, SETS};
pub use signals::{Command, Measurement};
pub use sim::{run, ControlledPlant, RunStats, SensorNoise, VerticalSurrogate};
pub use stages::{StageConfig, Stages};
pub use tuning::{tune, TrainingCase, TuneResult};

/// The examples of README.md, run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
