//! Typed value references: a model reads and writes its variables through handles that carry
//! the variable's type, so that reading an Integer as a Real does not compile. The raw `u32`
//! value references stay in the ABI, where the master sends them and the layer checks them.

use crate::values::Values;
use crate::variables::{Start, ValueRef, VarType, Variable};
use std::marker::PhantomData;

/// The value reference of a variable of type `T` (`f64`, `i32`, `bool` or `String`).
///
/// [`Values::get`] and [`Values::set`] take the handle, so the table they use is the one of
/// the variable's type; another type does not compile:
///
/// ```compile_fail
/// use fmi2_export::{Integer, Values};
/// fn speed(io: &Values, model: Integer) -> f64 {
///     io.get(model) // an Integer reads as i32, not f64
/// }
/// ```
///
/// ```compile_fail
/// use fmi2_export::{Real, Values};
/// fn switch_on(io: &mut Values, gain: Real) {
///     io.set(gain, true) // a Real is set from f64
/// }
/// ```
pub struct Vr<T> {
    vr: ValueRef,
    // fn() -> T: the handle neither owns a T nor inherits its auto traits.
    of: PhantomData<fn() -> T>,
}

pub type Real = Vr<f64>;
pub type Integer = Vr<i32>;
pub type Boolean = Vr<bool>;
pub type Str = Vr<String>;

impl<T> Vr<T> {
    pub const fn new(vr: ValueRef) -> Self {
        Vr {
            vr,
            of: PhantomData,
        }
    }

    /// The raw value reference, as a master uses it.
    pub const fn vr(self) -> ValueRef {
        self.vr
    }
}

// By hand: derived impls would require T: Clone, and String is not Copy.
impl<T> Clone for Vr<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Vr<T> {}

impl<T> std::fmt::Debug for Vr<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Vr({})", self.vr)
    }
}

mod sealed {
    use crate::values::Values;
    use crate::variables::ValueRef;

    /// The raw accesses by value reference, out of reach outside the layer: a model goes
    /// through [`super::Vr`].
    pub trait Sealed {
        type Ref<'a>;
        fn get(io: &Values, vr: ValueRef) -> Self::Ref<'_>;
        fn set(io: &mut Values, vr: ValueRef, x: Self::Ref<'_>);
    }

    macro_rules! sealed {
        ($t:ty, $r:ty, $get:ident, $set:ident) => {
            impl Sealed for $t {
                type Ref<'a> = $r;
                fn get(io: &Values, vr: ValueRef) -> Self::Ref<'_> {
                    io.$get(vr)
                }
                fn set(io: &mut Values, vr: ValueRef, x: Self::Ref<'_>) {
                    io.$set(vr, x)
                }
            }
        };
    }

    sealed!(f64, f64, real, set_real);
    sealed!(i32, i32, integer, set_integer);
    sealed!(bool, bool, boolean, set_boolean);
    sealed!(String, &'a str, string, set_string);
}

/// The four FMI 2.0 types, each with its table in [`Values`]. A get gives and a set takes the
/// value, or `&str` for a String.
pub trait Type: sealed::Sealed + Sized + 'static {
    const VAR_TYPE: VarType;
    fn start(self) -> Start;
}

impl Type for f64 {
    const VAR_TYPE: VarType = VarType::Real;
    fn start(self) -> Start {
        Start::Real(self)
    }
}

impl Type for i32 {
    const VAR_TYPE: VarType = VarType::Integer;
    fn start(self) -> Start {
        Start::Integer(self)
    }
}

impl Type for bool {
    const VAR_TYPE: VarType = VarType::Boolean;
    fn start(self) -> Start {
        Start::Boolean(self)
    }
}

impl Type for String {
    const VAR_TYPE: VarType = VarType::String;
    fn start(self) -> Start {
        Start::String(self)
    }
}

/// What a get of a `T` gives and a set takes.
pub type Ref<'a, T> = <T as sealed::Sealed>::Ref<'a>;

