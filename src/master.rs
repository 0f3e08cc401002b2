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
    for (n, x) in &starts.strings {
        let s = std::ffi::CString::new(x.as_str()).map_err(|e| fail(n, &e))?;
        inst.set_string(&[fmu.vr(n)?], &[s])
            .map_err(|e| fail(&format!("fmi2SetString of {n} = {x:?}"), &e))?;
    }
    inst.exit_initialization_mode()
        .map_err(|e| fail("fmi2ExitInitializationMode", &e))?;
    Ok(inst)
}

/// One closed loop of two FMUs, every same-named output/input pair connected both ways.
pub struct Loop<'a> {
    fmus: [&'a Fmu; 2],
    insts: [InstanceCS; 2],
    names: [String; 2],
    /// (source FMU, source vr, target vr), the target being the other FMU.
    links: Vec<(usize, u32, u32)>,
    link_names: Vec<String>,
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
}

/// The plain loop.
pub struct NoDrive;

impl Drive for NoDrive {}

/// A recorded signal: which FMU and which variable.
#[derive(Clone, Copy, Debug)]
pub struct Probe {
    pub fmu: usize,
    pub vr: u32,
}

impl<'a> Loop<'a> {
    pub fn new(
        a: &'a Fmu,
        a_starts: &StartValues,
        b: &'a Fmu,
        b_starts: &StartValues,
        stop: f64,
    ) -> anyhow::Result<Loop<'a>> {
        let _held = HoldScope::begin();
        let fmus = [a, b];
        let (mut links, mut link_names) = (Vec::new(), Vec::new());
        for (src, dst) in [(0, 1), (1, 0)] {
            let inputs = fmus[dst].names_with(Causality::Input);
            for name in fmus[src].names_with(Causality::Output) {
                if inputs.contains(&name) {
                    links.push((src, fmus[src].vr(name)?, fmus[dst].vr(name)?));
                    link_names.push(name.to_owned());
                }
            }
        }
        let names = [format!("{}_0", a.id), format!("{}_1", b.id)];
        let insts = [
            instantiate(a, &names[0], a_starts, stop)?,
            instantiate(b, &names[1], b_starts, stop)?,
        ];
        Ok(Loop {
            buffer: vec![0.0; links.len()],
            fmus,
            insts,
            names,
            links,
            link_names,
        })
    }

    pub fn connections(&self) -> usize {
        self.links.len()
    }

    pub fn probe(&self, fmu: usize, name: &str) -> anyhow::Result<Probe> {
        Ok(Probe {
            fmu,
            vr: self.fmus[fmu].vr(name)?,
        })
    }

    /// A failed call of instance `i`.
    fn fail(&self, i: usize, what: &str, e: &dyn std::fmt::Display) -> anyhow::Error {
        failure(&self.fmus[i].id, &self.names[i], what, e)
    }

    /// Copy every connected output (all read before any is written: Jacobi).
    fn exchange(&mut self, drive: &mut dyn Drive) -> anyhow::Result<()> {
        for (k, &(src, vr, _)) in self.links.iter().enumerate() {
            let mut x = [0.0];
            if let Err(e) = self.insts[src].get_real(&[vr], &mut x) {
                return Err(self.fail(src, "fmi2GetReal", &e));
            }
            self.buffer[k] = drive.transfer(&self.link_names[k], x[0]);
        }
        for (k, &(src, _, vr)) in self.links.iter().enumerate() {
            let dst = 1 - src;
            if let Err(e) = self.insts[dst].set_real(&[vr], &[self.buffer[k]]) {
                return Err(self.fail(dst, "fmi2SetReal", &e));
            }
        }
        Ok(())
    }

    /// Read every probe into a new row.
    fn record(&mut self, probes: &[Probe]) -> anyhow::Result<Vec<f64>> {
        let mut row = Vec::with_capacity(probes.len());
        for p in probes {
            let mut x = [0.0];
            if let Err(e) = self.insts[p.fmu].get_real(&[p.vr], &mut x) {
                return Err(self.fail(p.fmu, "fmi2GetReal", &e));
            }
            row.push(x[0]);
        }
        Ok(row)
    }

    /// Run `steps` steps of `h` from t = 0, recording `probes` at every communication point
    /// (including t = 0): row k holds the values at t = k h.
    pub fn run(&mut self, h: f64, steps: usize, probes: &[Probe]) -> anyhow::Result<Vec<Vec<f64>>> {
        self.run_with(h, steps, probes, &mut NoDrive)
    }

    /// [`Loop::run`] with inputs and connections the master drives from outside ([`Drive`]).
    pub fn run_with(
        &mut self,
        h: f64,
        steps: usize,
        probes: &[Probe],
        drive: &mut dyn Drive,
    ) -> anyhow::Result<Vec<Vec<f64>>> {
        let _held = HoldScope::begin();
        let mut driven = Vec::new();
        let mut rows = Vec::with_capacity(steps + 1);
        rows.push(self.record(probes)?);
        for k in 0..steps {
            let t = k as f64 * h;
            self.exchange(drive)?;
            driven.clear();
            drive.inputs(t, &mut driven);
            for (p, x) in &driven {
                if let Err(e) = self.insts[p.fmu].set_real(&[p.vr], &[*x]) {
                    return Err(self.fail(p.fmu, "fmi2SetReal", &e));
                }
            }
            for i in 0..2 {
                if let Err(e) = self.insts[i].do_step(t, h, true) {
                    return Err(self.fail(i, &format!("fmi2DoStep at t = {t}"), &e));
                }
            }
            rows.push(self.record(probes)?);
        }
        Ok(rows)
    }
}
