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

/// `agon observer ARGS --json` on the elastic rig: exit 0 (a design without a
/// certificate is an answer, not an error) and the JSON.
fn observer_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["observer"];
    all.extend_from_slice(args);
    all.push("--json");
    let o = agon(&all);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// `v[key]` as an `r x c` matrix (rows of numbers).
fn json_matrix(v: &serde_json::Value, key: &str, r: usize, c: usize) -> nalgebra::DMatrix<f64> {
    let rows = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array: {}", v[key]));
    assert_eq!(rows.len(), r, "{key}: rows");
    for row in rows {
        assert_eq!(row.as_array().map(Vec::len), Some(c), "{key}: columns");
    }
    nalgebra::DMatrix::from_fn(r, c, |i, j| rows[i][j].as_f64().unwrap())
}

/// The keys every elastic method prints (README, `agon observer`; the issue's CLI
/// contract: `L` 12 x 6 and `P` 12 x 12 in SI, the state and output orders spelled as
/// the issue spells them), returned as `(L, P)`.
fn gain_contract(
    v: &serde_json::Value,
    method: &str,
) -> (nalgebra::DMatrix<f64>, Option<nalgebra::DMatrix<f64>>) {
    assert_eq!(v["method"], method);
    assert_eq!(
        v["state_order"],
        serde_json::json!(["x", "y", "xd", "yd", "v1", "v2", "v3", "v4", "z1", "z2", "z3", "z4"])
    );
    assert_eq!(
        v["output_order"],
        serde_json::json!(["x", "y", "z1", "z2", "z3", "z4"])
    );
    for key in [
        "design",
        "region",
        "decay_rate",
        "decay_rate_upper",
        "certified",
        "solver_status",
        "vertices",
        "min_vertex_margin",
        "check_grid_points",
        "worst_certificate_eigenvalue",
        "worst_certificate_eigenvalue_at",
        "max_frozen_real_part",
        "max_frozen_real_part_at",
        "polytope_spans_rad",
        "polytope_bulges",
    ] {
        assert!(v.get(key).is_some(), "{method}: missing key {key}");
    }
    assert!(v["certified"].is_boolean() && v["solver_status"].is_string());
    let l = json_matrix(v, "L", 12, 6);
    let p = (!v["P"].is_null()).then(|| json_matrix(v, "P", 12, 12));
    (l, p)
}

/// The points of the binary's 121 x 121 check grid over the bounding box of
/// `|x| + |y| <= 0.06` with indices `(kx, ky)`, by the same formula (so the reported
/// grid maximum bounds the certificate there), and the region's vertices.
fn check_grid_points() -> Vec<[f64; 2]> {
    let at = |k: u32| -0.06 + 0.12 * f64::from(k) / 120.0;
    let mut pts: Vec<[f64; 2]> = [(60, 60), (90, 90), (30, 60), (40, 95), (70, 35), (100, 60)]
        .iter()
        .map(|&(kx, ky)| [at(kx), at(ky)])
        .collect();
    pts.extend([[0.06, 0.0], [0.0, 0.06], [-0.06, 0.0], [0.0, -0.06]]);
    pts
}

/// `lambda_max((F(q) - L H)^T P + P (F(q) - L H) + 2 alpha P)` formed here from the
/// printed `L`, `P`, `alpha` and `F(q)`, `H` of the LPV model (docs/models.md 2.3), with a
/// rounding tolerance `1e-12 (|A| |P| + alpha |P|)` (Frobenius norms) for comparisons.
fn certificate_at(
    l: &nalgebra::DMatrix<f64>,
    p: &nalgebra::DMatrix<f64>,
    alpha: f64,
    q: [f64; 2],
) -> (f64, f64) {
    let lpv =
        agon_synth::elastic::ElasticLpv::new(&agon_plant::ElasticTendonPositioner::thesis_rig());
    let a = lpv.f(&q).unwrap() - l * lpv.h();
    let m = a.transpose() * p + p * &a + p * (2.0 * alpha);
    let m = (&m + m.transpose()) * 0.5;
    let tol = 1e-12 * (a.norm() * p.norm() + alpha * p.norm());
    (m.symmetric_eigenvalues().max(), tol)
}

