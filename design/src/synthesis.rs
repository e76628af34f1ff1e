//! What a design synthesizes, for the report's synthesis section: its gain tables and
//! pole maps, for every plan. The report layer renders this; nothing here draws.
//!
//! - Laws behind [`agon_synth::ControlLaw`] (stiff rigs, the elastic rig's slow loop on
//!   its stiff limit, serial chains): the PD numbers (`k_p = wn^2`, `k_v = 2 zeta wn`,
//!   [Y97 (3.3)]), the law's own gain rows, and the poles of the plant alone and of the
//!   closed loop linearized about the start `q0` with the reference held there
//!   ([`agon_synth::linearize`]).
//! - The elastic rig: the fast gains and the poles of the frozen boundary layer
//!   ([`agon_synth::elastic::boundary_layer_poles`], docs/models.md 4.4); with an
//!   observer, its gain `L`, the poles of `F(q)` and `F(q) - L H` at the region's
//!   centre, the frozen poles over the region, and the quadratic certificate: the decay
//!   rate the design's own `P` certifies at the parameter polytope's vertices (so on the
//!   whole region, [`agon_synth::elastic::vertex_decay_rate`], docs/models.md 4.6).
//! - Decentralized control: each motor's gains, the disturbance observer's gains and
//!   poles (the roots of `s^3 + k1 s^2 + k2 s - (r/J) k3`, [Y97 (3.37)-(3.39)]) and the
//!   per-motor error matrix with its Lyapunov certificate
//!   ([`agon_synth::decentralized::motor_certificate`], docs/models.md 4.5).

use agon_synth::ControlLaw;
use agon_verify::VerifyError;
use nalgebra::DMatrix;

use crate::design::Design;
use crate::plan::Plan;

/// One row of a gain table: a number with its unit, or a text value.
#[derive(Debug, Clone, PartialEq)]
pub struct GainRow {
    /// What it is, e.g. `k_p`.
    pub item: String,
    /// The number, when it is one.
    pub value: Option<f64>,
    /// The value in words when it is not a number (empty otherwise).
    pub text: String,
    /// Its unit (empty for none).
    pub unit: String,
    /// Where it comes from: an equation, the design file, a solver.
    pub source: String,
}

impl GainRow {
    fn num(item: &str, value: f64, unit: &str, source: &str) -> Self {
        Self {
            item: item.into(),
            value: Some(value),
            text: String::new(),
            unit: unit.into(),
            source: source.into(),
        }
    }

    fn text(item: &str, text: impl Into<String>, source: &str) -> Self {
        Self {
            item: item.into(),
            value: None,
            text: text.into(),
            unit: String::new(),
            source: source.into(),
        }
    }
}

/// A table of gains (or of a certificate's numbers).
#[derive(Debug, Clone, PartialEq)]
pub struct GainTable {
    /// Title.
    pub title: String,
    /// Rows.
    pub rows: Vec<GainRow>,
}

/// A matrix gain with its row and column names (e.g. an observer's `L`).
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixTable {
    /// Title.
    pub title: String,
    /// Row names (states).
    pub rows: Vec<String>,
    /// Column names (outputs).
    pub columns: Vec<String>,
    /// The matrix, `rows x columns`.
    pub values: DMatrix<f64>,
}

/// Named poles `(re, im)` (1/s, rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct PoleSet {
    /// Legend, e.g. `open loop`.
    pub name: String,
    /// The poles.
    pub poles: Vec<(f64, f64)>,
}

/// One pole map: a figure of the complex plane with one marker set per [`PoleSet`].
#[derive(Debug, Clone, PartialEq)]
pub struct PoleMap {
    /// File name of its figure, e.g. `poles.png`.
    pub file: String,
    /// Title.
    pub title: String,
    /// Caption: what was linearized, where.
    pub caption: String,
    /// The sets.
    pub sets: Vec<PoleSet>,
}

/// A design's synthesis: paragraphs, gain tables, matrix gains and pole maps, in the
/// order the report shows them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Synthesis {
    /// Sentences on what was synthesized and how.
    pub paragraphs: Vec<String>,
    /// Gain tables.
    pub tables: Vec<GainTable>,
    /// Matrix gains.
    pub matrices: Vec<MatrixTable>,
    /// Pole maps.
    pub pole_maps: Vec<PoleMap>,
}

/// Grid points per axis of the frozen-pole check of an observer over its region.
pub const OBSERVER_CHECK_GRID: usize = 21;

