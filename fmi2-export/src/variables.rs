//! The variable table a model declares: one entry per FMI variable, the single source from which
//! modelDescription.xml, the value-reference header and the layer's run-time checks are derived.

use crate::handle::{Type, Vr};

/// Value reference, as in the C ABI.
pub type ValueRef = u32;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

impl Causality {
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Start {
    pub fn var_type(&self) -> VarType {
        match self {
            Start::Real(_) => VarType::Real,
            Start::Integer(_) => VarType::Integer,
            Start::Boolean(_) => VarType::Boolean,
            Start::String(_) => VarType::String,
        }
    }
}

/// Which inputs an output depends on within one step (`ModelStructure/Outputs`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Dependencies {
    /// `dependencies=""`: computed from the state at the end of a step, no direct feedthrough.
    None,
    /// The listed input value references (same type or not) feed through directly.
    On(Vec<ValueRef>),
    /// Attribute omitted: the output may depend on every input.
    All,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub vr: ValueRef,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub unit: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `min` itself is not allowed (a strictly positive gain). FMI 2.0's min is inclusive, so
    /// the XML says `min`; the layer refuses `min` at the set call and the docs say `> min`.
    pub min_exclusive: bool,
    pub description: String,
    /// Only meaningful for outputs.
    pub dependencies: Dependencies,
    /// For an Integer that selects one of a few alternatives: its FMI 2.0 Enumeration type. The
    /// variable is then an `<Enumeration>` in modelDescription.xml (a menu in a tool, not a
    /// slider), still read and written with fmi2Get/SetInteger, and the layer refuses any value
    /// that is not one of the items at the set call.
    pub enumeration: Option<Enumeration>,
}

/// An FMI 2.0 Enumeration type (`TypeDefinitions/SimpleType/Enumeration`): named integers.
#[derive(Clone, Debug, PartialEq)]
pub struct Enumeration {
    /// The SimpleType's name. Qualified by the crate of the Rust enum it comes from
    /// (`mav_control.Law`), so it names the source and cannot be confused with a variable.
    pub name: String,
    pub description: String,
    /// In increasing value order.
    pub items: Vec<Item>,
}

/// One named value of an [`Enumeration`].
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub value: i32,
    /// A short identifier (`adaptive_fuzzy`): what a master shows and a C header defines.
    pub name: String,
    pub description: String,
}

