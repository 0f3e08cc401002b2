//! The FMUs this project ships, and how each is built.

use fmi2_export::{Description, Model};
use std::path::PathBuf;

pub struct FmuSpec {
    pub description: Description,
    /// `cargo build` arguments selecting the shared object.
    pub cargo_args: &'static [&'static str],
    /// Built as a cargo example (the layer's test FMU), for linux64 only.
    pub example: bool,
    /// Files packaged under resources/: (name in the archive, path in the workspace).
    pub resources: Vec<(&'static str, PathBuf)>,
}

impl FmuSpec {
    /// The Linux shared object the host's `cargo build --release` writes.
    pub fn host_binary(&self) -> PathBuf {
        let release = crate::cross::target_dir().join("release");
        let dir = if self.example {
            release.join("examples")
        } else {
            release
        };
        dir.join(
            crate::platform::Platform::Linux64.cargo_file_name(self.description.model_identifier()),
        )
    }
}

fn spec<M: Model>(cargo_args: &'static [&'static str], example: bool) -> FmuSpec {
    FmuSpec {
        description: Description::new(M::info()).expect("the variable tables are checked by tests"),
        cargo_args,
        example,
        resources: Vec::new(),
    }
}

/// The shipped FMUs by their part in the loop.
pub struct Shipped {
    pub plant: FmuSpec,
    pub controller: FmuSpec,
}

pub fn plant_and_controller() -> Shipped {
    Shipped {
        plant: FmuSpec {
            resources: vec![(
                fmu_plant::DEFAULT_MODEL_FILE,
                crate::identify::installed_model_path(),
            )],
            ..spec::<fmu_plant::PlantFmu>(&["-p", "fmu-plant-binary"], false)
        },
        controller: spec::<fmu_controller::ControllerFmu>(&["-p", "fmu-controller-binary"], false),
    }
}

/// The shipped FMUs, the plant first.
pub fn shipped() -> Vec<FmuSpec> {
    let Shipped { plant, controller } = plant_and_controller();
    vec![plant, controller]
}

/// The layer's test FMU (not shipped).
pub fn trivial() -> FmuSpec {
    spec::<fmi2_export::trivial::Trivial>(&["-p", "fmi2-export", "--example", "FWMAVTrivial"], true)
}
