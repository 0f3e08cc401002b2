//! A fixed-step co-simulation master over packaged .fmu files, through the `fmi` crate and the
//! FMUs' C ABI exactly as an outside master uses them.
//!
//! Coupling is Jacobi: at each communication point every connection copies the source's current
//! output to the target's input, then every FMU steps from t to t + h. FMPy's `simulate_ssp` and
//! libcosim's fixed-step algorithm do the same, so the three masters agree to rounding.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::Causality;
use fmi::traits::FmiImport;
use std::collections::HashMap;
use std::path::Path;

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
    pub fn load(path: &Path) -> Result<Fmu, String> {
        let import: Fmi2Import = fmi::import::from_path(path)
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let md = import.model_description();
        let id = md
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.clone())
            .ok_or_else(|| format!("{} has no CoSimulation interface", path.display()))?;
        let binary = import
            .binding(&id)
            .map_err(|e| format!("cannot load the binary of {}: {e}", path.display()))?;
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

    pub fn vr(&self, name: &str) -> Result<u32, String> {
        self.vrs
            .get(name)
            .copied()
            .ok_or_else(|| format!("{} has no variable {name:?}", self.id))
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
) -> Result<InstanceCS, String> {
    let fail = |what: &str, e: &dyn std::fmt::Display| format!("{} ({name}): {what}: {e}", fmu.id);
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
            .map_err(|e| fail(&format!("setting {n} = {x}"), &e))?;
    }
    for (n, x) in &starts.reals {
        inst.set_real(&[fmu.vr(n)?], &[*x])
            .map_err(|e| fail(&format!("setting {n} = {x}"), &e))?;
    }
    for (n, x) in &starts.strings {
        let s = std::ffi::CString::new(x.as_str()).map_err(|e| fail(n, &e))?;
        inst.set_string(&[fmu.vr(n)?], &[s])
            .map_err(|e| fail(&format!("setting {n} = {x:?}"), &e))?;
    }
    inst.exit_initialization_mode()
        .map_err(|e| fail("fmi2ExitInitializationMode", &e))?;
    Ok(inst)
}

/// One closed loop of two FMUs, every same-named output/input pair connected both ways.
pub struct Loop<'a> {
    fmus: [&'a Fmu; 2],
    insts: [InstanceCS; 2],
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
    ) -> Result<Loop<'a>, String> {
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
        let insts = [
            instantiate(a, &format!("{}_0", a.id), a_starts, stop)?,
            instantiate(b, &format!("{}_1", b.id), b_starts, stop)?,
        ];
        Ok(Loop {
            buffer: vec![0.0; links.len()],
            fmus,
            insts,
            links,
            link_names,
        })
    }

    pub fn connections(&self) -> usize {
        self.links.len()
    }

    pub fn probe(&self, fmu: usize, name: &str) -> Result<Probe, String> {
        Ok(Probe {
            fmu,
            vr: self.fmus[fmu].vr(name)?,
        })
    }

    /// Copy every connected output (all read before any is written: Jacobi).
    fn exchange(&mut self, drive: &mut dyn Drive) -> Result<(), String> {
        for (k, &(src, vr, _)) in self.links.iter().enumerate() {
            let mut x = [0.0];
            self.insts[src]
                .get_real(&[vr], &mut x)
                .map_err(|e| format!("{}: fmi2GetReal: {e}", self.fmus[src].id))?;
            self.buffer[k] = drive.transfer(&self.link_names[k], x[0]);
        }
        for (k, &(src, _, vr)) in self.links.iter().enumerate() {
            let dst = 1 - src;
            self.insts[dst]
                .set_real(&[vr], &[self.buffer[k]])
                .map_err(|e| format!("{}: fmi2SetReal: {e}", self.fmus[dst].id))?;
        }
        Ok(())
    }

    /// Run `steps` steps of `h` from t = 0, recording `probes` at every communication point
    /// (including t = 0): row k holds the values at t = k h.
    pub fn run(&mut self, h: f64, steps: usize, probes: &[Probe]) -> Result<Vec<Vec<f64>>, String> {
        self.run_with(h, steps, probes, &mut NoDrive)
    }

    /// [`Loop::run`] with inputs and connections the master drives from outside ([`Drive`]).
    pub fn run_with(
        &mut self,
        h: f64,
        steps: usize,
        probes: &[Probe],
        drive: &mut dyn Drive,
    ) -> Result<Vec<Vec<f64>>, String> {
        let mut driven = Vec::new();
        let mut rows = Vec::with_capacity(steps + 1);
        let mut record = |insts: &mut [InstanceCS; 2]| -> Result<(), String> {
            let mut row = Vec::with_capacity(probes.len());
            for p in probes {
                let mut x = [0.0];
                insts[p.fmu]
                    .get_real(&[p.vr], &mut x)
                    .map_err(|e| format!("fmi2GetReal: {e}"))?;
                row.push(x[0]);
            }
            rows.push(row);
            Ok(())
        };
        record(&mut self.insts)?;
        for k in 0..steps {
            let t = k as f64 * h;
            self.exchange(drive)?;
            driven.clear();
            drive.inputs(t, &mut driven);
            for (p, x) in &driven {
                self.insts[p.fmu]
                    .set_real(&[p.vr], &[*x])
                    .map_err(|e| format!("{}: fmi2SetReal: {e}", self.fmus[p.fmu].id))?;
            }
            for (i, inst) in self.insts.iter_mut().enumerate() {
                inst.do_step(t, h, true)
                    .map_err(|e| format!("{}: fmi2DoStep at t = {t}: {e}", self.fmus[i].id))?;
            }
            record(&mut self.insts)?;
        }
        Ok(rows)
    }
}
