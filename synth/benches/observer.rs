//! The time to synthesize the thesis observer (issue 11), the elastic rig over
//! `|x| + |y| <= 0.06` (docs/models.md 4.6), single-threaded:
//!
//! - `lmi/grid5_decay20`: `design_lmi_observer` with the LMIs on the 5 x 5 grid (13
//!   points) at the fixed decay rate 20 1/s: one Clarabel solve, then the checks (81
//!   polytope vertices, the 121 x 121 check grid);
//! - `lmi/grid5_bisection`: the same with the default decay-rate bisection (what `agon
//!   observer --method lmi` runs);
//! - `riccati/structured`: `elastic_riccati_observer`, the Petersen-Hollot gamma-search
//!   on the structured cover (its 401 x 401 grid bound, the scan, the bisection of the
//!   admissible range and the decay-rate search), then the same checks.
//!
//!     cargo bench -p agon-synth --bench observer
//!
//! Each design's outcome is printed before it is timed. Every group runs flat with a
//! measurement time below ten designs' time, so that each of the 10 samples is one
//! design (criterion then warns that the target time is too short): one bisection takes
//! 13 to 17 s, so the whole run stays under about 5 min.

use std::time::Duration;

use agon_plant::ElasticTendonPositioner;
use agon_synth::elastic::{
    design_lmi_observer, ElasticLpv, RobustObserverOptions, WorkspaceRegion,
};
use agon_synth::robust::{elastic_riccati_observer, ElasticRiccatiOptions};
use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use faer::Par;

fn options(decay: Option<f64>) -> RobustObserverOptions {
    let region = WorkspaceRegion::diamond(0.06).expect("the thesis region");
    let mut o = RobustObserverOptions::new(region);
    o.decay = decay;
    o
}

fn bench_lmi(c: &mut Criterion) {
    faer::set_global_parallelism(Par::Seq);
    let lpv = ElasticLpv::new(&ElasticTendonPositioner::thesis_rig());
    let mut group = c.benchmark_group("lmi");
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.warm_up_time(Duration::from_secs(1));
    for (name, decay, seconds) in [
        ("grid5_decay20", Some(20.0), 6),
        ("grid5_bisection", None, 60),
    ] {
        let o = options(decay);
        let d = design_lmi_observer(&lpv, &o).expect("the thesis design");
        eprintln!(
            "lmi {name}: status {}, decay rate {:?} 1/s (upper {:?}), {} solves, certified {}, \
             min vertex margin {:.3e}, worst grid eigenvalue {:?}",
            d.status.as_str(),
            d.decay_rate,
            d.decay_upper,
            d.solves,
            d.certified,
            d.vertex_margins
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min),
            d.grid.max_certificate_eigenvalue
        );
        group.measurement_time(Duration::from_secs(seconds));
        group.bench_function(name, |b| b.iter(|| design_lmi_observer(&lpv, &o)));
    }
    group.finish();
}

fn bench_riccati(c: &mut Criterion) {
    faer::set_global_parallelism(Par::Seq);
    let model = ElasticTendonPositioner::thesis_rig();
    let o = ElasticRiccatiOptions::default();
    let r = elastic_riccati_observer(&model, &o).expect("the thesis design");
    eprintln!(
        "riccati structured: status {:?}, gamma {:?}, decay rate {:?} 1/s, {} gamma \
         evaluations",
        r.status, r.gamma, r.decay_rate, r.search.dual.evaluations
    );
    let mut group = c.benchmark_group("riccati");
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
    group.bench_function("structured", |b| {
        b.iter(|| elastic_riccati_observer(&model, &o))
    });
    group.finish();
}

criterion_group!(benches, bench_lmi, bench_riccati);
criterion_main!(benches);
