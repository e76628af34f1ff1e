//! Resolving a model argument (`--model`): a preset name, a URDF file or a design file.

use std::path::Path;

use agon_plant::{ElasticTendonPositioner, NaturalSystem, OutputMap, StiffTendonPositioner};

use agon_plant::{ChainOutput, PlantModel};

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
}

/// The preset names `--model` accepts (those of a design's `preset`).
pub use crate::plant::PRESETS;

/// Loads `arg`: a preset from [`PRESETS`], a `*.toml` design file (its plant), or
/// a `*.urdf` file (output map: the origin of the last link, `(x, y, z)`).
///
/// # Errors
/// A [`DesignError`] naming the argument and what was expected.
pub fn load_model(arg: &str) -> Result<LoadedModel, DesignError> {
    load_plant(arg).map(|plant| from_plant(arg, plant))
}

/// The plant of `arg`, as [`load_model`] reads it.
///
/// # Errors
/// As [`load_model`].
pub fn load_plant(arg: &str) -> Result<PlantModel, DesignError> {
    match arg {
        "thesis-rig" => Ok(PlantModel::TendonStiff(StiffTendonPositioner::thesis_rig())),
        "thesis-rig-elastic" => Ok(PlantModel::TendonElastic(
            ElasticTendonPositioner::thesis_rig(),
        )),
        "ta81-arm" | "planar-2link" => match crate::plant::chain_preset(arg) {
            Ok(Some((chain, output))) => Ok(PlantModel::Chain { chain, output }),
            Ok(None) => Err(unknown_model(arg)),
            Err(source) => Err(DesignError::Plant {
                at: at("--model", "model"),
                context: String::new(),
                source: Box::new(source),
            }),
        },
        _ if arg.ends_with(".urdf") => {
            // Errors name the URDF file and line (PlantError::Urdf), not `--model`.
            let chain = agon_plant::SerialChain::from_urdf_file(Path::new(arg)).map_err(|e| {
                DesignError::at_urdf_line(e).unwrap_or_else(|source| DesignError::Plant {
                    at: at(arg, "URDF"),
                    context: String::new(),
                    source: Box::new(source),
                })
            })?;
            let output = agon_plant::chain::FramePointMap::new(&chain, nalgebra::Vector3::zeros())
                .map_err(|source| DesignError::Plant {
                    at: at(arg, "URDF"),
                    context: String::new(),
                    source: Box::new(source),
                })?;
            Ok(PlantModel::Chain {
                chain,
                output: ChainOutput::Point(output),
            })
        }
        _ if arg.ends_with(".toml") => {
            let design = Design::from_file(Path::new(arg))?;
            Ok(design.setup.plant)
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
        },
        PlantModel::TendonElastic(p) => LoadedModel {
            name: name.into(),
            system: Box::new(p.clone()),
            output: Box::new(p),
        },
        PlantModel::Chain { chain, output } => LoadedModel {
            name: name.into(),
            system: Box::new(chain),
            output: Box::new(output),
        },
    }
}