/// The synthesis of `design` (see the module documentation).
///
/// # Errors
/// The laws' and models' errors at the start `q0` (a configuration the model refuses),
/// an eigenvalue failure, an observer the LPV model cannot build.
pub fn synthesis(design: &Design) -> Result<Synthesis, VerifyError> {
    let mut s = Synthesis::default();
    match &design.plan {
        Plan::Stiff => {
            let setup = &design.setup;
            let sys = setup.plant.system();
            let c = &setup.controller;
            let law = c.law.build(sys, &c.gains, &setup.reference)?;
            s.tables.push(law_table(law.as_ref(), Some(&c.gains)));
            s.tables.push(allocation_table(c));
            s.pole_maps
                .push(law_poles(law.as_ref(), sys, &setup.q0, None, "poles.png")?);
        }
        Plan::Elastic(e) => {
            let stiff = e.plant.stiff_limit();
            let c = &e.design.slow;
            let law = c.law.build(&stiff, &c.gains, &e.reference)?;
            s.tables.push(law_table(law.as_ref(), Some(&c.gains)));
            s.tables.push(allocation_table(c));
            s.tables.push(fast_table(&e.design));
            let mut map = law_poles(law.as_ref(), &stiff, &e.q0, None, "poles.png")?;
            map.title = "Poles: slow loop (stiff limit) and fast loop".into();
            map.caption = format!(
                "{} The fast loop: the boundary layer eps^2 etadd + K_2 eps etad + (A(q) + K_1 I) eta = 0 frozen at q0 (eps = 1/sqrt(k) = {:.4} s/sqrt(kg), docs/models.md 4.4).",
                map.caption,
                1.0 / e.plant.stiffness.sqrt()
            );
            map.sets.push(PoleSet {
                name: "fast loop (boundary layer)".into(),
                poles: agon_synth::elastic::boundary_layer_poles(&e.plant, &e.design.fast, e.q0)?,
            });
            s.pole_maps.push(map);
            if let Some(obs) = &e.observer {
                observer(&mut s, e, obs)?;
            }
        }
        Plan::Decentralized(d) => decentralized(&mut s, d)?,
        Plan::Arm(p) => {
            if p.crank.is_some() {
                s.paragraphs.push("The crank task ([TA81] 4) runs the chain under a closing constraint (a differential-algebraic loop with Baumgarte stabilization): it has no unconstrained linearization about a rest point, so it gets no pole map; its gains are below.".into());
            }
            let setup = p.setup()?;
            // Diagonal matrix gains (and the crank's) replace the scalar wn, zeta.
            let scalar = (p.diagonal.is_none() && p.crank.is_none()).then_some(&p.gains);
            s.tables.push(law_table(setup.law.as_ref(), scalar));
            if p.crank.is_none() {
                let y0 = match setup.law.reference_space() {
                    agon_synth::Space::Task => {
                        use agon_plant::OutputMap;
                        let mut y = nalgebra::DVector::zeros(p.output.ny());
                        p.output.output(&p.q0, &mut y)?;
                        Some(y.iter().copied().collect())
                    }
                    agon_synth::Space::Configuration => None,
                };
                s.pole_maps.push(law_poles(
                    setup.law.as_ref(),
                    &setup.chain,
                    &p.q0,
                    y0,
                    "poles.png",
                )?);
            }
        }
    }
    Ok(s)
}

/// The PD numbers (`None`: the law takes matrix gains instead) and the law's own rows.
fn law_table(law: &dyn ControlLaw, g: Option<&agon_synth::PdGains>) -> GainTable {
    let eq = "[Y97 (3.3)]: k_p = wn^2, k_v = 2 zeta wn";
    let mut rows = vec![GainRow::text(
        "law",
        law.label(),
        "the design file's controller.law",
    )];
    if let Some(g) = g {
        rows.extend([
            GainRow::num("wn", g.wn, "rad/s", eq),
            GainRow::num("zeta", g.zeta, "", eq),
            GainRow::num("k_p", g.kp, "1/s^2", eq),
            GainRow::num("k_v", g.kv, "1/s", eq),
        ]);
    }
    for (item, value) in law.gain_rows() {
        rows.push(GainRow::text(&item, value, law.equation()));
    }
    GainTable {
        title: "Control law gains".into(),
        rows,
    }
}