/// A field of a [`group!`](crate::group) struct: a value of one variable, or an array of them.
pub trait Field: Sized {
    /// The value references as the group declares them: one, or an array.
    type Vrs: Copy;
    /// The typed handle(s) the declaration and the accesses use.
    type Handle: Copy;
    fn handle(vrs: Self::Vrs) -> Self::Handle;
    fn read(io: &Values, h: Self::Handle) -> Self;
    fn write(&self, io: &mut Values, h: Self::Handle);
    /// No Real is infinite or NaN (FMI 2.0 has no such values).
    fn is_finite(&self) -> bool;
}

macro_rules! scalar_field {
    ($($t:ty = $finite:expr),*) => {$(
        impl Field for $t {
            type Vrs = ValueRef;
            type Handle = Vr<$t>;
            fn handle(vr: ValueRef) -> Vr<$t> {
                Vr::new(vr)
            }
            fn read(io: &Values, h: Vr<$t>) -> Self {
                io.get(h)
            }
            fn write(&self, io: &mut Values, h: Vr<$t>) {
                io.set(h, *self)
            }
            fn is_finite(&self) -> bool {
                $finite(*self)
            }
        }
    )*};
}

scalar_field!(f64 = f64::is_finite, i32 = |_| true, bool = |_| true);

impl Field for String {
    type Vrs = ValueRef;
    type Handle = Str;
    fn handle(vr: ValueRef) -> Str {
        Vr::new(vr)
    }
    fn read(io: &Values, h: Str) -> Self {
        io.get(h).to_owned()
    }
    fn write(&self, io: &mut Values, h: Str) {
        io.set(h, self)
    }
    fn is_finite(&self) -> bool {
        true
    }
}

impl<T: Field, const N: usize> Field for [T; N] {
    type Vrs = [T::Vrs; N];
    type Handle = [T::Handle; N];
    fn handle(vrs: Self::Vrs) -> Self::Handle {
        vrs.map(T::handle)
    }
    fn read(io: &Values, h: Self::Handle) -> Self {
        h.map(|h| T::read(io, h))
    }
    fn write(&self, io: &mut Values, h: Self::Handle) {
        for (x, h) in self.iter().zip(h) {
            x.write(io, h);
        }
    }
    fn is_finite(&self) -> bool {
        self.iter().all(T::is_finite)
    }
}

/// What the declaration of a group's field gives: one variable or several.
pub trait Declared {
    fn into_variables(self, into: &mut Vec<Variable>);
}

impl Declared for Variable {
    fn into_variables(self, into: &mut Vec<Variable>) {
        into.push(self);
    }
}

impl<I: IntoIterator<Item = Variable>> Declared for I {
    fn into_variables(self, into: &mut Vec<Variable>) {
        into.extend(self);
    }
}

