//! The current value of every variable, owned by the layer and indexed by value reference, so
//! models read inputs and write outputs without their own get/set code.

use crate::description::Description;
use crate::handle::{Ref, Type, Vr};
use crate::variables::{Start, ValueRef, VarType};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    reals: Vec<f64>,
    integers: Vec<i32>,
    booleans: Vec<bool>,
    strings: Vec<String>,
}

impl Values {
    /// Every variable at its start value (zero, false or empty where it has none).
    pub fn from_starts(d: &Description) -> Self {
        let mut v = Values {
            reals: vec![0.0; d.table_len(VarType::Real)],
            integers: vec![0; d.table_len(VarType::Integer)],
            booleans: vec![false; d.table_len(VarType::Boolean)],
            strings: vec![String::new(); d.table_len(VarType::String)],
        };
        for var in &d.info.variables {
            let i = var.vr as usize;
            match &var.start {
                Some(Start::Real(x)) => v.reals[i] = *x,
                Some(Start::Integer(x)) => v.integers[i] = *x,
                Some(Start::Boolean(x)) => v.booleans[i] = *x,
                Some(Start::String(x)) => v.strings[i].clone_from(x),
                None => {}
            }
        }
        v
    }

    /// Do the table sizes fit this description (a deserialized state from elsewhere may not)?
    pub fn fits(&self, d: &Description) -> bool {
        self.reals.len() == d.table_len(VarType::Real)
            && self.integers.len() == d.table_len(VarType::Integer)
            && self.booleans.len() == d.table_len(VarType::Boolean)
            && self.strings.len() == d.table_len(VarType::String)
    }

    /// The first Real that is NaN or infinite, with its value reference.
    pub fn non_finite_real(&self) -> Option<(ValueRef, f64)> {
        let (i, x) = self
            .reals
            .iter()
            .enumerate()
            .find(|(_, x)| !x.is_finite())?;
        Some((i as ValueRef, *x))
    }

    /// The value of a variable, from the table of its type.
    #[inline]
    pub fn get<T: Type>(&self, h: Vr<T>) -> Ref<'_, T> {
        T::get(self, h.vr())
    }

    #[inline]
    pub fn set<T: Type>(&mut self, h: Vr<T>, x: Ref<'_, T>) {
        T::set(self, h.vr(), x)
    }

    // The raw accesses are the ABI's, whose value references the instance has checked.
    #[inline]
    pub(crate) fn real(&self, vr: ValueRef) -> f64 {
        self.reals[vr as usize]
    }
    #[inline]
    pub(crate) fn set_real(&mut self, vr: ValueRef, x: f64) {
        self.reals[vr as usize] = x;
    }
    #[inline]
    pub(crate) fn integer(&self, vr: ValueRef) -> i32 {
        self.integers[vr as usize]
    }
    #[inline]
    pub(crate) fn set_integer(&mut self, vr: ValueRef, x: i32) {
        self.integers[vr as usize] = x;
    }
    #[inline]
    pub(crate) fn boolean(&self, vr: ValueRef) -> bool {
        self.booleans[vr as usize]
    }
    #[inline]
    pub(crate) fn set_boolean(&mut self, vr: ValueRef, x: bool) {
        self.booleans[vr as usize] = x;
    }
    #[inline]
    pub(crate) fn string(&self, vr: ValueRef) -> &str {
        &self.strings[vr as usize]
    }
    pub(crate) fn set_string(&mut self, vr: ValueRef, x: &str) {
        x.clone_into(&mut self.strings[vr as usize]);
    }
}
