//! Times the thesis observer's LMI design (docs/models.md 4.6): one feasibility solve at a
//! given decay rate, then the decay-rate bisection. `cargo run --release -p agon-synth
//! --example thesis_observer [ALPHA] [feasibility|min-gain] [GRID]` (GRID 0: the
//! polytope's vertices; `AGON_P_MIN` sets `p_min`).

use std::time::Instant;

use agon_plant::ElasticTendonPositioner;
use agon_synth::dense::to_faer;
use agon_synth::elastic::{ElasticLpv, LpvPolytope, WorkspaceRegion};
use agon_synth::lmi::{observer_quadratic_stabilization, ObserverLmiOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let alpha: f64 = std::env::args().nth(1).map_or(Ok(1.0), |a| a.parse())?;
    let lpv = ElasticLpv::new(&ElasticTendonPositioner::thesis_rig());
    let poly = LpvPolytope::new(&lpv, &WorkspaceRegion::diamond(0.06)?)?;
    let grid: usize = std::env::args().nth(3).map_or(Ok(0), |a| a.parse())?;
    let vertices: Vec<_> = if grid == 0 {
        poly.vertex_matrices().iter().map(to_faer).collect()
    } else {
        poly.region()
            .grid(grid)
            .iter()
            .map(|q| lpv.f(q).map(|f| to_faer(&f)))
            .collect::<Result<_, _>>()?
    };
    println!("{} LMI points", vertices.len());
    let h = to_faer(&lpv.h());
    let objective = match std::env::args().nth(2).as_deref() {
        Some("feasibility") => agon_synth::lmi::GainObjective::Feasibility,
        _ => agon_synth::lmi::GainObjective::MinGain,
    };
    // AGON_P_MIN: the normalization p_min I <= P <= I (default 1e-6).
    let p_min: f64 = std::env::var("AGON_P_MIN").map_or(Ok(1e-6), |v| v.parse())?;
    let opts = ObserverLmiOptions {
        alpha,
        objective,
        p_min,
        ..Default::default()
    };
    let t = Instant::now();
    let d = observer_quadratic_stabilization(&vertices, h.as_ref(), &opts)?;
    println!(
        "alpha {alpha}: status {:?}, certified {}, {} iterations, {:.3} s",
        d.status,
        d.certified,
        d.iterations,
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