/// The allocation and its bounds.
fn allocation_table(c: &agon_synth::ControllerDesign) -> GainTable {
    let mut rows = Vec::new();
    match c.allocation {
        agon_synth::AllocationKind::Bias { bias_torque } => {
            rows.push(GainRow::text(
                "allocation",
                "bias: T = B^+ w + (I - B^+ B) N",
                "[Y97 (3.6)], docs/models.md 6.4",
            ));
            rows.push(GainRow::num(
                "N",
                bias_torque,
                "N m",
                "the design file's controller.bias_torque",
            ));
        }
        agon_synth::AllocationKind::Qp { fast, torque_ref } => {
            rows.push(GainRow::text(
                "allocation",
                if fast {
                    "bounded QP min |T - T_ref|^2, exact 4-tendon active set"
                } else {
                    "bounded QP min |T - T_ref|^2, Clarabel"
                },
                "docs/models.md 6.1",
            ));
            rows.push(GainRow::num(
                "T_ref",
                torque_ref.unwrap_or(0.0),
                "N m",
                "the design file's controller.torque_ref",
            ));
        }
    }
    rows.push(GainRow::num(
        "T_min",
        c.torque_bounds[0],
        "N m",
        "the design file's controller.torque_min",
    ));
    rows.push(GainRow::num(
        "T_max",
        c.torque_bounds[1],
        "N m",
        "the design file's controller.torque_max",
    ));
    GainTable {
        title: "Torque allocation".into(),
        rows,
    }
}

/// The open and closed loop of a law about `q0`, the reference held at `q0` (or at
/// `y0 = y(q0)` for a task-space law).
fn law_poles(
    law: &dyn ControlLaw,
    sys: &dyn agon_plant::NaturalSystem,
    q0: &[f64],
    y0: Option<Vec<f64>>,
    file: &str,
) -> Result<PoleMap, VerifyError> {
    use agon_synth::linearize::{closed_loop_matrix, open_loop_matrix, poles};
    let (at, held) = match &y0 {
        Some(y) => (y.clone(), format!("y_d = y(q0) = {}", vec_text(y))),
        None => (q0.to_vec(), format!("q_d = q0 = {}", vec_text(q0))),
    };
    let n = at.len();
    let r = agon_synth::ReferencePoint {
        q: at,
        qd: vec![0.0; n],
        qdd: vec![0.0; n],
    };
    let open = poles("open loop", &open_loop_matrix(sys, q0)?)?;
    let closed = poles("closed loop", &closed_loop_matrix(law, sys, q0, &r)?)?;
    Ok(PoleMap {
        file: file.into(),
        title: "Poles: open and closed loop".into(),
        caption: format!(
            "Poles of the linearization about the start q0 = {} at rest (agon_synth::linearize): open loop, the plant with the force that holds it there (g(q0)) fixed; closed loop, {} with the reference held at {}, the actuators producing the law's force exactly.",
            vec_text(q0),
            law.label(),
            held
        ),
        sets: vec![
            PoleSet {
                name: "open loop".into(),
                poles: open,
            },
            PoleSet {
                name: "closed loop".into(),
                poles: closed,
            },
        ],
    })
}

/// The elastic rig's fast gains and sliding term.
fn fast_table(d: &agon_synth::CompositeDesign) -> GainTable {
    let eq = "[Y97 3.1.2]: T_f = -D^-1 (K_1 eta + K_2 eps etad)";
    let mut rows = vec![
        GainRow::num("K_1", d.fast.k1, "1/kg", eq),
        GainRow::num("K_2", d.fast.k2, "1/sqrt(kg)", eq),
    ];
    match &d.sliding {
        Some(sm) => {
            let eq = "[Y97 (3.26)-(3.29)]: -alpha sat(s / delta), s = edot + lambda e";
            rows.push(GainRow::num("lambda", sm.lambda, "1/s", eq));
            rows.push(GainRow::num("alpha", sm.alpha, "m/s^2", eq));
            rows.push(GainRow::num("delta", sm.delta, "m/s", eq));
        }
        None => rows.push(GainRow::text(
            "sliding term",
            "none",
            "the design file's controller.sliding",
        )),
    }
    rows.push(GainRow::text(
        "etad",
        format!("{:?}", d.eta_rate),
        "docs/models.md 4.4",
    ));
    GainTable {
        title: "Fast loop and sliding term".into(),
        rows,
    }
}

