//! `agon reproduce`: every experiment row of docs/experiments.md from the shipped
//! designs (compiled in, [`crate::DESIGN_PRESETS`]), the paper's claim beside ours.

use std::path::Path;

use agon_verify::reproduce::{
    decentralized_rows, k1_row, k2_row, t1_rows, t2_row, t3_row, y11_row, y12_row, y13_row,
    y1_rows, y2_row, y3_row, y4_row, y5_y6_rows, y7_row,
};
use agon_verify::{check_run, run_closed_loop, ClosedLoopRun, LoopCheck, ReproRow};

use crate::design::Design;
use crate::error::DesignError;
use crate::presets::design_preset;

/// Why a row could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// A row names a design that is not compiled in (a bug: the presets are tested).
    #[error("shipped design {0} is not compiled in")]
    Missing(String),
    /// A shipped design does not load (a bug: the presets are tested).
    #[error("shipped design {name}: {source}")]
    Design {
        /// Its preset name.
        name: String,
        /// The error.
        #[source]
        source: Box<DesignError>,
    },
    /// A shipped design runs another plan than its row needs (a bug: tested).
    #[error("shipped design {0} is not the kind of design its row needs")]
    Kind(String),
    /// A run failed.
    #[error("shipped design {name}: {source}")]
    Run {
        /// Its preset name.
        name: String,
        /// The error.
        #[source]
        source: Box<agon_verify::VerifyError>,
    },
}

/// A shipped design by preset name.
///
/// # Errors
/// [`ReproduceError::Design`] if it is missing or does not load.
pub fn shipped(name: &str) -> Result<Design, ReproduceError> {
    let text = design_preset(name).ok_or_else(|| ReproduceError::Missing(name.into()))?;
    let dir = Path::new(crate::presets::SHIPPED_DESIGNS_DIR);
    Design::from_toml_str(text, &format!("designs/{name}.toml"), dir).map_err(|e| {
        ReproduceError::Design {
            name: name.into(),
            source: Box::new(e),
        }
    })
}

/// Runs a shipped stiff-rig design and checks its run (the Y1 settling band).
fn run(name: &str) -> Result<(ClosedLoopRun, LoopCheck, Design), ReproduceError> {
    let d = shipped(name)?;
    let r = run_closed_loop(&d.setup).map_err(|e| ReproduceError::Run {
        name: name.into(),
        source: Box::new(e),
    })?;
    let c = check_run(&r, agon_verify::experiments::Y1_SETTLE_BAND);
    Ok((r, c, d))
}

fn run_err(name: &str) -> impl Fn(agon_verify::VerifyError) -> ReproduceError + '_ {
    move |e| ReproduceError::Run {
        name: name.into(),
        source: Box::new(e),
    }
}

fn elastic(name: &str) -> Result<agon_verify::ElasticRun, ReproduceError> {
    match shipped(name)?.plan {
        crate::Plan::Elastic(s) => agon_verify::run_elastic(&s).map_err(run_err(name)),
        _ => Err(ReproduceError::Kind(name.into())),
    }
}

fn decentralized(name: &str) -> Result<agon_verify::DecentralizedRun, ReproduceError> {
    match shipped(name)?.plan {
        crate::Plan::Decentralized(s) => agon_verify::run_decentralized(&s).map_err(run_err(name)),
        _ => Err(ReproduceError::Kind(name.into())),
    }
}

fn arm(name: &str) -> Result<(agon_verify::ArmRun, crate::plan::ArmPlan), ReproduceError> {
    match shipped(name)?.plan {
        crate::Plan::Arm(p) => {
            let setup = p.setup().map_err(run_err(name))?;
            Ok((agon_verify::run_arm(&setup).map_err(run_err(name))?, *p))
        }
        _ => Err(ReproduceError::Kind(name.into())),
    }
}

