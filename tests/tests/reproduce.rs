//! `agon reproduce` (issue 10): every experiment row from the shipped designs, each
//! figure asserted within the band its row states (docs/experiments.md), and every row
//! coming out as expected (a claim that holds, or a difference the row explains).

use agon_design::reproduce::reproduce;
use agon_verify::ReproRow;

fn rows() -> Vec<ReproRow> {
    reproduce(&|_| {}).unwrap()
}

fn find<'a>(rows: &'a [ReproRow], id: &str, claim: &str) -> &'a ReproRow {
    rows.iter()
        .find(|r| r.id == id && r.claim.contains(claim))
        .unwrap_or_else(|| panic!("no row {id} \"{claim}\" in {rows:#?}"))
}

#[test]
fn every_row_comes_out_as_expected() {
    let rows = rows();
    for r in &rows {
        assert!(r.as_expected(), "{r:#?}");
        assert!(!r.ours.is_empty() && !r.paper.is_empty() && !r.design.is_empty());
        // A row expected not to hold says why.
        assert!(r.expected || !r.note.is_empty(), "{r:#?}");
    }
    // Y1 (docs/experiments.md): converged (radial error < 0.1 mm) from 60 ms on, on the
    // thesis's bias design and on agon's QP design; voltages below 24 V.
    assert!(find(&rows, "Y1", "radial error below 0.1 mm").holds);
    assert!(find(&rows, "Y1", "voltage below 24 V").holds);
    // The bias method's negative torque at the start from the centre is the finding;
    // the QP allocation keeps every torque positive on the same start.
    let bias = find(&rows, "Y1", "bias allocation");
    assert!(!bias.holds && !bias.expected);
    assert!(bias.ours.contains("negative from 0"), "{}", bias.ours);
    assert!(find(&rows, "Y1", "bounded QP").holds);
    // Y2: 4 cm within 0.1 mm; Y4: PD+ within a factor 2 of computed torque.
    assert!(find(&rows, "Y2", "radius").holds);
    assert!(find(&rows, "Y4", "PD+").holds);
    // Y12: wn = 125.6 rad/s with zeta = 0.707 is a Butterworth pair: -3 dB at wn,
    // 19.99 Hz.
    assert!(find(&rows, "Y12", "bandwidth").ours.starts_with("19.99 Hz"));
    assert!(find(&rows, "Y13", "10 mm").holds);
}
