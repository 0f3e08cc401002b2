//! A fixed-step co-simulation master over packaged .fmu files, through the `fmi` crate and the
//! FMUs' C ABI exactly as an outside master uses them.
//!
//! Coupling is Jacobi: at each communication point every connection copies the source's current
//! output to the target's input, then every FMU steps from t to t + h. FMPy's `simulate_ssp` and
//! libcosim's fixed-step algorithm do the same, so the three masters agree to rounding.

use anyhow::anyhow;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::Causality;
use fmi::traits::FmiImport;
use std::cell::RefCell;
use std::collections::{HashMap, VecDeque};
use std::path::Path;

/// The messages the FMUs log while this thread is inside the master, held so that a call that
/// fails can carry what its instance said (the `fmi` crate hands every message to the `log`
/// facade at once, with the instance name as the target and no other way to tell whose it is).
#[derive(Default)]
struct Held {
    messages: VecDeque<(String, log::Level, String)>,
    dropped: usize,
}

/// A failure is explained by the FMU's last few messages; an FMU that logs at every step must
/// not grow this without bound.
const MAX_HELD: usize = 64;

thread_local! {
    static HELD: RefCell<Option<Held>> = const { RefCell::new(None) };
}

/// For the process's logger, with every record: true when `record` is an FMU's message that
/// this thread holds for the master (which puts it into the error it explains, or passes it on
/// to the logger when the call it came from is over). Records from elsewhere are not held.
pub fn hold(record: &log::Record) -> bool {
    // The `fmi` crate's C logger builds its records with this module path.
    if record.module_path() != Some("logger") {
        return false;
    }
    HELD.with(|h| match h.borrow_mut().as_mut() {
        Some(held) => {
            if held.messages.len() == MAX_HELD {
                held.messages.pop_front();
                held.dropped += 1;
            }
            held.messages.push_back((
                record.target().to_owned(),
                record.level(),
                record.args().to_string(),
            ));
            true
        }
        None => false,
    })
}

/// While alive, this thread's FMU messages are held (nested scopes share the outermost one);
/// the outermost passes on what no error took when it ends.
struct HoldScope {
    outermost: bool,
}

impl HoldScope {
    fn begin() -> HoldScope {
        HELD.with(|h| {
            let mut h = h.borrow_mut();
            let outermost = h.is_none();
            if outermost {
                *h = Some(Held::default());
            }
            HoldScope { outermost }
        })
    }
}

impl Drop for HoldScope {
    fn drop(&mut self) {
        if !self.outermost {
            return;
        }
        let Some(held) = HELD.with(|h| h.borrow_mut().take()) else {
            return;
        };
        if held.dropped > 0 {
            log::warn!(target: "fmu", "{} earlier FMU messages not shown", held.dropped);
        }
        for (instance, level, message) in held.messages {
            log::log!(target: "fmu", level, "{instance}: {message}");
        }
    }
}

/// A failed FMI call of `instance` (of the FMU `id`), with what the instance logged in this scope
/// (taken: not passed on again).
fn failure(id: &str, instance: &str, what: &str, e: &dyn std::fmt::Display) -> anyhow::Error {
    // FMUs often start a message with the function's name, which `what` has said already.
    let call = what
        .split(|c: char| !c.is_ascii_alphanumeric())
        .next()
        .unwrap_or(what);
    anyhow!("{id} ({instance}): {what}: {e}{}", said(instance, call))
}

/// What `instance` logged so far in this scope, taken, as `: a; b`, without `call: ` before each.
fn said(instance: &str, call: &str) -> String {
    let taken: Vec<String> = HELD.with(|h| {
        let mut h = h.borrow_mut();
        let Some(held) = h.as_mut() else {
            return Vec::new();
        };
        let (theirs, others) = std::mem::take(&mut held.messages)
            .into_iter()
            .partition(|(who, _, _)| who == instance);
        held.messages = others;
        let prefix = format!("{call}: ");
        theirs
            .into_iter()
            .map(|(_, _, m)| match m.strip_prefix(&prefix) {
                Some(rest) => rest.to_owned(),
                None => m,
            })
            .collect()
    });
    if taken.is_empty() {
        String::new()
    } else {
        format!(": {}", taken.join("; "))
    }
}

