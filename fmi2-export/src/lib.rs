//! One FMI 2.0 Co-Simulation layer for every FMU of the project.
//!
//! A model implements [`Model`]: a variable table ([`ModelInfo`]), `instantiate`,
//! `initialize` and `do_step`; its whole state is the value itself (`Clone` + serde), and the
//! layer owns every variable's value ([`Values`]), which the model reads and writes through
//! typed handles ([`Vr`]), a [`group!`] struct of them at a time. [`export_fmi2!`] then
//! exports the complete C ABI under the standard names, with the state machine, argument
//! checks, logging, FMU state save/restore/serialization and a panic barrier on every entry
//! point, in the shape of the Modelica Association's Reference FMUs (one shared
//! `fmi2Functions.c`, tiny model files).
//! [`Description`] turns the table into modelDescription.xml, a C header of value references
//! and a Markdown page of the interface.

pub mod abi;
mod description;
mod doc;
mod handle;
mod header;
mod instance;
mod logger;
mod model;
pub mod state_blob;
pub mod trivial;
mod units;
pub mod uri;
mod values;
mod variables;
mod xml;

pub use description::{Description, ModelInfo, LOG_CATEGORIES, MAX_VALUE_REFERENCE};
pub use handle::{declare, Boolean, Declared, Field, Group, Integer, Real, Ref, Str, Type, Vr};
pub use instance::{FsmState, Instance, Snapshot};
pub use logger::{Logger, Sink};
pub use model::{Context, Model, StepError};
pub use units::{lookup as unit, UnitDef};
pub use values::Values;
pub use variables::{
    Causality, Dependencies, Enumeration, Initial, Item, Start, ValueRef, VarType, Variability,
    Variable,
};

/// fmi2Status.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// The examples of README.md, run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
