//! The smallest model on the layer: `y = k u + offset` and `x` integrates `u`. It is not
//! shipped; the layer's tests and the overhead benchmark use it, and its `fault` parameter lets
//! tests drive every failure path (a panic, a discarded step, a refused initialization).

use crate::{
    Boolean, Context, Dependencies, Enumeration, Integer, Model, ModelInfo, Real, StepError, Str,
    Values, Variable,
};
use serde::{Deserialize, Serialize};

pub const U: Real = Real::new(0);
pub const Y: Real = Real::new(1);
pub const X: Real = Real::new(2);
pub const K: Real = Real::new(3);
pub const OFFSET: Real = Real::new(4);
pub const FAULT: Integer = Integer::new(5);
pub const ENABLED: Boolean = Boolean::new(6);
pub const LABEL: Str = Str::new(7);

/// The values of `fault`: which failure path a test drives.
const FAULTS: [(i32, &str, &str); 4] = [
    (0, "none", "no fault"),
    (1, "panic", "do_step panics"),
    (2, "discard", "do_step discards"),
    (3, "refuse", "initialization fails"),
];

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Trivial {
    x: f64,
}

impl Model for Trivial {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "FWMAVTrivial",
            model_name: "FWMAVTrivial".into(),
            description: "Test FMU of the fmi2-export layer: y = k*u + offset, x integrates u"
                .into(),
            author: "fwmav".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            variables: vec![
                Variable::input("u", U, 0.0).unit("m").describe("Input"),
                Variable::output("y", Y)
                    .unit("m")
                    .describe("k*u + offset, from the input at the start of the step"),
                Variable::output("x", X)
                    .describe("Integral of u over time")
                    .depends_on(Dependencies::None),
                Variable::parameter("k", K, 1.0)
                    .tunable()
                    .range(-1e6, 1e6)
                    .describe("Gain"),
                Variable::parameter("offset", OFFSET, 0.0)
                    .unit("m")
                    .describe("Offset"),
                Variable::parameter("fault", FAULT, 0)
                    .enumeration(Enumeration::new(
                        "fmi2_export.trivial.Fault",
                        "A failure path for the tests",
                        &FAULTS,
                        |item| item,
                    ))
                    .describe("Test hook: the failure path to drive"),
                Variable::parameter("enabled", ENABLED, true)
                    .tunable()
                    .describe("When false, y holds"),
                Variable::parameter("label", LABEL, "trivial".into())
                    .describe("A String parameter, for tests"),
            ],
            needs_resources: false,
            default_stop_time: 10.0,
            default_step_size: 0.01,
        }
    }

    fn instantiate(_ctx: &Context) -> Result<Self, String> {
        Ok(Trivial::default())
    }

    fn initialize(&mut self, io: &mut Values, _ctx: &Context) -> Result<(), String> {
        if io.get(FAULT) == 3 {
            return Err("fault = 3 refuses initialization".into());
        }
        self.x = 0.0;
        io.set(Y, io.get(OFFSET));
        io.set(X, 0.0);
        Ok(())
    }

    fn do_step(
        &mut self,
        _t: f64,
        h: f64,
        io: &mut Values,
        _ctx: &Context,
    ) -> Result<(), StepError> {
        match io.get(FAULT) {
            1 => panic!("fault = 1 panics in do_step"),
            2 => return Err(StepError::Discard("fault = 2 discards every step".into())),
            _ => {}
        }
        let u = io.get(U);
        self.x += u * h;
        if io.get(ENABLED) {
            io.set(Y, io.get(K) * u + io.get(OFFSET));
        }
        io.set(X, self.x);
        Ok(())
    }
}