/// The value references of an FMU's outputs, in declaration order.
pub fn output_vrs(import: &Fmi2Import) -> Vec<u32> {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect()
}

/// A loaded .fmu: unpacked once, its binary loaded once, instantiated as often as needed.
pub struct Fmu {
    /// Keeps the binary loaded between instances (the `fmi` crate loads it per instance, and
    /// the last instance's unload would drop what the binary caches for the next one, such as
    /// the controller's fuzzy-set placement). Declared before `import` so it is unloaded
    /// before the unpacked files are removed.
    _binary: fmi::fmi2::binding::Fmi2Binding,
    pub import: Fmi2Import,
    pub id: String,
    vrs: HashMap<String, u32>,
    causality: HashMap<String, Causality>,
}

impl Fmu {
    pub fn load(path: &Path) -> anyhow::Result<Fmu> {
        let import: Fmi2Import = fmi::import::from_path(path)
            .map_err(|e| anyhow!("cannot load {}: {e}", path.display()))?;
        let md = import.model_description();
        let id = md
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.clone())
            .ok_or_else(|| anyhow!("{} has no CoSimulation interface", path.display()))?;
        let binary = import
            .binding(&id)
            .map_err(|e| anyhow!("cannot load the binary of {}: {e}", path.display()))?;
        let vars = &md.model_variables.variables;
        let vrs = vars
            .iter()
            .map(|v| (v.name.clone(), v.value_reference))
            .collect();
        let causality = vars
            .iter()
            .map(|v| (v.name.clone(), v.causality.clone()))
            .collect();
        Ok(Fmu {
            _binary: binary,
            import,
            id,
            vrs,
            causality,
        })
    }

    pub fn vr(&self, name: &str) -> anyhow::Result<u32> {
        self.vrs
            .get(name)
            .copied()
            .ok_or_else(|| anyhow!("{} has no variable {name:?}", self.id))
    }

    /// The variable as modelDescription.xml declares it.
    pub fn import_variable(&self, name: &str) -> Option<&fmi::fmi2::schema::ScalarVariable> {
        self.import
            .model_description()
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
    }

    /// The start value the modelDescription.xml declares for a Real variable.
    pub fn real_start(&self, name: &str) -> Option<f64> {
        let v = self.import_variable(name)?;
        match &v.elem {
            fmi::fmi2::schema::ScalarVariableElement::Real(r) => r.start,
            _ => None,
        }
    }

    fn names_with(&self, causality: Causality) -> Vec<&str> {
        let mut names: Vec<&str> = self
            .causality
            .iter()
            .filter(|(_, c)| **c == causality)
            .map(|(n, _)| n.as_str())
            .collect();
        names.sort_unstable();
        names
    }
}

/// Start values a run gives an instance during initialization.
#[derive(Clone, Debug, Default)]
pub struct StartValues {
    pub reals: Vec<(String, f64)>,
    pub integers: Vec<(String, i32)>,
    pub booleans: Vec<(String, bool)>,
    pub strings: Vec<(String, String)>,
}