/// The printed check against the certificate formed here: at the reported worst grid
/// point the value is the reported one, at the other grid points and the vertices it is
/// no larger. Returns the largest value found.
fn recheck_grid(
    v: &serde_json::Value,
    l: &nalgebra::DMatrix<f64>,
    p: &nalgebra::DMatrix<f64>,
) -> f64 {
    // The grid check is at the rate certified over the region, else at the LMIs' own.
    let alpha = v["decay_rate"]
        .as_f64()
        .or(v["lmi_decay_rate"].as_f64())
        .unwrap();
    let worst = v["worst_certificate_eigenvalue"].as_f64().unwrap();
    let at = &v["worst_certificate_eigenvalue_at"];
    let at = [at[0].as_f64().unwrap(), at[1].as_f64().unwrap()];
    let (here, tol) = certificate_at(l, p, alpha, at);
    assert!(
        (here - worst).abs() <= tol,
        "at {at:?}: {here} vs printed {worst}"
    );
    let mut largest = here;
    for q in check_grid_points() {
        let (lm, tol) = certificate_at(l, p, alpha, q);
        assert!(
            lm <= worst + tol,
            "{q:?}: {lm} above the printed grid maximum {worst}"
        );
        largest = largest.max(lm);
    }
    largest
}

/// `--method lmi --decay 20 --lmi-points grid`: one LMI solve on the 5 x 5 grid (13
/// points of the region; the default adds the polytope's vertices). The LMIs hold at those
/// points by construction (the origin, the vertices, (0.03, 0.03) and (-0.03, 0) are
/// among them), so the certificate formed here is negative there; `certified` means
/// every vertex of the parameter polytope holds too.
#[test]
fn observer_lmi_json_has_the_contract_and_its_certificate_checks_out() {
    let v = observer_json(&["--method", "lmi", "--decay", "20", "--lmi-points", "grid"]);
    let (l, p) = gain_contract(&v, "lmi");
    let p = p.expect("one feasible LMI solve at 20 1/s");
    assert_eq!(v["lmi_solves"], 1);
    assert_eq!(v["lmi_points"], "grid");
    assert_eq!(v["lmi_decay_rate"], 20.0);
    // decay_rate is the rate certified over the whole region: 20 exactly when every
    // vertex holds at 20, else none (a required rate).
    let certified = v["certified"].as_bool().unwrap();
    assert_eq!(v["decay_rate"].as_f64(), certified.then_some(20.0), "{v}");
    assert_eq!(v["vertices"], 81);
    let min_vertex = v["min_vertex_margin"].as_f64().unwrap();
    assert_eq!(v["certified"].as_bool(), Some(min_vertex > 0.0), "{v}");
    assert!(recheck_grid(&v, &l, &p) < 0.0);
    for q in [
        [0.0, 0.0],
        [0.06, 0.0],
        [0.0, -0.06],
        [0.03, 0.03],
        [-0.03, 0.0],
    ] {
        let (lm, _) = certificate_at(&l, &p, 20.0, q);
        assert!(lm < 0.0, "LMI point {q:?}: {lm}");
    }
}

/// `--method lqg-nominal --decay 20`: the thesis's Kalman gain at `q = 0` and one
/// fixed-gain LMI solve (a common `P` at the 81 polytope vertices) at 20 1/s.
#[test]
fn observer_lqg_nominal_json_has_the_contract() {
    let v = observer_json(&["--method", "lqg-nominal", "--decay", "20"]);
    let (l, p) = gain_contract(&v, "lqg-nominal");
    assert_eq!(v["lmi_solves"], 1);
    let min_vertex = v["min_vertex_margin"].as_f64();
    assert_eq!(
        v["certified"].as_bool(),
        Some(p.is_some() && min_vertex.is_some_and(|m| m > 0.0)),
        "{v}"
    );
    // every frozen F(q) - L0 H is stable on the grid (synth/tests/robust_observer.rs)
    assert!(v["max_frozen_real_part"].as_f64().unwrap() < 0.0);
    if let Some(p) = p {
        assert!(recheck_grid(&v, &l, &p) < 0.0);
    }
}

