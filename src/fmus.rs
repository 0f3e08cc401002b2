//! The FMUs this project ships, and how each is built.

use fmi2_export::{Description, Model};

pub struct FmuSpec {
    pub description: Description,
    /// `cargo build` arguments selecting the shared object.
    pub cargo_args: &'static [&'static str],
    /// The shared object, relative to the release target directory.
    pub artifact: String,
    /// Files packaged under resources/: (name in the archive, path in the workspace).
    pub resources: Vec<(&'static str, std::path::PathBuf)>,
}

fn spec<M: Model>(cargo_args: &'static [&'static str], example: bool) -> FmuSpec {
    let description =
        Description::new(M::info()).expect("the variable tables are checked by tests");
    let file = format!("lib{}.so", description.model_identifier());
    FmuSpec {
        artifact: if example {
            format!("examples/{file}")
        } else {
            file
        },
        description,
        cargo_args,
        resources: Vec::new(),
    }
}

/// The shipped FMUs.
pub fn shipped() -> Vec<FmuSpec> {
    vec![
        FmuSpec {
            resources: vec![(
                fmu_plant::DEFAULT_MODEL_FILE,
                crate::identify::installed_model_path(),
            )],
            ..spec::<fmu_plant::PlantFmu>(&["-p", "fmu-plant-binary"], false)
        },
        spec::<fmu_controller::ControllerFmu>(&["-p", "fmu-controller-binary"], false),
    ]
}

/// The layer's test FMU (not shipped).
pub fn trivial() -> FmuSpec {
    spec::<fmi2_export::trivial::Trivial>(&["-p", "fmi2-export", "--example", "FWMAVTrivial"], true)
}
