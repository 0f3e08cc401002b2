//! Writes the committed seed corpus of the targets whose inputs are made by the FMUs
//! themselves (`fuzz/seeds/*_state`, `*_calls`, `identify_config`): real serialized states
//! and real call sequences. `cargo run --manifest-path fuzz/Cargo.toml --example seeds`.

use fmi2_export::abi::*;
use fmi2_export::Model;
use fmu_controller::ControllerFmu;
use fmu_plant::PlantFmu;
use fwmav::identify::config::Config;
use fwmav::paper::ReferenceSource;
use fwmav::sweep::spec::Spec;
use fwmav_fuzz::master::{describe, Master, OK};
use std::path::Path;
use std::ptr::null_mut;

fn write(target: &str, name: &str, data: &[u8]) {
    let dir = fwmav_fuzz::files::seeds(target);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(name), data).unwrap();
}

/// Position of a variable among those of its type, as the call decoder picks them.
fn index<M: Model>(name: &str) -> u8 {
    let desc = describe::<M>();
    let t = desc.variable_by_name(name).unwrap().var_type;
    let i = desc
        .info
        .variables
        .iter()
        .filter(|v| v.var_type == t)
        .position(|v| v.name == name)
        .unwrap();
    u8::try_from(i).unwrap()
}

/// Integer and string settings, then initialized and stepped `steps` times: the blob of the
/// state then, whole (mode 0) and as a payload (mode 1).
fn state<M: Model>(
    target: &str,
    name: &str,
    ints: &[(&str, i32)],
    file: bool,
    steps: usize,
    whole: bool,
) {
    let desc = describe::<M>();
    let master = Master::default();
    let c = master.instantiate::<M>(false);
    let vr = |n: &str| desc.variable_by_name(n).unwrap().vr;
    unsafe {
        for (n, x) in ints {
            assert_eq!(set_integer::<M>(desc, c, &vr(n), 1, x), OK);
        }
        if file {
            let path = fwmav_fuzz::master::resource_uri();
            let path = path.to_str().unwrap().trim_start_matches("file://");
            let s = std::ffi::CString::new(format!("{path}/identified_model.json")).unwrap();
            assert_eq!(
                set_string::<M>(desc, c, &vr("model_file"), 1, &s.as_ptr()),
                OK
            );
        }
        assert_eq!(setup_experiment::<M>(desc, c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(enter_initialization_mode::<M>(desc, c), OK);
        if steps > 0 {
            assert!(exit_initialization_mode::<M>(desc, c) <= 1);
        }
        let h = desc.info.default_step_size;
        for k in 0..steps {
            assert!(do_step::<M>(desc, c, k as f64 * h, h, 0) <= 1);
        }
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(get_fmu_state::<M>(desc, c, &mut s), OK);
        let blob = fwmav_fuzz::state::serialize::<M>(&master, c, s);
        free_fmu_state::<M>(desc, c, &mut s);
        free_instance::<M>(desc, c);
        let header = blob.len() - payload_len(&blob);
        if whole {
            write(target, &format!("{name}.blob"), &[&[0], &blob[..]].concat());
        }
        write(
            target,
            &format!("{name}.payload"),
            &[&[1], &blob[header..]].concat(),
        );
    }
}

fn payload_len(blob: &[u8]) -> usize {
    let id = u16::from_le_bytes([blob[12], blob[13]]) as usize;
    let g = 14 + id;
    let guid = u16::from_le_bytes([blob[g], blob[g + 1]]) as usize;
    let at = g + 2 + guid;
    u64::from_le_bytes(blob[at..at + 8].try_into().unwrap()) as usize
}

/// Call sequences in the decoder's language (fuzz/src/calls.rs): an op code, then its
/// arguments.
struct Seq(Vec<u8>);

impl Seq {
    fn new() -> Self {
        Seq(vec![1]) // debug logging off
    }
    fn op(mut self, bytes: &[u8]) -> Self {
        self.0.extend_from_slice(bytes);
        self
    }
    /// fmi2SetupExperiment(0, no stop), enter and exit initialization.
    fn start(self) -> Self {
        self.op(&[0, 0, 0]).op(&[1]).op(&[2])
    }
    /// fmi2DoStep from where the last step ended by the default step.
    fn steps(mut self, n: usize) -> Self {
        for _ in 0..n {
            self = self.op(&[3, 2, 2]);
        }
        self
    }
    /// fmi2SetInteger of one known variable, value k in 0..8.
    fn int(self, index: u8, k: u8) -> Self {
        self.op(&[5, 1, 1, index, 1, k + 2, 1, 1])
    }
    /// fmi2SetString of one known variable to the string choice `k`.
    fn string(self, index: u8, k: u8) -> Self {
        self.op(&[7, 1, 1, index, k, 1, 1])
    }
    /// fmi2GetReal of the first three Real variables.
    fn get(self) -> Self {
        self.op(&[8, 3, 1, 0, 1, 1, 1, 2, 1])
    }
    /// fmi2GetFMUstate into slot 0, serialize it, deserialize into slot 1, set it.
    fn save_restore(self) -> Self {
        self.op(&[12, 0])
            .op(&[15, 0])
            .op(&[16, 0, 1, 1])
            .op(&[13, 1])
    }
    fn write(self, target: &str, name: &str) {
        write(target, name, &self.0);
    }
}

fn calls(target: &str, prefix: &str, setup: impl Fn(Seq) -> Seq) {
    setup(Seq::new())
        .start()
        .steps(5)
        .get()
        .write(target, &format!("{prefix}run"));
    setup(Seq::new())
        .start()
        .steps(3)
        .save_restore()
        .steps(2)
        .get()
        .op(&[18]) // fmi2Terminate
        .op(&[17]) // fmi2Reset
        .start()
        .steps(2)
        .op(&[19, 1]) // fmi2FreeInstance, instantiate again
        .start()
        .steps(1)
        .write(target, &format!("{prefix}save_restore_reset"));
    // Every call in the Instantiated state.
    let mut s = setup(Seq::new());
    for op in 3..22 {
        s = s.op(&[op]);
    }
    s.write(target, &format!("{prefix}all_calls_instantiated"));
}

fn main() {
    for law in 0..5 {
        for plumbing in 0..2 {
            let ints = [("law", law), ("plumbing", plumbing)];
            let name = format!("law{law}_plumbing{plumbing}");
            let whole = (law, plumbing) == (0, 1);
            state::<ControllerFmu>("controller_state", &name, &ints, false, 20, whole);
        }
    }
    state::<ControllerFmu>("controller_state", "initializing", &[], false, 0, true);
    let aero = [("model", 0), ("aero", 1)];
    state::<PlantFmu>("plant_state", "physics", &[("model", 0)], false, 10, true);
    state::<PlantFmu>("plant_state", "cycle_averaged", &aero, false, 10, false);
    state::<PlantFmu>("plant_state", "identified", &[("model", 1)], true, 10, true);
    state::<PlantFmu>("plant_state", "initializing", &[], false, 0, true);

    let (law, plumbing) = (
        index::<ControllerFmu>("law"),
        index::<ControllerFmu>("plumbing"),
    );
    calls("controller_calls", "", |s| s);
    for k in 0..5 {
        Seq::new()
            .int(law, k)
            .int(plumbing, k % 2)
            .start()
            .steps(20)
            .save_restore()
            .steps(5)
            .write("controller_calls", &format!("law{k}"));
    }
    let (model, file) = (index::<PlantFmu>("model"), index::<PlantFmu>("model_file"));
    calls("plant_calls", "physics_", |s| s);
    calls("plant_calls", "identified_", |s| {
        s.int(model, 1).string(file, 1)
    });
    Seq::new()
        .int(model, 1)
        .string(file, 1)
        .start()
        .steps(10)
        .save_restore()
        .steps(3)
        .write("plant_calls", "identified_long");

    let config = Config::default();
    let text = toml::to_string(&config).unwrap();
    write("identify_config", "defaults.toml", text.as_bytes());
    check_written_seeds();
}

/// The hand-written seeds are real inputs: every one is accepted as it is.
fn check_written_seeds() {
    let each = |target: &str, check: &dyn Fn(&Path) -> Result<(), String>| {
        for entry in std::fs::read_dir(fwmav_fuzz::files::seeds(target)).unwrap() {
            let path = entry.unwrap().path();
            check(&path).unwrap_or_else(|e| panic!("seed {}: {e}", path.display()));
        }
    };
    let (plant, controller) = (describe::<PlantFmu>(), describe::<ControllerFmu>());
    let base = fwmav_fuzz::files::seeds("reference_csv");
    each("sweep_spec", &|p| {
        let text = std::fs::read_to_string(p).unwrap();
        Spec::parse(&text, base.clone(), plant, controller)
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    each("reference_csv", &|p| {
        ReferenceSource::from_csv(p)
            .map(|_| ())
            .map_err(|e| e.to_string())
    });
    each("identify_config", &|p| {
        Config::load(p).map(|_| ()).map_err(|e| e.to_string())
    });
}
