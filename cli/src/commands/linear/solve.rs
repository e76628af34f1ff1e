//! One solve of a linear synthesis command on the problem's matrices: the keys each
//! solver needs or forbids, the library call and its JSON result.

use faer::Mat;
use serde_json::{json, Value};

use super::output::{poles_json, rows};
use super::placed::{cross_named, forbid, need, synth_error};
use super::problem::Matrices;
use super::status::{place_status, riccati_status};
use super::Solver;
use crate::commands::input::JsonFile;

/// One solve: the JSON result and whether its status is ok.
pub(super) fn solve_once(
    solver: Solver,
    m: &Matrices,
    input: &JsonFile,
) -> anyhow::Result<(Value, bool)> {
    use agon_synth::riccati::{care, care_g, dare, dare_g, RiccatiOptions, RiccatiStatus};
    let a = m.a.as_ref();
    let opts = RiccatiOptions {
        s: m.s.as_ref().map(|s| s.as_ref()),
        ..RiccatiOptions::default()
    };
    let riccati_json = |sol: &agon_synth::riccati::RiccatiSolution| {
        let (word, detail) = riccati_status(&sol.status);
        json!({
            "X": rows(&sol.x),
            "K": rows(&sol.k),
            "closed_loop_poles": poles_json(&sol.closed_loop_poles),
            "residual": sol.residual,
            "status": word,
            "status_detail": detail,
            "symmetry_error": sol.symmetry_error,
            "spectral_abscissa": sol.spectral_abscissa,
            "condition_estimate": sol.condition_estimate,
            "iterations": sol.iterations,
            "refinement_steps": sol.refinement_steps,
        })
    };
    let fail = |e: agon_synth::SynthError| synth_error(input, "A", &e);
    match solver {
        Solver::Care | Solver::Dare => {
            let name = if solver == Solver::Care {
                "care"
            } else {
                "dare"
            };
            forbid(
                input,
                name,
                &[
                    ("E", m.e.is_some()),
                    ("C", m.c.is_some()),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let q = need(input, "Q", "the state weight Q (n x n)", &m.q)?.as_ref();
            let sol = if let Some(g) = &m.g {
                forbid(
                    input,
                    "the G form",
                    &[
                        ("B", m.b.is_some()),
                        ("R", m.r.is_some()),
                        (m.cross_key, m.s.is_some()),
                    ],
                )?;
                if solver == Solver::Care {
                    care_g(a, g.as_ref(), q, &opts)
                } else {
                    dare_g(a, g.as_ref(), q, &opts)
                }
            } else {
                let b = need(input, "B", "the input matrix B (n x m), or G", &m.b)?.as_ref();
                let r = need(input, "R", "the input weight R (m x m)", &m.r)?.as_ref();
                if solver == Solver::Care {
                    care(a, b, q, r, &opts)
                } else {
                    dare(a, b, q, r, &opts)
                }
            }
            .map_err(fail)?;
            Ok((riccati_json(&sol), sol.status == RiccatiStatus::Ok))
        }
        Solver::Lqr | Solver::Dlqr => {
            let name = if solver == Solver::Lqr { "lqr" } else { "dlqr" };
            forbid(
                input,
                name,
                &[
                    ("E", m.e.is_some()),
                    ("G", m.g.is_some()),
                    ("C", m.c.is_some()),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let b = need(input, "B", "the input matrix B (n x m)", &m.b)?.as_ref();
            let q = need(input, "Q", "the state weight Q (n x n)", &m.q)?.as_ref();
            let r = need(input, "R", "the input weight R (m x m)", &m.r)?.as_ref();
            let s = m.s.as_ref().map(|s| s.as_ref());
            let sol = if solver == Solver::Lqr {
                agon_synth::lqr(a, b, q, r, s)
            } else {
                agon_synth::dlqr(a, b, q, r, s)
            }
            .map_err(|e| cross_named(input, m.cross_key, "S", &e))?;
            let (word, detail) = riccati_status(&sol.status);
            let v = json!({
                "K": rows(&sol.k),
                "X": rows(&sol.x),
                "closed_loop_poles": poles_json(&sol.poles),
                "residual": sol.residual,
                "status": word,
                "status_detail": detail,
            });
            Ok((v, sol.status == RiccatiStatus::Ok))
        }
        Solver::Lqe | Solver::Dlqe => {
            let name = if solver == Solver::Lqe { "lqe" } else { "dlqe" };
            forbid(
                input,
                name,
                &[
                    ("B", m.b.is_some()),
                    ("S", m.s.is_some() && m.cross_key == "S"),
                    ("poles", !m.poles.is_empty()),
                ],
            )?;
            let c = need(input, "C", "the measurement matrix C (p x n)", &m.c)?.as_ref();
            let q = need(input, "Q", "the process noise covariance Q", &m.q)?.as_ref();
            let r = need(
                input,
                "R",
                "the measurement noise covariance R (p x p)",
                &m.r,
            )?
            .as_ref();
            if m.g.is_some() && m.e.is_some() {
                return Err(input.error(
                    "E",
                    "give the noise input matrix as \"G\" or \"E\", not both",
                ));
            }
            let eye = Mat::<f64>::identity(a.nrows(), a.nrows());
            let g = m.g.as_ref().or(m.e.as_ref()).unwrap_or(&eye).as_ref();
            let nn = m.s.as_ref().map(|s| s.as_ref());
            let sol = if solver == Solver::Lqe {
                agon_synth::lqe(a, g, c, q, r, nn)
            } else {
                agon_synth::dlqe(a, g, c, q, r, nn)
            }
            .map_err(fail)?;
            let (word, detail) = riccati_status(&sol.status);
            let v = json!({
                "L": rows(&sol.l),
                "K": rows(&sol.l),
                "X": rows(&sol.p),
                "P": rows(&sol.p),
                "closed_loop_poles": poles_json(&sol.poles),
                "residual": sol.residual,
                "status": word,
                "status_detail": detail,
            });
            Ok((v, sol.status == RiccatiStatus::Ok))
        }
        Solver::Place => {
            forbid(
                input,
                "place",
                &[
                    ("C", m.c.is_some()),
                    ("Q", m.q.is_some()),
                    ("R", m.r.is_some()),
                    (m.cross_key, m.s.is_some()),
                    ("G", m.g.is_some()),
                    ("E", m.e.is_some()),
                ],
            )?;
            let b = need(input, "B", "the input matrix B (n x m)", &m.b)?.as_ref();
            if m.poles.is_empty() {
                anyhow::bail!(
                    "{}: key \"poles\" missing: expected n poles, numbers or [re, im] pairs",
                    input.name
                );
            }
            let sol = agon_synth::place::place(a, b, &m.poles)
                .map_err(|e| synth_error(input, "poles", &e))?;
            let ok = sol.status == agon_synth::PlaceStatus::Placed;
            let (word, detail) = place_status(&sol.status);
            let v = json!({
                "K": rows(&sol.k),
                "closed_loop_poles": poles_json(&sol.achieved_poles),
                "pole_error": sol.max_pole_error,
                "pole_tolerance": sol.pole_tolerance,
                "method": sol.method,
                "iterations": sol.iterations,
                "eigenvector_condition": sol.eigenvector_condition,
                "status": word,
                "status_detail": detail,
            });
            Ok((v, ok))
        }
    }
}