fn instantiate(
    fmu: &Fmu,
    name: &str,
    starts: &StartValues,
    stop: f64,
) -> anyhow::Result<InstanceCS> {
    let fail = |what: &str, e: &dyn std::fmt::Display| failure(&fmu.id, name, what, e);
    let mut inst = fmu
        .import
        .instantiate_cs(name, false, false)
        .map_err(|e| fail("fmi2Instantiate", &e))?;
    inst.setup_experiment(None, 0.0, Some(stop))
        .map_err(|e| fail("fmi2SetupExperiment", &e))?;
    inst.enter_initialization_mode()
        .map_err(|e| fail("fmi2EnterInitializationMode", &e))?;
    for (n, x) in &starts.integers {
        inst.set_integer(&[fmu.vr(n)?], &[*x])
            .map_err(|e| fail(&format!("fmi2SetInteger of {n} = {x}"), &e))?;
    }
    for (n, x) in &starts.reals {
        inst.set_real(&[fmu.vr(n)?], &[*x])
            .map_err(|e| fail(&format!("fmi2SetReal of {n} = {x}"), &e))?;
    }
    for (n, x) in &starts.booleans {
        inst.set_boolean(&[fmu.vr(n)?], &[i32::from(*x)])
            .map_err(|e| fail(&format!("fmi2SetBoolean of {n} = {x}"), &e))?;
    }
    for (n, x) in &starts.strings {
        let s = std::ffi::CString::new(x.as_str()).map_err(|e| fail(n, &e))?;
        inst.set_string(&[fmu.vr(n)?], &[s])
            .map_err(|e| fail(&format!("fmi2SetString of {n} = {x:?}"), &e))?;
    }
    inst.exit_initialization_mode()
        .map_err(|e| fail("fmi2ExitInitializationMode", &e))?;
    Ok(inst)
}

/// Which FMU of a [`Loop`] a signal belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Plant,
    Controller,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Plant, Side::Controller];

    pub fn other(self) -> Side {
        match self {
            Side::Plant => Side::Controller,
            Side::Controller => Side::Plant,
        }
    }
}

/// One FMU of a loop and its instance.
struct Member<'a> {
    fmu: &'a Fmu,
    inst: InstanceCS,
    /// The instance name: `<id>_0` for the plant, `<id>_1` for the controller.
    name: String,
}

impl Member<'_> {
    /// A failed call of this instance.
    fn fail(&self, what: &str, e: &dyn std::fmt::Display) -> anyhow::Error {
        failure(&self.fmu.id, &self.name, what, e)
    }

    fn get(&mut self, vr: u32) -> anyhow::Result<f64> {
        let mut x = [0.0];
        match self.inst.get_real(&[vr], &mut x) {
            Ok(_) => Ok(x[0]),
            Err(e) => Err(self.fail("fmi2GetReal", &e)),
        }
    }

    fn set(&mut self, vr: u32, x: f64) -> anyhow::Result<()> {
        match self.inst.set_real(&[vr], &[x]) {
            Ok(_) => Ok(()),
            Err(e) => Err(self.fail("fmi2SetReal", &e)),
        }
    }
}

/// A connection: an output of one side to the same-named input of the other.
struct Link {
    from: Side,
    name: String,
    source: u32,
    target: u32,
}

/// One closed loop of a plant and a controller FMU, every same-named output/input pair
/// connected both ways.
pub struct Loop<'a> {
    plant: Member<'a>,
    controller: Member<'a>,
    links: Vec<Link>,
    buffer: Vec<f64>,
}

/// What the master adds to the plain loop: inputs it sets itself and changes to connected
/// values on their way (a reference from a file, disturbances, sensor noise).
pub trait Drive {
    /// Values to set before the step from `t`, after the connections were copied.
    fn inputs(&mut self, _t: f64, _out: &mut Vec<(Probe, f64)>) {}
    /// A connected value on its way from its source to its target.
    fn transfer(&mut self, _name: &str, value: f64) -> f64 {
        value
    }
    /// The altitude reference at `t`, when the master feeds it (to `altitude_ref`): the
    /// controller's `reference_value` then only repeats the input of the step before.
    fn reference(&self, _t: f64) -> Option<f64> {
        None
    }
}

/// The plain loop.
pub struct NoDrive;

impl Drive for NoDrive {}

/// A Real variable of one side of a loop, by value reference.
#[derive(Clone, Copy, Debug)]
pub struct Probe {
    pub side: Side,
    pub vr: u32,
}

impl Probe {
    /// The variable `name` of `fmu`, which the loop runs as `side`.
    pub fn of(side: Side, fmu: &Fmu, name: &str) -> anyhow::Result<Probe> {
        Ok(Probe {
            side,
            vr: fmu.vr(name)?,
        })
    }
}