impl Enumeration {
    /// The enumeration of the values of a Rust enum (`Law::ALL`), each mapped by `item` to
    /// its code, name and description, so the items are derived from the enum itself.
    pub fn new<'a, T: Copy>(
        name: &str,
        description: &str,
        values: &[T],
        item: impl Fn(T) -> (i32, &'a str, &'a str),
    ) -> Self {
        let mut items: Vec<Item> = values
            .iter()
            .map(|&x| {
                let (value, name, description) = item(x);
                Item {
                    value,
                    name: name.to_owned(),
                    description: description.to_owned(),
                }
            })
            .collect();
        items.sort_by_key(|i| i.value);
        Enumeration {
            name: name.to_owned(),
            description: description.to_owned(),
            items,
        }
    }

    pub fn item(&self, value: i32) -> Option<&Item> {
        self.items.iter().find(|i| i.value == value)
    }

    /// `0 = physics, 1 = identified`: the allowed values, for messages.
    pub fn allowed(&self) -> String {
        self.items
            .iter()
            .map(|i| format!("{} = {}", i.value, i.name))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Variable {
    fn new(name: &str, vr: ValueRef, var_type: VarType, causality: Causality) -> Self {
        let variability = match (causality, var_type) {
            (Causality::Parameter | Causality::CalculatedParameter, _) => Variability::Fixed,
            (_, VarType::Real) => Variability::Continuous,
            _ => Variability::Discrete,
        };
        Variable {
            name: name.to_owned(),
            vr,
            var_type,
            causality,
            variability,
            initial: None,
            start: None,
            unit: None,
            min: None,
            max: None,
            min_exclusive: false,
            description: String::new(),
            dependencies: Dependencies::None,
            enumeration: None,
        }
    }

    /// A fixed parameter with its start value. The handle's type is the variable's, so the
    /// model's accesses through it are of that type.
    pub fn parameter<T: Type>(name: &str, h: Vr<T>, start: T) -> Self {
        let mut v = Variable::new(name, h.vr(), T::VAR_TYPE, Causality::Parameter);
        v.initial = Some(Initial::Exact);
        v.start = Some(start.start());
        v
    }

    /// An input with its start value (FMI 2.0 requires one).
    pub fn input<T: Type>(name: &str, h: Vr<T>, start: T) -> Self {
        let mut v = Variable::new(name, h.vr(), T::VAR_TYPE, Causality::Input);
        v.start = Some(start.start());
        v
    }

    /// An output computed by the model (initial = calculated, no start value).
    pub fn output<T: Type>(name: &str, h: Vr<T>) -> Self {
        let mut v = Variable::new(name, h.vr(), T::VAR_TYPE, Causality::Output);
        v.initial = Some(Initial::Calculated);
        v
    }

    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    pub fn unit(mut self, unit: &str) -> Self {
        if !unit.is_empty() {
            self.unit = Some(unit.to_owned());
        }
        self
    }

    /// Bounds; an infinite bound is left out.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.min = min.is_finite().then_some(min);
        self.max = max.is_finite().then_some(max);
        self
    }

    pub fn min(mut self, min: f64) -> Self {
        self.min = min.is_finite().then_some(min);
        self
    }

    /// Excludes the minimum from the range (`(min, max]`); [`Variable::range`] sets it.
    pub fn min_exclusive(mut self) -> Self {
        self.min_exclusive = true;
        self
    }

    /// Is `x` within the declared range (its minimum excluded when it is exclusive) and, for an
    /// Enumeration, one of its items? The message says what is accepted.
    pub fn admits(&self, x: f64) -> Result<(), String> {
        if let Some(e) = &self.enumeration {
            let item = (x.fract() == 0.0 && x.abs() <= f64::from(i32::MAX))
                .then(|| e.item(x as i32))
                .flatten();
            return match item {
                Some(_) => Ok(()),
                None => Err(format!("{x} is not one of {}", e.allowed())),
            };
        }
        let below = self
            .min
            .is_some_and(|lo| x < lo || (self.min_exclusive && x == lo));
        if below || self.max.is_some_and(|hi| x > hi) {
            return Err(format!("value {x} is outside {}", self.range_text()));
        }
        Ok(())
    }

    /// The range as a message or the docs write it: `[0, 90]`, `(0, 10000]`, `[-1, inf)`.
    pub fn range_text(&self) -> String {
        let (open, close) = (
            if self.min_exclusive || self.min.is_none() {
                "("
            } else {
                "["
            },
            if self.max.is_none() { ")" } else { "]" },
        );
        format!(
            "{open}{}, {}{close}",
            self.min.unwrap_or(f64::NEG_INFINITY),
            self.max.unwrap_or(f64::INFINITY)
        )
    }

    pub fn describe(mut self, description: &str) -> Self {
        self.description = description.to_owned();
        self
    }

    /// Makes an Integer variable an Enumeration of this type; [`crate::Description::new`]
    /// checks that its start value is one of the items.
    pub fn enumeration(mut self, enumeration: Enumeration) -> Self {
        self.enumeration = Some(enumeration);
        self
    }

    /// The element of the variable's type in modelDescription.xml.
    pub fn xml_type(&self) -> &'static str {
        match self.enumeration {
            Some(_) => "Enumeration",
            None => self.var_type.xml_name(),
        }
    }

    pub fn depends_on(mut self, dependencies: Dependencies) -> Self {
        self.dependencies = dependencies;
        self
    }

    /// May a master set this variable while the instance is initialized (in StepComplete)?
    pub fn settable_during_simulation(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }

    /// May a master set this variable before initialization ends (start values)?
    pub fn settable_before_initialization(&self) -> bool {
        self.variability != Variability::Constant
            && matches!(self.causality, Causality::Input | Causality::Parameter)
    }
}
