//! Resolving a model argument (`--model`): a preset name, a URDF file or a design file.

use std::path::Path;

use agon_plant::{ElasticTendonPositioner, NaturalSystem, OutputMap, StiffTendonPositioner};

use agon_plant::chain::{UrdfOptions, UrdfWarning};
use agon_plant::{ChainOutput, PlantError, PlantModel};

use crate::design::Design;
use crate::error::{DesignError, Location};

/// A model with its output map, as `agon plant eval` shows it.
#[derive(Debug)]
pub struct LoadedModel {
    /// Display name (preset name or file path).
    pub name: String,
    /// The dynamics.
    pub system: Box<dyn NaturalSystem>,
    /// The output map `y = h(q)`.
    pub output: Box<dyn OutputMap>,
    /// What the URDF loader accepted with a caveat (locked joints, inertias within
    /// tolerance), for the caller to print.
    pub warnings: Vec<UrdfWarning>,
}

/// What a `.urdf` model argument is built with: `--tip LINK` and `--lock JOINT=VALUE`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModelOptions {
    /// The tip link (`--tip`); only for a `.urdf` model.
    pub tip_link: Option<String>,
    /// Locked side joints (`--lock`); only for a `.urdf` model.
    pub locked: Vec<(String, f64)>,
}

/// The preset names `--model` accepts (those of a design's `preset`).
pub use crate::plant::PRESETS;

/// Loads `arg`: a preset from [`PRESETS`], a `*.toml` design file (its plant), or
/// a `*.urdf` file (output map: the origin of the tip link's frame, `(x, y, z)`; the
/// tip is by default the leaf at the end of the path with the most moving joints).
///
/// # Errors
/// A [`DesignError`] naming the argument and what was expected.
pub fn load_model(arg: &str) -> Result<LoadedModel, DesignError> {
    load_model_with(arg, &ModelOptions::default())
}

/// As [`load_model`], with a tip link and locked joints for a `.urdf` model.
///
/// # Errors
/// As [`load_model`]; `--tip`/`--lock` with a model that is not a `.urdf` file; the
/// URDF loader's refusal of the tip or a locked joint, named `--tip` or `--lock`.
pub fn load_model_with(arg: &str, options: &ModelOptions) -> Result<LoadedModel, DesignError> {
    let (plant, warnings) = load_plant_with(arg, options)?;
    let mut m = from_plant(arg, plant);
    m.warnings = warnings;
    Ok(m)
}

/// The plant of `arg`, as [`load_model`] reads it.
///
/// # Errors
/// As [`load_model`].
pub fn load_plant(arg: &str) -> Result<PlantModel, DesignError> {
    load_plant_with(arg, &ModelOptions::default()).map(|(p, _)| p)
}

/// The plant of `arg` and the URDF loader's warnings, as [`load_model_with`] reads it.
///
/// # Errors
/// As [`load_model_with`].
pub fn load_plant_with(
    arg: &str,
    options: &ModelOptions,
) -> Result<(PlantModel, Vec<UrdfWarning>), DesignError> {
    if !arg.ends_with(".urdf") {
        let flag = if options.tip_link.is_some() {
            Some("--tip")
        } else if !options.locked.is_empty() {
            Some("--lock")
        } else {
            None
        };
        if let Some(flag) = flag {
            let hint = if arg.ends_with(".toml") {
                " (for a design file, set tip_link and locked under [plant])"
            } else {
                ""
            };
            return Err(DesignError::Value {
                at: at(flag, arg),
                message: format!("applies to a .urdf model only{hint}"),
            });
        }
    }
    match arg {
        "thesis-rig" => Ok((
            PlantModel::TendonStiff(StiffTendonPositioner::thesis_rig()),
            Vec::new(),
        )),
        "thesis-rig-elastic" => Ok((
            PlantModel::TendonElastic(ElasticTendonPositioner::thesis_rig()),
            Vec::new(),
        )),
        "ta81-arm" | "planar-2link" => match crate::plant::chain_preset(arg) {
            Ok(Some((chain, output))) => Ok((PlantModel::Chain { chain, output }, Vec::new())),
            Ok(None) => Err(unknown_model(arg)),
            Err(source) => Err(DesignError::Plant {
                at: at("--model", "model"),
                context: String::new(),
                source: Box::new(source),
            }),
        },
        _ if arg.ends_with(".urdf") => {
            let opts = UrdfOptions {
                tip_link: options.tip_link.clone(),
                locked: options.locked.clone(),
            };
            // Errors name the URDF file and line (PlantError::Urdf), not `--model`.
            let m = agon_plant::SerialChain::from_urdf_file_with(Path::new(arg), &opts).map_err(
                |e| match e {
                    PlantError::InvalidOptions { what, reason } => DesignError::Value {
                        at: at(if what == "locked" { "--lock" } else { "--tip" }, arg),
                        message: reason,
                    },
                    e => DesignError::at_urdf_line(e, None).unwrap_or_else(|source| {
                        DesignError::Plant {
                            at: at(arg, "URDF"),
                            context: String::new(),
                            source: Box::new(source),
                        }
                    }),
                },
            )?;
            let output =
                m.output_map(nalgebra::Vector3::zeros())
                    .map_err(|source| DesignError::Plant {
                        at: at(arg, "URDF"),
                        context: String::new(),
                        source: Box::new(source),
                    })?;
            Ok((
                PlantModel::Chain {
                    chain: m.chain,
                    output: ChainOutput::Point(output),
                },
                m.warnings,
            ))
        }
        _ if arg.ends_with(".toml") => {
            let design = Design::from_file(Path::new(arg))?;
            Ok((design.setup.plant, design.warnings))
        }
        _ => Err(unknown_model(arg)),
    }
}

/// `--model NAME` that is neither a preset nor a `.urdf`/`.toml` path.
fn unknown_model(arg: &str) -> DesignError {
    DesignError::Value {
        at: at("--model", "model"),
        message: format!(
            "unknown model \"{arg}\": expected one of {} or a path ending in .urdf or .toml",
            PRESETS.join(", ")
        ),
    }
}

fn at(file: &str, key: &str) -> Location {
    Location {
        file: file.into(),
        line: None,
        key: key.into(),
    }
}

fn from_plant(name: &str, plant: PlantModel) -> LoadedModel {
    match plant {
        PlantModel::TendonStiff(p) => LoadedModel {
            name: name.into(),
            system: Box::new(p.clone()),
            output: Box::new(p),
            warnings: Vec::new(),
        },
        PlantModel::TendonElastic(p) => LoadedModel {
            name: name.into(),
            system: Box::new(p.clone()),
            output: Box::new(p),
            warnings: Vec::new(),
        },
        PlantModel::Chain { chain, output } => LoadedModel {
            name: name.into(),
            system: Box::new(chain),
            output: Box::new(output),
            warnings: Vec::new(),
        },
    }
}