/// `--method riccati`: the Petersen-Hollot gamma-search on the structured cover
/// certifies a constant gain over the region (as `thesis_observer_by_the_riccati_route`
/// in synth/tests/robust.rs asserts for the same cover and weights). The certificate
/// covers the whole region, so the certificate formed here is negative at the grid points
/// and at points off the grid too.
#[test]
fn observer_riccati_json_has_the_contract_and_its_certificate_checks_out() {
    let v = observer_json(&["--method", "riccati"]);
    let (l, p) = gain_contract(&v, "riccati");
    for key in [
        "gamma",
        "gamma_admissible",
        "gamma_classes",
        "gamma_scan_range",
        "gamma_scan_points",
        "gamma_evaluations",
        "riccati_certificate",
        "decay_shift",
        "cover",
        "weights",
    ] {
        assert!(v.get(key).is_some(), "riccati: missing key {key}");
    }
    let classes = v["gamma_classes"].as_array().unwrap();
    let points: u64 = classes.iter().map(|c| c["points"].as_u64().unwrap()).sum();
    assert_eq!(Some(points), v["gamma_scan_points"].as_u64());
    assert!(classes
        .iter()
        .all(|c| c["class"].is_string() && c.get("evidence").is_some()));
    let cover = &v["cover"];
    assert!(cover["rho"].as_f64().unwrap() >= cover["grid_max"].as_f64().unwrap());
    assert_eq!(v["certified"], true, "{v}");
    assert_eq!(v["solver_status"], "solved");
    let p = p.expect("certified: P");
    let alpha = v["decay_rate"].as_f64().unwrap();
    assert!(alpha > 0.0);
    // gamma lies in an admissible interval
    let gamma = v["gamma"].as_f64().unwrap();
    assert!(v["gamma_admissible"]
        .as_array()
        .unwrap()
        .iter()
        .any(|iv| { iv["lo"].as_f64().unwrap() <= gamma && gamma <= iv["hi"].as_f64().unwrap() }));
    assert!(recheck_grid(&v, &l, &p) < 0.0);
    for q in [
        [0.0123, -0.0311],
        [-0.0457, 0.0101],
        [0.0299, 0.0299],
        [-0.001, -0.058],
    ] {
        let (lm, _) = certificate_at(&l, &p, alpha, q);
        assert!(lm < 0.0, "{q:?}: {lm}");
    }
}

/// `agon verify --model thesis-rig-elastic --property observer-certificate`: the LMI
/// gain checked at 10 000 Sobol points of the region and the 81 polytope vertices. The
/// default designs the gain by a bisection of 19 LMI solves (about 40 s in a debug
/// build), so this runs `--observer-decay 20`: one solve, the gain of `agon observer
/// --method lmi --decay 20`, whose vertex margins the verify run must reproduce. Exit 1
/// exactly when the property fails, and a failing vertex fails it.
#[test]
fn verify_observer_certificate_reports_the_sample_and_the_vertices() {
    let o = agon(&[
        "verify",
        "--model",
        "thesis-rig-elastic",
        "--property",
        "observer-certificate",
        "--observer-decay",
        "20",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!("{e}: {}", stderr(&o));
    });
    let props = v["properties"].as_array().unwrap();
    assert_eq!(props.len(), 1, "{v}");
    let r = &props[0];
    assert_eq!(r["property"], "observer-certificate");
    let status = r["status"].as_str().unwrap();
    assert_eq!(o.status.code(), Some(i32::from(status == "fails")), "{v}");
    let d = &r["details"];
    assert_eq!(d["polytope_vertices"], 81);
    assert!(d["decay_rate"].as_f64().unwrap() > 0.0);
    // far denser than the 13 LMI points (the issue asks for at least 10 times)
    assert!(r["samples"].as_u64().unwrap() >= 130);
    if d["worst_vertex_eigenvalue"].as_f64().unwrap() >= 0.0 {
        assert_eq!(status, "fails", "{v}");
    }
    let q = &r["counterexample"]["point"]["q"];
    let (x, y) = (q[0].as_f64().unwrap(), q[1].as_f64().unwrap());
    assert!(x.abs() + y.abs() <= 0.06 + 1e-12, "{q}");
    // the same gain as agon observer's: the same decay rate and worst vertex
    let obs = observer_json(&["--method", "lmi", "--decay", "20", "--lmi-points", "grid"]);
    assert_eq!(d["decay_rate"], obs["lmi_decay_rate"]);
    let worst_vertex = d["worst_vertex_eigenvalue"].as_f64().unwrap();
    let min_margin = obs["min_vertex_margin"].as_f64().unwrap();
    assert!(
        (worst_vertex + min_margin).abs() <= 1e-9 * min_margin.abs(),
        "{worst_vertex} vs {min_margin}"
    );
    // observer-certificate checks a synthesized gain only when given explicitly, and the
    // decay option only with it
    let o = agon(&[
        "verify",
        "--model",
        "thesis-rig-elastic",
        "--observer-decay",
        "20",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--observer-decay"));
}