/// The elastic observer: its gain, poles, frozen poles over the region and certificate.
fn observer(
    s: &mut Synthesis,
    e: &agon_verify::ElasticSetup,
    obs: &agon_verify::ObserverGain,
) -> Result<(), VerifyError> {
    use agon_synth::elastic::{grid_check, vertex_decay_rate, LpvPolytope, WorkspaceRegion};
    let lpv = agon_synth::ElasticLpv::new(&e.plant);
    let l = obs.gain(&e.plant)?;
    let n = e.plant.n_tendons();
    let (centre, radius, cert) = match obs {
        agon_verify::ObserverGain::Lqe(d) => {
            (d.nominal, agon_verify::suite::OBSERVER_REGION_RADIUS, None)
        }
        agon_verify::ObserverGain::Given { certificate, .. } => (
            [0.0, 0.0],
            certificate
                .as_ref()
                .map_or(agon_verify::suite::OBSERVER_REGION_RADIUS, |c| {
                    c.region_radius
                }),
            certificate.as_ref(),
        ),
    };
    let region = WorkspaceRegion::diamond(radius)?;
    let mut f = DMatrix::zeros(lpv.nx(), lpv.nx());
    lpv.f_into(&centre, &mut f)?;
    let lh = &l * lpv.h();
    let poles = |what: &str, a: &DMatrix<f64>| agon_synth::linearize::poles(what, a);
    let open = poles("F(q)", &f)?;
    let closed = poles("F(q) - L H", &(&f - &lh))?;
    let grid = grid_check(
        &lpv,
        &region,
        OBSERVER_CHECK_GRID,
        &l,
        cert.map(|c| (&c.p, c.decay)),
    )?;
    let kind = match obs {
        agon_verify::ObserverGain::Lqe(_) => {
            "Kalman-Bucy gain (LQE) of the LPV model frozen at the nominal point"
        }
        agon_verify::ObserverGain::Given { .. } => "a given constant gain (the LMI design)",
    };
    let mut rows = vec![
        GainRow::text("gain", kind, "docs/models.md 4.6, [Y97 4.3]"),
        GainRow::text("about", obs.describe(), "the design"),
        GainRow::num(
            "region |x| + |y| <= R",
            radius,
            "m",
            "the design file's controller.observer_region (default 0.06)",
        ),
        GainRow::num(
            "largest Re of F(q) - L H over the region (frozen q)",
            grid.max_real_part,
            "1/s",
            &format!(
                "eigenvalues at {} points of a {OBSERVER_CHECK_GRID} x {OBSERVER_CHECK_GRID} grid and the vertices (negative: every frozen error system decays)",
                grid.points
            ),
        ),
    ];
    if let agon_verify::ObserverGain::Lqe(d) = obs {
        rows.push(GainRow::text(
            "process noise (std per state)",
            vec_text(&d.weights.process),
            "Q_N = diag(process^2), docs/models.md 5.3",
        ));
        rows.push(GainRow::text(
            "measurement noise (std per output)",
            vec_text(&d.weights.measurement),
            "R_N = diag(measurement^2), docs/models.md 5.3",
        ));
        rows.push(GainRow::text(
            "certificate",
            "none: the Kalman gain is certified stable only at the nominal point; agon verify --property observer-certificate looks for a common P over the region",
            "docs/models.md 4.6",
        ));
    }
    if let Some(c) = cert {
        rows.push(GainRow::num(
            "decay rate imposed at the LMI points",
            c.decay,
            "1/s",
            &format!("LMIs at {}", c.points),
        ));
        let poly = LpvPolytope::new(&lpv, &region)?;
        let closed_loops: Vec<DMatrix<f64>> =
            poly.vertex_matrices().iter().map(|fj| fj - &lh).collect();
        let rate = vertex_decay_rate(&closed_loops, &c.p);
        rows.push(match rate {
            Some(a) => GainRow::num(
                "decay rate of the design's P at the polytope's vertices",
                a,
                "1/s",
                &format!(
                    "alpha = min_j -lambda_max(S^-T ((F_j - L H)^T P + P (F_j - L H)) S^-1) / 2 over the {} vertices; positive: e^T P e falls at least as exp(-2 alpha t) on the whole region; negative: this P is no certificate at some vertex, and agon verify --property observer-certificate looks for another P for this L (docs/models.md 4.6)",
                    closed_loops.len()
                ),
            ),
            None => GainRow::text(
                "decay rate of the design's P at the polytope's vertices",
                "not evaluated (P not positive definite)",
                "docs/models.md 4.6",
            ),
        });
        if let Some(lmax) = grid.max_certificate_eigenvalue {
            rows.push(GainRow::num(
                "largest lambda_max((F - L H)^T P + P (F - L H) + 2 alpha P) on the grid",
                lmax,
                "SI",
                "negative: the certificate holds at every grid point",
            ));
        }
    }
    s.tables.push(GainTable {
        title: "Observer and its certificate".into(),
        rows,
    });
    let mut states: Vec<String> = ["x", "y", "xd", "yd"].map(String::from).to_vec();
    states.extend((1..=n).map(|i| format!("v{i}")));
    states.extend((1..=n).map(|i| format!("z{i}")));
    let mut outputs: Vec<String> = ["x", "y"].map(String::from).to_vec();
    outputs.extend((1..=n).map(|i| format!("z{i}")));
    s.matrices.push(MatrixTable {
        title: "Observer gain L".into(),
        rows: states,
        columns: outputs,
        values: l,
    });
    s.pole_maps.push(PoleMap {
        file: "observer-poles.png".into(),
        title: "Observer poles at the region's centre".into(),
        caption: format!(
            "Eigenvalues of the LPV model F(q) (no correction) and of the observer's error dynamics F(q) - L H, frozen at q = {} m (docs/models.md 2.3, 4.6).",
            vec_text(&centre)
        ),
        sets: vec![
            PoleSet {
                name: "F(q) (open)".into(),
                poles: open,
            },
            PoleSet {
                name: "F(q) - L H (observer)".into(),
                poles: closed,
            },
        ],
    });
    Ok(())
}