/// Every row, in the order of docs/experiments.md; `progress` is called with each
/// experiment id as it starts.
///
/// # Errors
/// A shipped design that does not load or run.
pub fn reproduce(progress: &dyn Fn(&str)) -> Result<Vec<ReproRow>, ReproduceError> {
    let mut rows = Vec::new();
    progress("Y1");
    let (rb, cb, _) = run("y1-thesis-bias")?;
    let (rq, cq, y1) = run("y1-computed-torque")?;
    rows.extend(y1_rows((&rb, &cb), (&rq, &cq)));
    progress("Y2");
    let (_, c2, _) = run("y2-mass-error")?;
    rows.push(y2_row(&c2));
    progress("Y3");
    let y3 = shipped("y3-friction")?;
    let friction = run_closed_loop(&y3.setup).map_err(run_err("y3-friction"))?;
    let mut clean = y3.setup.clone();
    if let agon_plant::PlantModel::TendonStiff(p) = &mut clean.plant {
        p.params.coulomb_friction = 0.0;
    }
    let clean = run_closed_loop(&clean).map_err(run_err("y3-friction"))?;
    let filter = agon_synth::VelocityFilter::unit_gain(1000.0)
        .map_err(|e| run_err("y3-friction")(e.into()))?;
    let filtered = agon_verify::run_closed_loop_filtered(&y3.setup, &filter)
        .map_err(run_err("y3-friction"))?;
    rows.push(y3_row(&clean, &friction, &filtered));
    progress("Y4");
    let (_, c4, _) = run("y4-pd-plus")?;
    rows.push(y4_row(&c4, &cq));
    progress("Y5-Y7");
    let (y5, y6, y7) = (
        elastic("y5-composite")?,
        elastic("y6-sliding-mode")?,
        elastic("y7-observer")?,
    );
    rows.extend(y5_y6_rows(&y5, &y6));
    rows.push(y7_row(&y6, &y7));
    progress("Y8-Y11");
    let (y8, y9, y10) = (
        decentralized("y8-decentralized")?,
        decentralized("y9-decentralized-4cm")?,
        decentralized("y10-observer-velocity")?,
    );
    rows.extend(decentralized_rows(&y8, &y9, &y10));
    rows.push(y11_row(&y8.certificate));
    progress("Y12");
    let g = &y1.setup.controller.gains;
    rows.push(y12_row(g.kp, g.kv));
    progress("Y13");
    let (_, c13, _) = run("y13-step")?;
    rows.push(y13_row(&c13));
    progress("T1-T3");
    let (t1, _) = arm("t1-task-pd")?;
    let (t1r, _) = arm("t1-task-pd-reachable")?;
    rows.extend(t1_rows(&t1, &t1r));
    let (t2, p2) = arm("t2-task-path")?;
    let path_end = match &p2.reference {
        agon_verify::ArmReference::Path { duration, .. } => *duration,
        _ => 0.0,
    };
    rows.push(t2_row(&t1r, &t2, path_end));
    let (t3_all, p3) = arm("t3-crank")?;
    let t3 = |fb| -> Result<agon_verify::ArmRun, ReproduceError> {
        let mut p = p3.clone();
        if let Some(c) = &mut p.crank {
            c.0 = fb;
        }
        let s = p.setup().map_err(run_err("t3-crank"))?;
        agon_verify::run_arm(&s).map_err(run_err("t3-crank"))
    };
    rows.push(t3_row(
        &t3_all,
        &t3(agon_synth::CrankFeedback::Free)?,
        &t3(agon_synth::CrankFeedback::CrankAngleOnly)?,
    ));
    progress("K1-K2");
    rows.push(k1_row(200).map_err(run_err("K1"))?);
    rows.push(k2_row().map_err(run_err("K2"))?);
    rows.sort_by_key(|r| order(&r.id));
    Ok(rows)
}

/// The order of docs/experiments.md: Y1..Y13, then T1..T3, then K1, K2.
fn order(id: &str) -> (u8, u32) {
    let (family, n) = id.split_at(1);
    let f = match family {
        "Y" => 0,
        "T" => 1,
        _ => 2,
    };
    (f, n.parse().unwrap_or(0))
}
