//! The shipped design files, compiled in: `agon init --preset NAME` writes one to start
//! from, and `agon reproduce` runs the experiment rows from them.

/// `(name, file text)` of every shipped design under `designs/`, by preset name (the
/// file name without `.toml`).
pub const DESIGN_PRESETS: &[(&str, &str)] = &[
    ("thesis-rig", crate::design::THESIS_RIG_TOML),
    (
        "y1-thesis-bias",
        include_str!("../../designs/y1-thesis-bias.toml"),
    ),
    (
        "y1-computed-torque",
        include_str!("../../designs/y1-computed-torque.toml"),
    ),
    (
        "y2-mass-error",
        include_str!("../../designs/y2-mass-error.toml"),
    ),
    ("y4-pd-plus", include_str!("../../designs/y4-pd-plus.toml")),
    ("y13-step", include_str!("../../designs/y13-step.toml")),
    (
        "y3-friction",
        include_str!("../../designs/y3-friction.toml"),
    ),
    (
        "y5-composite",
        include_str!("../../designs/y5-composite.toml"),
    ),
    (
        "y6-sliding-mode",
        include_str!("../../designs/y6-sliding-mode.toml"),
    ),
    (
        "y7-observer",
        include_str!("../../designs/y7-observer.toml"),
    ),
    (
        "y7-observer-lmi",
        include_str!("../../designs/y7-observer-lmi.toml"),
    ),
    (
        "y8-decentralized",
        include_str!("../../designs/y8-decentralized.toml"),
    ),
    (
        "y9-decentralized-4cm",
        include_str!("../../designs/y9-decentralized-4cm.toml"),
    ),
    (
        "y10-observer-velocity",
        include_str!("../../designs/y10-observer-velocity.toml"),
    ),
    ("t1-task-pd", include_str!("../../designs/t1-task-pd.toml")),
    (
        "t1-task-pd-reachable",
        include_str!("../../designs/t1-task-pd-reachable.toml"),
    ),
    (
        "t2-task-path",
        include_str!("../../designs/t2-task-path.toml"),
    ),
    ("t3-crank", include_str!("../../designs/t3-crank.toml")),
    (
        "zoo-ta81-task-pd",
        include_str!("../../designs/zoo-ta81-task-pd.toml"),
    ),
    (
        "ur5-task-pd",
        include_str!("../../designs/ur5-task-pd.toml"),
    ),
];

/// The folder the shipped designs come from (`designs/` of the source tree). A shipped
/// design that names a file (`zoo-ta81-task-pd`'s `urdf = "../models/ta81.urdf"`)
/// resolves it from here, as it would when read from `designs/`; a binary run away
/// from its source tree reports that file missing.
pub const SHIPPED_DESIGNS_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../designs");

/// The text of the shipped design `name`, if there is one.
pub fn design_preset(name: &str) -> Option<&'static str> {
    DESIGN_PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// The preset names, for an error message.
pub fn design_preset_names() -> String {
    DESIGN_PRESETS
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_design_is_valid_and_compiled_in() {
        for (name, text) in DESIGN_PRESETS {
            crate::Design::from_toml_str(text, name, std::path::Path::new(SHIPPED_DESIGNS_DIR))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        // Every file under designs/ is a preset (and so is checked here).
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../designs");
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "toml") {
                let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
                assert!(
                    design_preset(&stem).is_some(),
                    "designs/{stem}.toml is not in DESIGN_PRESETS"
                );
                assert_eq!(
                    design_preset(&stem).unwrap(),
                    std::fs::read_to_string(&p).unwrap()
                );
            }
        }
    }
}