/// Decentralized control: gains, the disturbance observer and the per-motor certificate.
fn decentralized(
    s: &mut Synthesis,
    d: &agon_verify::DecentralizedSetup,
) -> Result<(), VerifyError> {
    let g = &d.design;
    let (r, j) = (d.plant.params.pulley_radius, d.plant.params.rotor_inertia);
    let cert = agon_synth::decentralized::motor_certificate(g, r, j)?;
    let nz = cert.f.nrows();
    let o = nz - 3;
    let obs_block = cert.f.view((o, o), (3, 3)).into_owned();
    let obs_poles = agon_synth::linearize::poles("A - L C", &obs_block)?;
    let eq = "[Y97 3.2], docs/models.md 4.5: Delta T_i = J (thetadd_d + k_p (theta_d - theta) + k_v (thetad_d - thetad)) + r Delta f_hat";
    let oeq = "[Y97 (3.37)-(3.39)]: s^3 + k1 s^2 + k2 s - (r/J) k3";
    s.tables.push(GainTable {
        title: "Decentralized gains (every motor)".into(),
        rows: vec![
            GainRow::num("k_p", g.kp, "1/s^2", eq),
            GainRow::num("k_v", g.kv, "1/s", eq),
            GainRow::num(
                "N",
                g.bias_torque,
                "N m",
                "[Y97 (3.31)]: base torque T_base = (I - B^+ B) N",
            ),
            GainRow::num("k1", g.observer[0], "1/s", oeq),
            GainRow::num("k2", g.observer[1], "1/s^2", oeq),
            GainRow::num("k3", g.observer[2], "N/(rad s^3)", oeq),
            GainRow::text(
                "velocity",
                format!("{:?}", g.velocity),
                "docs/models.md 4.5",
            ),
            GainRow::text(
                "per-motor error matrix F",
                if cert.hurwitz {
                    "Hurwitz"
                } else {
                    "not Hurwitz"
                },
                "docs/models.md 4.5",
            ),
            GainRow::num(
                "Lyapunov equation residual (F^T P + P F = -I)",
                cert.residual,
                "",
                "V = z^T P z, Vdot = -|z|^2 (docs/models.md 4.5)",
            ),
        ],
    });
    s.pole_maps.push(PoleMap {
        file: "poles.png".into(),
        title: "Poles of one motor's loop".into(),
        caption: format!(
            "One motor (r = {r} m, J = {j} kg m^2): open loop, the motor alone in (theta, thetad, Delta f), a double integrator driven by a constant tension variation (all three at 0); closed loop, the eigenvalues of the {nz} x {nz} error matrix F of the motor under decentralized PD with its disturbance observer; observer, the roots of s^3 + k1 s^2 + k2 s - (r/J) k3 [Y97 (3.37)-(3.39)]."
        ),
        sets: vec![
            PoleSet {
                name: "open loop".into(),
                poles: vec![(0.0, 0.0); 3],
            },
            PoleSet {
                name: "closed loop".into(),
                poles: {
                    let mut p = cert.eigenvalues.clone();
                    agon_synth::linearize::sort_poles(&mut p);
                    p
                },
            },
            PoleSet {
                name: "disturbance observer".into(),
                poles: obs_poles,
            },
        ],
    });
    Ok(())
}

/// `(a, b, ...)` with the shortest round-trip digits.
fn vec_text(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("({})", parts.join(", "))
}
