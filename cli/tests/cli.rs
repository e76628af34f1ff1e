//! The `agon` command line: outputs, exit codes and error messages.

use std::path::PathBuf;
use std::process::{Command, Output};

fn agon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_agon"))
        .args(args)
        .output()
        .expect("run agon")
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("agon-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn plant_eval_json_has_the_contract_keys_and_the_closed_form() {
    let o = agon(&[
        "plant",
        "eval",
        "--model",
        "thesis-rig",
        "--q",
        "0,0",
        "--qd",
        "0.1,0",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["M", "C", "g", "Mdot", "h", "J"] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    // At q = 0, M = (m r^2 + 2 J) I = 3e-6 I (docs/models.md 2.1 with the thesis rig of [Y97] 5.1).
    let m = &v["M"];
    assert!((m[0][0].as_f64().unwrap() - 3e-6).abs() < 1e-18);
    assert!(m[0][1].as_f64().unwrap().abs() < 1e-18);
    // h = q for the stiff rig, J = I.
    assert_eq!(v["h"][0].as_f64().unwrap(), 0.0);
    assert_eq!(v["J"][1][1].as_f64().unwrap(), 1.0);
    // C = J W Wdot^T; at q = 0, qd = (0.1, 0): bdot_2 = bdot_4 = (-0.1/0.08, 0) (tendons 2, 4
    // are vertical), bdot_1 = bdot_3 = 0, so C = J (b2 bdot2^T + b4 bdot4^T) = 0 since b2 = -b4.
    let c = &v["C"];
    assert!(c[0][0].as_f64().unwrap().abs() < 1e-18);
}

#[test]
fn plant_eval_text_output_names_every_term() {
    let o = agon(&[
        "plant",
        "eval",
        "--model",
        "thesis-rig-elastic",
        "--q",
        "0.01,0,0,0,0,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    for key in ["M =", "C =", "g =", "Mdot =", "h =", "J ="] {
        assert!(s.contains(key), "missing {key} in\n{s}");
    }
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for args in [
        vec!["plant", "eval", "--model", "no-such-model", "--q", "0,0"],
        vec!["plant", "eval", "--model", "thesis-rig", "--q", "0,0,0"],
        vec!["plant", "eval", "--model", "thesis-rig", "--q", "0.07,0.03"],
        vec!["plant", "eval", "--model", "thesis-rig", "--q", "0,abc"],
        vec![
            "plant",
            "eval",
            "--model",
            "thesis-rig",
            "--q",
            "0,0",
            "--qd",
            "1",
        ],
        vec!["report", "--design", "/no/such/design.toml"],
    ] {
        let o = agon(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("agon: error:"), "{err}");
    }
}

#[test]
fn bad_design_names_file_key_and_line_and_writes_nothing() {
    let dir = tmp("bad-design");
    let design = dir.join("bad.toml");
    std::fs::write(
        &design,
        "name = \"bad\"\n[plant]\nkind = \"tendon-stiff\"\npassage_points = [[-0.08, 0.0], [0.0, -0.08], [0.08, 0.0], [0.0, 0.08]]\nmass = -0.01\npulley_radius = 0.01\nrotor_inertia = 1e-6\n",
    )
    .unwrap();
    let out = dir.join("report");
    let o = agon(&[
        "report",
        "--design",
        design.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("bad.toml:5"), "{err}");
    assert!(err.contains("plant.mass"), "{err}");
    assert!(err.contains("> 0"), "{err}");
    assert!(!out.exists(), "no partial output");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "nothing but the design file"
    );
}

#[test]
fn default_report_writes_the_figures_and_summary() {
    let dir = tmp("report");
    let out = dir.join("agon-report");
    let o = agon(&["report", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for f in [
        "index.md",
        "index.html",
        "summary.json",
        "samples.csv",
        "path.png",
        "radial_error.png",
        "torques.png",
        "tensions.png",
        "voltages.png",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["all_properties_hold"], serde_json::Value::Bool(true));
    // docs/experiments.md Y1: the circle of radius 4 cm is tracked; the settled radius is 4 cm.
    let r = v["summary"]["steady_radius"].as_f64().unwrap();
    assert!((r - 0.04).abs() < 1e-4, "radius {r}");
    // Running again replaces the folder whole (no staging directories left behind).
    let o = agon(&["report", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["agon-report".to_string()]);
}

#[test]
fn gains_pd_reproduces_the_thesis_gains_in_every_format() {
    // docs/experiments.md Y1 / [Y97] 3.1.1: wn = 125.6, zeta = 0.707 -> kv = 177.6, kp = 15775.36.
    let o = agon(&[
        "gains",
        "pd",
        "--wn",
        "125.6",
        "--zeta",
        "0.707",
        "--json",
        "--mass-matrix-at",
        "0,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["kp"].as_f64().unwrap() - 15775.36).abs() < 1e-9);
    assert!((v["kv"].as_f64().unwrap() - 177.6).abs() < 2e-3);
    // [Y97 (3.17)]: K = M(q0) k with M(0) = 3e-6 I for the thesis rig (docs/models.md 2.1).
    assert!((v["Kp"][0][0].as_f64().unwrap() - 3e-6 * 15775.36).abs() < 1e-12);
    let md = agon(&["gains", "pd", "--wn", "125.6", "--zeta", "0.707"]);
    let md = String::from_utf8_lossy(&md.stdout).into_owned();
    assert!(md.contains("| kp | 15775.36 | 1/s^2 |"), "{md}");
    let csv = agon(&[
        "gains", "pd", "--wn", "125.6", "--zeta", "0.707", "--format", "csv",
    ]);
    let csv = String::from_utf8_lossy(&csv.stdout).into_owned();
    assert!(csv.starts_with("quantity,value,unit"), "{csv}");
    let bad = agon(&["gains", "pd", "--wn", "-1", "--zeta", "0.7"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn decentralized_observer_reproduces_the_thesis_gains() {
    // docs/experiments.md Y11 / [Y97] (3.37)-(3.39): poles -20, -30, -50 with r/J = 1e4
    // give k = (100, 3100, -3).
    let o = agon(&[
        "observer",
        "--method",
        "decentralized",
        "--poles=-20,-30,-50",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let k: Vec<f64> = v["k"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (got, want) in k.iter().zip([100.0, 3100.0, -3.0]) {
        assert!((got - want).abs() < 1e-9, "{k:?}");
    }
    assert_eq!(v["motors"].as_array().unwrap().len(), 4);
    let md = agon(&[
        "observer",
        "--method",
        "decentralized",
        "--poles=-20,-30,-50",
    ]);
    assert!(String::from_utf8_lossy(&md.stdout).contains("| 1 | 100 | 3100 | -3 |"));
    let bad = agon(&["observer", "--method", "decentralized", "--poles=-20,-30"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("expected 3 poles"));
}

fn problem(name: &str, json: &str) -> PathBuf {
    let dir = tmp(name);
    let p = dir.join("problem.json");
    std::fs::write(&p, json).unwrap();
    p
}

fn solve(cmd: &str, p: &std::path::Path, extra: &[&str]) -> (Option<i32>, serde_json::Value) {
    let mut args = vec![cmd, "--input", p.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let o = agon(&args);
    let v = serde_json::from_slice(&o.stdout).unwrap_or(serde_json::Value::Null);
    (o.status.code(), v)
}

#[test]
fn linear_solvers_answer_in_the_contract_keys() {
    // Double integrator, Q = I, R = 1: X = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3]
    // (the textbook closed form; e.g. Anderson & Moore, "Optimal Control", 1990).
    let p = problem(
        "di",
        r#"{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#,
    );
    let s3 = 3f64.sqrt();
    for cmd in ["care", "lqr"] {
        let (code, v) = solve(cmd, &p, &["--repeat", "5"]);
        assert_eq!(code, Some(0), "{cmd}: {v}");
        assert_eq!(v["status"], "ok");
        assert!((v["X"][0][0].as_f64().unwrap() - s3).abs() < 1e-12);
        assert!((v["K"][0][1].as_f64().unwrap() - s3).abs() < 1e-12);
        assert!(v["residual"].as_f64().unwrap() < 1e-14);
        let poles = v["closed_loop_poles"].as_array().unwrap();
        assert_eq!(poles.len(), 2);
        assert!(
            (poles[0][0].as_f64().unwrap() + s3 / 2.0).abs() < 1e-12,
            "poles -sqrt3/2 +- i/2"
        );
        let t = &v["timing"];
        assert!(
            t["median_s"].as_f64().unwrap() > 0.0
                && t["min_s"].as_f64().unwrap() <= t["median_s"].as_f64().unwrap()
        );
    }
    // Scalar DARE x+ = x + u, Q = R = 1: X = (1 + sqrt 5) / 2 (golden ratio).
    let p = problem("sd", r#"{"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]]}"#);
    for cmd in ["dare", "dlqr"] {
        let (code, v) = solve(cmd, &p, &[]);
        assert_eq!(code, Some(0));
        assert!((v["X"][0][0].as_f64().unwrap() - (1.0 + 5f64.sqrt()) / 2.0).abs() < 1e-12);
    }
    // Kalman-Bucy for xd = w, y = x + v with unit intensities: P = 1, L = 1.
    let p = problem("kf", r#"{"A": [[0]], "C": [[1]], "Q": [[1]], "R": [[1]]}"#);
    let (code, v) = solve("lqe", &p, &[]);
    assert_eq!(code, Some(0), "{v}");
    assert!((v["L"][0][0].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(v["K"], v["L"]);
    // Ogata, Modern Control Engineering, Example 10-1: K = [199, 55, 8].
    let p = problem(
        "pl",
        r#"{"A": [[0, 1, 0], [0, 0, 1], [-1, -5, -6]], "B": [[0], [0], [1]], "poles": [[-2, 4], [-2, -4], -10]}"#,
    );
    let (code, v) = solve("place", &p, &[]);
    assert_eq!(code, Some(0), "{v}");
    for (j, want) in [199.0, 55.0, 8.0].iter().enumerate() {
        assert!((v["K"][0][j].as_f64().unwrap() - want).abs() < 1e-9, "{v}");
    }
}

#[test]
fn no_stabilizing_solution_is_an_outcome_with_exit_1() {
    // An unstable mode (+1) the input cannot reach: not stabilizable, no X.
    let p = problem(
        "ns",
        r#"{"A": [[1, 0], [0, -1]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#,
    );
    let (code, v) = solve("care", &p, &[]);
    assert_eq!(code, Some(1), "{v}");
    assert_ne!(v["status"], "ok");
    assert!(v["status"].as_str().unwrap().contains("stabiliz"), "{v}");
}

#[test]
fn bad_matrices_exit_2_naming_the_matrix() {
    for (json, expect) in [
        (
            r#"{"A": [[0, 1]], "B": [[0], [1]], "Q": [[1]], "R": [[1]]}"#,
            "A",
        ),
        (
            r#"{"A": [[0, 1], [0, 0]], "B": [[0], [1], [2]], "Q": [[1, 0], [0, 1]], "R": [[1]]}"#,
            "B",
        ),
        (
            r#"{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 2], [0, 1]], "R": [[1]]}"#,
            "Q",
        ),
        (
            r#"{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[-1]]}"#,
            "R",
        ),
        (
            r#"{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]]}"#,
            "\"R\" missing",
        ),
        (
            r#"{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]], "X": 1}"#,
            "X: unknown key",
        ),
    ] {
        let p = problem("bad", json);
        let o = agon(&["care", "--input", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{json}");
        let err = stderr(&o);
        assert!(
            err.contains(expect) && err.contains("problem.json"),
            "{json}: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

#[test]
fn allocate_contract_keys_feasible_and_infeasible() {
    // Thesis rig at q = 0 with no net force and T_ref = T_min = 0.055 N m: every motor
    // gives the thesis's bias torque 0.055 N m, 5.5 N of tension ([Y97 (3.6)], r = 0.01 m).
    let o = agon(&[
        "allocate", "--q", "0,0", "--force", "0,0", "--tmin", "0.055", "--tmax", "1", "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "ok");
    for k in 0..4 {
        assert!((v["T"][k].as_f64().unwrap() - 0.055).abs() < 1e-9, "{v}");
        assert!(
            (v["tensions"][k].as_f64().unwrap() - 5.5).abs() < 1e-7,
            "{v}"
        );
    }
    assert!(v.get("nearest_force").is_none());
    // 300 N along +x needs 300 N in tendon 3 alone, beyond T_max / r = 100 N: infeasible,
    // with the nearest producible force reported (exit 1, the outcome, not an error).
    for method in ["clarabel", "fast"] {
        let o = agon(&[
            "allocate", "--q", "0,0", "--force", "300,0", "--tmin", "0.01", "--tmax", "1",
            "--method", method, "--json",
        ]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["status"], "infeasible");
        // Nearest: tendon 3 at 100 N, tendon 1 at its 1 N minimum: Fx = 99 N, Fy = 0.
        let nf = v["nearest_force"].as_array().unwrap();
        assert!((nf[0].as_f64().unwrap() - 99.0).abs() < 1e-6, "{v}");
        assert!(nf[1].as_f64().unwrap().abs() < 1e-6, "{v}");
    }
    let o = agon(&["allocate", "--q", "0.07,0.03", "--force", "0,0"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "outside the workspace is bad input"
    );
    let o = agon(&[
        "allocate", "--q", "0,0", "--force", "0,0", "--tmin", "0.5", "--tmax", "0.1",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn allocate_batch_reports_timing_per_instance() {
    let p = problem(
        "batch",
        r#"{"tmin": 0.01, "tmax": 1.0, "cases": [{"q": [0, 0], "force": [1, 0]}, {"q": [0.01, -0.02], "force": [0, 2]}]}"#,
    );
    let o = agon(&[
        "allocate",
        "--batch",
        p.to_str().unwrap(),
        "--method",
        "fast",
        "--repeat",
        "3",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let t = &v["timing"];
    let (med, p90) = (
        t["median_s_per_instance"].as_f64().unwrap(),
        t["p90_s_per_instance"].as_f64().unwrap(),
    );
    assert!(med > 0.0 && p90 >= med, "{t}");
    assert_eq!(t["instances"], 6);
    assert_eq!(v["results"].as_array().unwrap().len(), 2);
}

#[test]
fn workspace_writes_the_grid_and_the_map() {
    let dir = tmp("ws");
    let out = dir.join("ws");
    let o = agon(&["workspace", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("workspace.csv")).unwrap();
    assert!(csv.starts_with("x,y,margin,feasible"), "{}", &csv[..40]);
    // The built-in design's grid is 81 x 81 (designs/thesis-rig.toml [workspace]).
    assert_eq!(csv.lines().count(), 1 + 81 * 81);
    assert!(out.join("workspace.png").is_file());
}

/// The thesis's own design (issue 9 acceptance): `agon verify designs/y1-thesis-bias.toml
/// --json` says what it violates, with the value, the time and the state, and exits 1.
#[test]
fn verify_json_reports_the_thesis_designs_violations_with_time_and_state() {
    let design = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../designs/y1-thesis-bias.toml"
    );
    let o = agon(&["verify", design, "--samples", "2000", "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let props = v["properties"].as_array().unwrap();
    let find = |name: &str, mode: &str| {
        props
            .iter()
            .find(|p| p["property"] == name && p["details"]["mode"] == mode)
            .unwrap_or_else(|| panic!("no {name} [{mode}] in {v}"))
    };
    // Along the run: the computed-torque law asks for a negative torque at t = 0, from
    // rest at the origin (the 4 cm radial step of docs/experiments.md Y1).
    let run = find("torque-bounds", "along the design's run");
    assert_eq!(run["status"], "fails");
    let c = &run["counterexample"];
    assert_eq!(c["point"]["t"], 0.0);
    assert_eq!(c["point"]["q"], serde_json::json!([0.0, 0.0]));
    assert_eq!(c["point"]["qd"], serde_json::json!([0.0, 0.0]));
    assert!(run["worst_value"].as_f64().unwrap() < 0.0, "{run}");
    assert!(c["component"].as_str().unwrap().starts_with("motor "));
    // Static: the bias allocation of the circle's forces goes below T_min = 0 somewhere
    // in the workspace; the counterexample names the motor, the force and the position.
    let stat = find("torque-bounds", "static");
    assert_eq!(stat["status"], "fails");
    let c = &stat["counterexample"];
    assert!(c["rechecked"].as_bool().unwrap());
    assert!(c["margin"].as_f64().unwrap() < 0.0);
    assert_eq!(c["value"], stat["worst_value"]);
    assert!(c["component"].as_str().unwrap().starts_with("motor "));
    let f = c["point"]["force"].as_array().unwrap();
    // The circle's forces are m qdd_d = 0.01 kg * 0.04 m * (5 rad/s)^2 = 0.01 N in size.
    let norm = f[0].as_f64().unwrap().hypot(f[1].as_f64().unwrap());
    assert!((norm - 0.01).abs() < 1e-9, "{norm}");
    assert_eq!(c["point"]["q"].as_array().unwrap().len(), 2);
    // The static voltage at rest holds: 1.13 N m at most is 24 V.
    assert_eq!(find("voltage", "static")["status"], "holds");
}

/// `agon simulate F --out DIR` (issue 10): the timeseries columns of a tendon design,
/// the summary's keys, and the bias allocation's negative torque with what the Clarabel
/// allocation does on the same design.
#[test]
fn simulate_writes_the_timeseries_summary_and_figures() {
    let design = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../designs/y1-thesis-bias.toml"
    );
    let dir = tmp("simulate");
    let out = dir.join("sim");
    let o = agon(&["simulate", design, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t,x,y,xd,yd,T1,T2,T3,T4,f1,f2,f3,f4,V1,V2,V3,V4"),
        "{header}"
    );
    // 1.26 s at 1e-3 s: 1261 samples.
    assert_eq!(csv.lines().count(), 1 + 1261);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in [
        "radial_error_after_settling_m",
        "settling_time_s",
        "min_tension_n",
        "torque_range_nm",
        "max_abs_voltage_v",
        "slack_events",
        "constraint_drift",
        "lyapunov",
    ] {
        assert!(s.get(k).is_some(), "summary.json has no {k}: {s}");
    }
    // Y1's claims on this run (docs/experiments.md Y1): settled within 60 ms to 0.1 mm,
    // voltages under 24 V.
    assert!(s["settling_time_s"].as_f64().unwrap() <= 0.06, "{s}");
    assert!(s["radial_error_after_settling_m"].as_f64().unwrap() < 1e-4);
    assert!(s["max_abs_voltage_v"].as_f64().unwrap() < 24.0);
    // The bias method asks for a negative torque at the start (the 4 cm step); the
    // Clarabel allocation of the same design never does.
    let neg = &s["positivity"]["negative_torque"];
    assert_eq!(neg["first_t"], 0.0);
    assert!(neg["worst"].as_f64().unwrap() < 0.0);
    let clarabel = &s["positivity"]["clarabel_same_design"];
    assert!(clarabel["negative_torque"].is_null(), "{clarabel}");
    for f in [
        "path.png",
        "radial-error.png",
        "torques.png",
        "tensions.png",
        "voltages.png",
        "index.html",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
}

/// `agon reproduce --json --out DIR` (issue 10): the contract keys of every row, and the
/// Markdown and JSON files in the folder.
#[test]
fn reproduce_json_has_the_contract_keys() {
    let dir = tmp("reproduce");
    let out = dir.join("r");
    let o = agon(&["reproduce", "--json", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert!(rows.len() >= 8, "{v}");
    for r in rows {
        for k in ["id", "claim", "paper", "ours", "holds"] {
            assert!(r.get(k).is_some(), "row without {k}: {r}");
        }
        assert!(r["holds"].is_boolean());
    }
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("reproduce.json")).unwrap())
            .unwrap();
    assert_eq!(file, v);
    assert!(std::fs::read_to_string(out.join("reproduce.md"))
        .unwrap()
        .contains("| Y1 |"));
}