/// The declaration of a group's field from its name and handle(s); a function, so that the
/// closure's arguments have the field's types.
#[doc(hidden)]
pub fn declare<F: Field, D: Declared>(
    name: &'static str,
    vrs: F::Vrs,
    declare: impl FnOnce(&'static str, F::Handle) -> D,
) -> D {
    declare(name, F::handle(vrs))
}

/// Variables read or written together as the fields of a struct, declared by
/// [`group!`](crate::group).
pub trait Group: Sized {
    /// The declarations, in field order: the variable table's part for this group.
    fn variables() -> Vec<Variable>;
    /// Every field from the current values.
    fn read(io: &Values) -> Self;
    /// Every field into the values.
    fn write(&self, io: &mut Values);
    /// No Real field is infinite or NaN.
    fn is_finite(&self) -> bool;
}

/// Declares a struct whose fields are FMU variables, each once: its Rust type, its value
/// reference(s) and its [`Variable`] declaration, a closure of the field's name (the
/// variable's, or the stem of an array's) and its typed handle(s). The struct
/// implements [`Group`]: `variables()` for the [`crate::ModelInfo`], `read` and `write` for
/// the values in one call, so no order is stated twice and no access can take another type.
///
/// ```
/// use fmi2_export::{group, Group, Variable};
///
/// group! {
///     /// The outputs, written at every step.
///     pub struct Outputs {
///         pub y: f64 = 1 => |name, h| Variable::output(name, h).unit("m"),
///         pub wing: [f64; 2] = [2, 3] => |name, h| {
///             h.into_iter()
///                 .enumerate()
///                 .map(move |(i, h)| Variable::output(&format!("{name}_{}", i + 1), h))
///         },
///     }
/// }
///
/// let names: Vec<String> = Outputs::variables().into_iter().map(|v| v.name).collect();
/// assert_eq!(names, ["y", "wing_1", "wing_2"]);
/// ```
#[macro_export]
macro_rules! group {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $(
                $(#[$fmeta:meta])*
                $fvis:vis $field:ident : $fty:ty = $vrs:expr => $declare:expr
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis struct $name {
            $( $(#[$fmeta])* $fvis $field: $fty, )*
        }

        impl $crate::Group for $name {
            fn variables() -> ::std::vec::Vec<$crate::Variable> {
                let mut variables = ::std::vec::Vec::new();
                $(
                    $crate::Declared::into_variables(
                        $crate::declare::<$fty, _>(stringify!($field), $vrs, $declare),
                        &mut variables,
                    );
                )*
                variables
            }

            fn read(io: &$crate::Values) -> Self {
                $name {
                    $( $field: <$fty as $crate::Field>::read(
                        io,
                        <$fty as $crate::Field>::handle($vrs),
                    ), )*
                }
            }

            fn write(&self, io: &mut $crate::Values) {
                $( <$fty as $crate::Field>::write(
                    &self.$field,
                    io,
                    <$fty as $crate::Field>::handle($vrs),
                ); )*
            }

            fn is_finite(&self) -> bool {
                true $( && <$fty as $crate::Field>::is_finite(&self.$field) )*
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Description, ModelInfo};

    group! {
        #[derive(Debug, PartialEq)]
        struct Every {
            gain: f64 = 0 => |name, h| Variable::parameter(name, h, 2.5),
            mode: i32 = 1 => |name, h| Variable::parameter(name, h, 3),
            on: bool = 2 => |name, h| Variable::parameter(name, h, true),
            label: String = 3 => |name, h| Variable::parameter(name, h, "start".to_owned()),
            wing: [f64; 2] = [4, 5] => |name, h| {
                h.map(|h| Variable::input(&format!("{name}_{}", h.vr() - 3), h, -1.0))
            },
        }
    }

    #[test]
    fn a_group_reads_its_starts_and_writes_each_field_to_its_own_variable() {
        let description = Description::new(ModelInfo {
            model_identifier: "T",
            model_name: "T".into(),
            description: String::new(),
            author: String::new(),
            version: String::new(),
            variables: Every::variables(),
            needs_resources: false,
            default_stop_time: 1.0,
            default_step_size: 0.01,
        })
        .expect("a valid table");
        let mut io = Values::from_starts(&description);
        let starts = Every {
            gain: 2.5,
            mode: 3,
            on: true,
            label: "start".into(),
            wing: [-1.0; 2],
        };
        assert_eq!(Every::read(&io), starts);
        let changed = Every {
            gain: f64::NAN,
            mode: -4,
            on: false,
            label: "changed".into(),
            wing: [7.0, 8.0],
        };
        changed.write(&mut io);
        let back = Every::read(&io);
        assert!(back.gain.is_nan() && !back.is_finite());
        assert_eq!(
            Every { gain: 0.0, ..back },
            Every {
                gain: 0.0,
                ..changed
            }
        );
        assert_eq!(io.get(Real::new(5)), 8.0, "the second element is wing_2");
        assert!(starts.is_finite());
    }
}