impl<'a> Loop<'a> {
    pub fn new(
        plant: &'a Fmu,
        plant_starts: &StartValues,
        controller: &'a Fmu,
        controller_starts: &StartValues,
        stop: f64,
    ) -> anyhow::Result<Loop<'a>> {
        let _held = HoldScope::begin();
        let fmu = |side| match side {
            Side::Plant => plant,
            Side::Controller => controller,
        };
        let mut links = Vec::new();
        for from in Side::BOTH {
            let (source, target) = (fmu(from), fmu(from.other()));
            let inputs = target.names_with(Causality::Input);
            for name in source.names_with(Causality::Output) {
                if inputs.contains(&name) {
                    links.push(Link {
                        from,
                        name: name.to_owned(),
                        source: source.vr(name)?,
                        target: target.vr(name)?,
                    });
                }
            }
        }
        let member = |fmu: &'a Fmu, name: String, starts| -> anyhow::Result<Member<'a>> {
            Ok(Member {
                inst: instantiate(fmu, &name, starts, stop)?,
                fmu,
                name,
            })
        };
        Ok(Loop {
            plant: member(plant, format!("{}_0", plant.id), plant_starts)?,
            controller: member(
                controller,
                format!("{}_1", controller.id),
                controller_starts,
            )?,
            buffer: vec![0.0; links.len()],
            links,
        })
    }

    pub fn connections(&self) -> usize {
        self.links.len()
    }

    /// The Real variable `name` of `side`.
    pub fn probe(&self, side: Side, name: &str) -> anyhow::Result<Probe> {
        Probe::of(side, self.side(side).fmu, name)
    }

    fn side(&self, side: Side) -> &Member<'a> {
        match side {
            Side::Plant => &self.plant,
            Side::Controller => &self.controller,
        }
    }

    fn side_mut(&mut self, side: Side) -> &mut Member<'a> {
        match side {
            Side::Plant => &mut self.plant,
            Side::Controller => &mut self.controller,
        }
    }

    /// The current value of `probe`.
    pub fn read(&mut self, probe: Probe) -> anyhow::Result<f64> {
        self.side_mut(probe.side).get(probe.vr)
    }

    /// Copy every connected output (all read before any is written: Jacobi).
    fn exchange(&mut self, drive: &mut dyn Drive) -> anyhow::Result<()> {
        for k in 0..self.links.len() {
            let (from, vr) = (self.links[k].from, self.links[k].source);
            let x = self.side_mut(from).get(vr)?;
            self.buffer[k] = drive.transfer(&self.links[k].name, x);
        }
        for k in 0..self.links.len() {
            let (to, vr) = (self.links[k].from.other(), self.links[k].target);
            let x = self.buffer[k];
            self.side_mut(to).set(vr, x)?;
        }
        Ok(())
    }

    /// Run `steps` steps of `h` from t = 0 with inputs and connections the master drives from
    /// outside ([`Drive`]); `record` reads what it needs at every communication point
    /// (including t = 0), and entry k of the result is its record at t = k h.
    pub fn run_with<T>(
        &mut self,
        h: f64,
        steps: usize,
        drive: &mut dyn Drive,
        mut record: impl FnMut(&mut Self) -> anyhow::Result<T>,
    ) -> anyhow::Result<Vec<T>> {
        let _held = HoldScope::begin();
        let mut driven = Vec::new();
        let mut rows = Vec::with_capacity(steps + 1);
        rows.push(record(self)?);
        for k in 0..steps {
            let t = k as f64 * h;
            self.exchange(drive)?;
            driven.clear();
            drive.inputs(t, &mut driven);
            for &(p, x) in &driven {
                self.side_mut(p.side).set(p.vr, x)?;
            }
            for side in Side::BOTH {
                let member = self.side_mut(side);
                if let Err(e) = member.inst.do_step(t, h, true) {
                    return Err(member.fail(&format!("fmi2DoStep at t = {t}"), &e));
                }
            }
            rows.push(record(self)?);
        }
        Ok(rows)
    }
}
