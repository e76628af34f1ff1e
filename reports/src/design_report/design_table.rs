//! The table of the design: plant, law and gains, allocation, bounds, motor,
//! reference, initial state and integrator.

use agon_plant::PlantModel;
use agon_synth::Reference;

use super::Design;
use crate::error::ReportError;
use crate::table::{Cell, Table};

/// The link table of a chain: per joint its kind, axis, placement and the mass,
/// centre of mass and principal-axes inertia diagonal of the link it carries.
pub(super) fn link_table(chain: &agon_plant::SerialChain) -> Result<Table, ReportError> {
    let v3 = |v: &nalgebra::Vector3<f64>| format!("({}, {}, {})", v.x, v.y, v.z);
    let rows = chain
        .joints()
        .iter()
        .zip(chain.links())
        .map(|(j, l)| {
            vec![
                Cell::from(j.name.as_str()),
                Cell::from(match j.kind {
                    agon_plant::chain::JointKind::Revolute => "revolute [rad]",
                    agon_plant::chain::JointKind::Prismatic => "prismatic [m]",
                }),
                Cell::Text(v3(&j.axis)),
                Cell::Text(v3(&j.translation)),
                Cell::from(l.name.as_str()),
                Cell::from(l.mass),
                Cell::Text(v3(&l.com)),
                Cell::Text(format!(
                    "({}, {}, {})",
                    l.inertia[(0, 0)],
                    l.inertia[(1, 1)],
                    l.inertia[(2, 2)]
                )),
            ]
        })
        .collect();
    Table::from_rows(
        "Links",
        [
            "joint",
            "kind",
            "axis",
            "origin in parent [m]",
            "link",
            "mass [kg]",
            "centre of mass [m]",
            "inertia diagonal [kg m^2]",
        ],
        rows,
    )
}

/// The table of a chain design: plant, law and gains, start, reference, integrator.
pub(super) fn arm_table(arm: &agon_design::plan::ArmPlan) -> Result<Table, ReportError> {
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    let mut push = |k: &str, v: String| rows.push(vec![Cell::from(k), Cell::Text(v)]);
    push(
        "plant",
        format!("serial chain, {} joints", arm.chain.joints().len()),
    );
    push("law", format!("{:?}", arm.law));
    push("gains", format!("{:?}", arm.gains));
    if let Some(d) = &arm.diagonal {
        push("diagonal gains", format!("{d:?}"));
    }
    push("reference", format!("{:?}", arm.reference));
    push(
        "initial state",
        format!("q0 = {:?}, qd0 = {:?}", arm.q0, arm.qd0),
    );
    push(
        "integrator",
        format!(
            "{:?}, {:?}, output every {} s, {} s",
            arm.integrator, arm.control, arm.output_step, arm.duration
        ),
    );
    Table::from_rows("Design", ["item", "value"], rows)
}

pub(super) fn design_table(design: &Design) -> Result<Table, ReportError> {
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    let mut push = |k: &str, v: String| rows.push(vec![Cell::from(k), Cell::Text(v)]);
    match &design.setup.plant {
        PlantModel::TendonStiff(p) => {
            push("plant", format!("stiff tendons, {} tendons", p.n_tendons()));
            let pts: Vec<String> = p
                .geometry
                .passage_points()
                .iter()
                .map(|v| format!("({}, {})", v.x, v.y))
                .collect();
            push("passage points [m]", pts.join(", "));
            push("workpiece mass m [kg]", p.params.mass.to_string());
            push("pulley radius r [m]", p.params.pulley_radius.to_string());
            push(
                "rotor inertia J [kg m^2]",
                p.params.rotor_inertia.to_string(),
            );
            push(
                "pulley Coulomb friction alpha [N]",
                p.params.coulomb_friction.to_string(),
            );
        }
        PlantModel::TendonElastic(p) => {
            push(
                "plant",
                format!(
                    "elastic tendons, {} tendons, k = {} N/m",
                    p.n_tendons(),
                    p.stiffness
                ),
            );
        }
        other => push("plant", format!("{other:?}")),
    }
    let c = &design.setup.controller;
    // The law describes itself: its name and equation, then its gains.
    let law = c
        .law
        .build(
            design.setup.plant.system(),
            &c.gains,
            &design.setup.reference,
        )
        .map_err(|source| ReportError::Synth {
            context: format!("invalid design {}: controller.law", design.source),
            source,
        })?;
    push("law", law.label());
    for (item, value) in law.gain_rows() {
        push(&item, value);
    }
    push(
        "allocation",
        match c.allocation {
            agon_synth::AllocationKind::Bias { bias_torque } => format!(
                "bias: T = B^+ w + (I - B^+ B) N, N = {bias_torque} N m [Y97 (3.6)]; bounds are reported, never clipped"
            ),
            other => format!("{other:?}"),
        },
    );
    push(
        "torque bounds [N m]",
        format!("[{}, {}]", c.torque_bounds[0], c.torque_bounds[1]),
    );
    push(
        "motor",
        format!(
            "R = {} ohm, k_t = {} N m/A, k_e = {} V s/rad, limit {} V",
            design.setup.motor.resistance,
            design.setup.motor.torque_constant,
            design.setup.motor.back_emf_constant,
            design.setup.motor.voltage_limit
        ),
    );
    if let Reference::Circle {
        center,
        radius,
        omega,
        phase,
    } = &design.setup.reference
    {
        push(
            "reference",
            format!(
                "circle centre ({}, {}) m, radius {radius} m, {omega} rad/s, phase {phase} rad",
                center[0], center[1]
            ),
        );
    }
    push(
        "initial state",
        format!(
            "q0 = {:?} m, qd0 = {:?} m/s",
            design.setup.q0, design.setup.qd0
        ),
    );
    push(
        "integrator",
        format!(
            "{:?}, output every {} s, {} s",
            design.setup.simulation.integrator,
            design.setup.simulation.output_step,
            design.setup.simulation.duration
        ),
    );
    Table::from_rows("Design", ["item", "value"], rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The design table asks the law for its rows; for both registered laws they
    /// are the rows the table printed before the law trait (byte for byte).
    #[test]
    fn the_design_table_prints_each_laws_label_and_gains() {
        let base = Design::thesis_rig().unwrap();
        let gains =
            "kp = 15775.360000 1/s^2, kv = 177.598400 1/s (wn = 125.6000 rad/s, zeta = 0.7070)";
        for (key, label) in [
            ("computed-torque", "computed torque [Y97 (3.3)]"),
            ("pd-plus", "PD+ with K = M(q0) k [Y97 (3.14), (3.17)]"),
        ] {
            let mut d = base.clone();
            d.setup.controller.law = agon_synth::LawKind::from_key(key).unwrap();
            let t = design_table(&d).unwrap();
            let row = |item: &str| {
                t.rows()
                    .iter()
                    .find(|r| matches!(&r[0], Cell::Text(s) if s == item))
                    .map(|r| r[1].clone())
            };
            assert_eq!(row("law"), Some(Cell::Text(label.into())), "{key}");
            assert_eq!(row("gains"), Some(Cell::Text(gains.into())), "{key}");
        }
    }
}
