//! Altitude controllers for the four-wing flapping MAV, in plain Rust for an FMI 2.0
//! co-simulation FMU (0.01 s step) and a C library.
//!
//! * [`AltitudeController`]: algorithm 0 adaptive fuzzy (default), 1 PID, 2 fixed fuzzy;
//!   hover-trim feedforward, tilt compensation, attitude hold and [`Mixer`]. Inputs
//!   altitude_ref, altitude, roll, pitch, w_bx, w_by, w_bz; outputs amp_1..amp_4 (deg,
//!   within [-90, 90]), error, error_rate.
//! * The fuzzy law follows the paper: inputs e (as the closing-speed demand of [`closing`])
//!   and de/dt from a climb-rate observer ([`observer`]), scaled; 5 Gaussian sets per input
//!   placed by FCM ([`partition`]); 25 product rules; weighted-average output (eq. 7), a
//!   vertical acceleration turned into a collective by the lift law ([`lift`]); online
//!   adaptation of centres, widths, consequents and one shared output offset
//!   ([`adaptation`]).
//! * [`tuning::tune_best_of`] and [`tuning::refine`]: the two-stage seeded search that
//!   produced the default gains.
//!
//! Every controller is `Clone + Debug + Serialize + Deserialize`; its serialized form holds
//! its whole state, so a round trip reproduces the next outputs bit for bit (serde_json needs
//! its `float_roundtrip` feature for that, which the workspace enables).

pub mod adaptation;
pub mod attitude;
pub mod closing;
pub mod controller;
pub mod filter;
pub mod fuzzy_controller;
pub mod lift;
pub mod mixer;
pub mod observer;
pub mod partition;
pub mod pid;
pub mod reference;
pub mod rule_base;
pub mod signals;
pub mod sim;
pub mod tuning;

pub use attitude::{AttitudeCommand, AttitudeConfig, AttitudeHold};
pub use closing::ClosingCurve;
pub use controller::{
    Algorithm, AltitudeController, ControllerConfig, DEFAULT_HOVER_AMPLITUDE_DEG,
};
pub use filter::DerivativeFilter;
pub use fuzzy_controller::{FuzzyConfig, FuzzyController};
pub use lift::LiftLaw;
pub use mixer::Mixer;
pub use observer::VerticalObserver;
pub use pid::{Pid, PidConfig};
pub use reference::{Reference, PAPER_REFERENCE_NAMES};
pub use rule_base::{Inference, RuleBase, RULES, SETS};
pub use signals::{Command, Measurement};
pub use sim::{run, ControlledPlant, RunStats, SensorNoise, VerticalSurrogate};
pub use tuning::{tune, TrainingCase, TuneResult, TunedParam};
