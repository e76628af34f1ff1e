use std::sync::Arc;
use agon_plant::chain::{ta81_arm, Ta81TaskMap};
use agon_plant::{ChainOutput, OutputMap};
use agon_synth::{TaskDamping, TaskPd};
use agon_verify::*;
use nalgebra::{DMatrix, DVector};

fn diag(v: &[f64]) -> DMatrix<f64> { DMatrix::from_diagonal(&DVector::from_column_slice(v)) }

#[test]
fn explore() {
    let arm = ta81_arm().unwrap();
    let map = Ta81TaskMap::default();
    let q0 = vec![0.0, -0.3, 1.5, 0.37];
    let mut y0 = DVector::zeros(4);
    map.output(&q0, &mut y0).unwrap();
    println!("y0 = {y0:?}");
    for off in [[0.4, 0.3, 0.2, 0.0], [0.2, 0.15, 0.1, 0.0], [0.3,0.3,0.1,0.0]] {
        let target: Vec<f64> = (0..4).map(|i| y0[i] + off[i]).collect();
        let law = TaskPd::new(Arc::new(map.clone()), diag(&[30.0, 30.0, 30.0, 5.0]), TaskDamping::Task(diag(&[15.0, 20.0, 15.0, 5.0]))).unwrap();
        let mut s = ArmSetup::new(arm.clone(), ArmOutput::Chain(ChainOutput::Ta81(map.clone())), Arc::new(law), ArmReference::SetPoint { y: target.clone() }, q0.clone());
        s.duration = 4.0;
        s.settle_band = 0.01;
        let t = std::time::Instant::now();
        let run = run_arm(&s).unwrap();
        let el = t.elapsed();
        let sm = &run.summary;
        println!("off {off:?} target {target:?} time {el:?}\n reach {:?}\n final y {:?} err {:?} settle {:?} tau_start {} u_start {} taumax {} v {:?} noninc {} inc {}", sm.reach, sm.final_y, sm.final_error, sm.settling_time, sm.tau_start, sm.u_start, sm.tau_max, sm.v_range, sm.v_non_increasing, sm.v_max_increase);
        for k in [0, 500, 1000, 1500, 2000, 2500, 3000, 4000] { let x = &run.samples[k]; println!("  t {:.2} y {:?} q {:?}", x.t, x.y, x.q); }
    }
}
