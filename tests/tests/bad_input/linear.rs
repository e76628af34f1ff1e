//! Bad-input cases: the linear solvers `care`, `dare`, `lqr`, `dlqr`, `lqe`, `dlqe` and
//! `place` on JSON problem files (issue 7: key and line in every message, stable
//! kebab-case statuses, honest "ok").

use agon_tests::cli::Case;

/// Double integrator, Q = I, R = 1, one key per line (A on line 2, B 3, Q 4, R 5).
const DI: &str =
    "{\n\"A\": [[0, 1], [0, 0]],\n\"B\": [[0], [1]],\n\"Q\": [[1, 0], [0, 1]],\n\"R\": [[1]]\n}\n";

/// A discrete-time double integrator, Q = I, R = 1.
const DDI: &str =
    "{\n\"A\": [[1, 1], [0, 1]],\n\"B\": [[0], [1]],\n\"Q\": [[1, 0], [0, 1]],\n\"R\": [[1]]\n}\n";

/// Ogata, Modern Control Engineering, Example 10-1 (K = [199, 55, 8]).
const OGATA: &str = "{\n\"A\": [[0, 1, 0], [0, 0, 1], [-1, -5, -6]],\n\"B\": [[0], [0], [1]],\n\"poles\": [[-2, 4], [-2, -4], -10]\n}\n";

/// A problem file with `A` on line 2 and the other keys after it.
fn with_a(a: &str, rest: &str) -> String {
    format!("{{\n\"A\": {a},\n{rest}\n}}\n")
}

/// The estimator problem: xd = A x + w, y = x1 + v (keys A 2, C 3, Q 4, R 5).
fn lqe_file(a: &str, q: &str, r: &str) -> String {
    format!("{{\n\"A\": {a},\n\"C\": [[1, 0]],\n\"Q\": {q},\n\"R\": {r}\n}}\n")
}

/// A deterministic random single-input system of order `n` (LCG, sums of 4 uniforms)
/// with the poles -1, ..., -n: issue 7's "random single-input system".
fn random_single_input(n: usize) -> String {
    let mut seed: u64 = 11;
    let mut next = || {
        (0..4)
            .map(|_| {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .sum::<f64>()
    };
    let a: Vec<String> = (0..n)
        .map(|_| {
            let row: Vec<String> = (0..n).map(|_| format!("{:.6}", next())).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    let b: Vec<String> = (0..n).map(|_| format!("[{:.6}]", next())).collect();
    let p: Vec<String> = (1..=n).map(|i| format!("-{i}")).collect();
    format!(
        "{{\"A\": [{}], \"B\": [{}], \"poles\": [{}]}}",
        a.join(", "),
        b.join(", "),
        p.join(", ")
    )
}

/// The table.
#[allow(clippy::too_many_lines)]
pub fn cases() -> Vec<Case> {
    let json = "--input {dir}/p.json --json";
    let cmd = |c: &str| format!("{c} {json}");
    let nc = |name: &'static str, c: &str, code: i32| Case::new(name, &cmd(c), code);
    vec![
        // ---- care ----
        nc("care-ok", "care", 0).file("p.json", DI).says("\"status\": \"ok\""),
        Case::new("care-text-output", "care --input {dir}/p.json", 0)
            .file("p.json", DI)
            .says("status = \"ok\"")
            .says("residual = "),
        nc("care-bom-accepted", "care", 0)
            .file("p.json", format!("\u{feff}{DI}"))
            .says("\"status\": \"ok\""),
        nc("care-missing-a", "care", 2)
            .file("p.json", "{\"B\": [[1]], \"Q\": [[1]], \"R\": [[1]]}")
            .says("key \"A\" missing"),
        nc("care-missing-q", "care", 2)
            .file("p.json", "{\"A\": [[0]], \"B\": [[1]], \"R\": [[1]]}")
            .says("key \"Q\" missing"),
        nc("care-missing-r", "care", 2)
            .file("p.json", "{\"A\": [[0]], \"B\": [[1]], \"Q\": [[1]]}")
            .says("key \"R\" missing"),
        nc("care-non-square-a", "care", 2)
            .file(
                "p.json",
                with_a("[[0, 1, 0], [0, 0, 1]]", "\"B\": [[0], [1]], \"Q\": [[1]], \"R\": [[1]]"),
            )
            .says("p.json:2: A: must be square, got 2x3"),
        nc("care-ragged-a", "care", 2)
            .file(
                "p.json",
                with_a("[[0, 1], [0]]", "\"B\": [[0], [1]], \"Q\": [[1]], \"R\": [[1]]"),
            )
            .says("p.json:2: A row 1"),
        nc("care-nan-as-string", "care", 2)
            .file(
                "p.json",
                with_a("[[0, \"NaN\"], [0, 0]]", "\"B\": [[0], [1]], \"Q\": [[1]], \"R\": [[1]]"),
            )
            .says("p.json:2: A[0][1]: expected a number, got the string \"NaN\""),
        nc("care-q-wrong-type", "care", 2)
            .file("p.json", DI.replace("[[1, 0], [0, 1]]", "5"))
            .says("p.json:4: Q: expected a matrix"),
        nc("care-row-not-array", "care", 2)
            .file("p.json", DI.replace("[[0], [1]]", "[0, 1]"))
            .says("p.json:3: B[0]")
            .says("not an array"),
        nc("care-empty-matrix", "care", 2)
            .file("p.json", DI.replace("[[1]]", "[]"))
            .says("p.json:5: R: expected a matrix")
            .says("empty array"),
        nc("care-q-wrong-shape", "care", 2)
            .file("p.json", DI.replace("[[1, 0], [0, 1]]", "[[1]]"))
            .says("p.json:4: Q: expected 2x2"),
        nc("care-unknown-key", "care", 2)
            .file("p.json", DI.replace("\"R\"", "\"W\": 1,\n\"R\""))
            .says("p.json:5: W: unknown key"),
        nc("care-empty-file", "care", 2)
            .file("p.json", "")
            .says("p.json:")
            .says("EOF"),
        nc("care-not-json", "care", 2)
            .file("p.json", "hello")
            .says("p.json:1:"),
        nc("care-top-level-array", "care", 2)
            .file("p.json", "[1, 2]")
            .says("expected a JSON object"),
        nc("care-unclosed-array", "care", 2)
            .file("p.json", "{\n\"A\": [[0, 1], [0, 0],\n\"B\": [[0], [1]]\n}\n")
            .says("p.json:"),
        Case::new("care-directory-input", "care --input {dir}", 2).says("cannot read"),
        Case::new("care-missing-file", "care --input {dir}/nope.json", 2)
            .says("nope.json")
            .says("cannot read")
            .never("os error"),
        nc("care-poles-not-used", "care", 2)
            .file("p.json", DI.replace("\"R\"", "\"poles\": [-1, -2],\n\"R\""))
            .says("p.json:5: poles: not used by care"),
        nc("care-r-not-positive", "care", 2)
            .file("p.json", DI.replace("[[1]]", "[[-1]]"))
            .says("p.json:5: R: must be positive definite"),
        nc("care-q-not-symmetric", "care", 2)
            .file("p.json", DI.replace("[[1, 0], [0, 1]]", "[[1, 2], [0, 1]]"))
            .says("p.json:4: Q: must be symmetric"),
        nc("care-g-form-with-b", "care", 2)
            .file("p.json", DI.replace("\"R\": [[1]]", "\"G\": [[0, 0], [0, 1]]"))
            .says("p.json:3: B: not used by the G form"),
        nc("care-s-and-n", "care", 2)
            .file(
                "p.json",
                DI.replace("\"R\"", "\"S\": [[0], [0]],\n\"N\": [[0], [0]],\n\"R\""),
            )
            .says("p.json:6: N: give the cross term as \"S\" or \"N\", not both"),
        // issue 7: a huge A entry is not "not detectable" (Q = I is always detectable)
        nc("care-issue-1e30-b-identity", "care", 0)
            .file(
                "p.json",
                "{\"A\": [[0, 1e30], [0, 0]], \"B\": [[1, 0], [0, 1]], \"Q\": [[1, 0], [0, 1]], \"R\": [[1, 0], [0, 1]]}",
            )
            .says("\"status\": \"ok\"")
            .never("not-detectable"),
        nc("care-issue-1e30-single-input", "care", 0)
            .file(
                "p.json",
                "{\"A\": [[0, 1e30], [0, 0]], \"B\": [[0], [1]], \"Q\": [[1, 0], [0, 1]], \"R\": [[1]]}",
            )
            .says("\"status\": \"ok\"")
            .never("not-detectable"),
        // issue 7: Q = 1e-300 I, R = 1e300 on the (controllable) double integrator
        nc("care-issue-tiny-weights", "care", 0)
            .file(
                "p.json",
                "{\"A\": [[0, 1], [0, 0]], \"B\": [[0], [1]], \"Q\": [[1e-300, 0], [0, 1e-300]], \"R\": [[1e300]]}",
            )
            .says("\"status\": \"ok\"")
            .never("not-stabilizable"),
        nc("care-not-stabilizable", "care", 1)
            .file(
                "p.json",
                "{\"A\": [[1, 0], [0, -1]], \"B\": [[0], [1]], \"Q\": [[1, 0], [0, 1]], \"R\": [[1]]}",
            )
            .says("\"status\": \"not-stabilizable\"")
            .never("NotStabilizable"),
        // CAREX 2.5 at eps = 1e-6: indefinite Q is accepted by care (H-infinity)
        nc("care-indefinite-q-carex-2-5", "care", 0)
            .file(
                "p.json",
                "{\"A\": [[2.999999, 1], [4, 1.999999]], \"B\": [[1], [1]], \"Q\": [[-10.999996, -4.999998], [-4.999998, -1.999998]], \"R\": [[1]]}",
            )
            .says("\"status\": \"ok\""),
        nc("care-repeat-timing", "care", 0)
            .arg("--repeat")
            .arg("3")
            .file("p.json", DI)
            .says("\"median_s\""),
        // ---- dare ----
        nc("dare-ok", "dare", 0).file("p.json", DDI).says("\"status\": \"ok\""),
        nc("dare-missing-r", "dare", 2)
            .file("p.json", DDI.replace(",\n\"R\": [[1]]", ""))
            .says("key \"R\" missing"),
        nc("dare-b-wrong-rows", "dare", 2)
            .file("p.json", DDI.replace("[[0], [1]]", "[[0], [1], [2]]"))
            .says("p.json:3: B: expected 2 rows"),
        nc("dare-not-stabilizable", "dare", 1)
            .file(
                "p.json",
                "{\"A\": [[2, 0], [0, 0.5]], \"B\": [[0], [1]], \"Q\": [[1, 0], [0, 1]], \"R\": [[1]]}",
            )
            .says("\"status\": \"not-stabilizable\""),
        // the discrete twin of the issue's tiny weights: controllable, so never
        // "not-stabilizable"; the closed-loop poles are 1 - 1e-150, i.e. 1 in double
        // precision, so it is solved or ill-conditioned, exit 1 for the latter
        nc("dare-tiny-weights-not-a-false-verdict", "dare", 1)
            .file(
                "p.json",
                "{\"A\": [[1, 1], [0, 1]], \"B\": [[0], [1]], \"Q\": [[1e-300, 0], [0, 1e-300]], \"R\": [[1e300]]}",
            )
            .says("\"status\": \"ill-conditioned\"")
            .never("not-stabilizable"),
        nc("dare-huge-entry-ok", "dare", 0)
            .file(
                "p.json",
                "{\"A\": [[1, 1e30], [0, 1]], \"B\": [[0], [1]], \"Q\": [[1, 0], [0, 1]], \"R\": [[1]]}",
            )
            .says("\"status\": \"ok\""),
        nc("dare-c-not-used", "dare", 2)
            .file("p.json", DDI.replace("\"R\"", "\"C\": [[1, 0]],\n\"R\""))
            .says("p.json:5: C: not used by dare"),
        // ---- lqr ----
        nc("lqr-ok", "lqr", 0).file("p.json", DI).says("\"status\": \"ok\""),
        nc("lqr-indefinite-q", "lqr", 2)
            .file("p.json", DI.replace("[[1, 0], [0, 1]]", "[[1, 0], [0, -1]]"))
            .says("p.json:4: Q: must be positive semidefinite"),
        nc("lqr-indefinite-cross-term", "lqr", 2)
            .file("p.json", DI.replace("\"R\"", "\"S\": [[0], [2]],\n\"R\""))
            .says("p.json:5: S: must be such that [[Q, S], [S^T, R]] is positive semidefinite"),
        nc("lqr-indefinite-cross-term-as-n", "lqr", 2)
            .file("p.json", DI.replace("\"R\"", "\"N\": [[0], [2]],\n\"R\""))
            .says("p.json:5: N: must be such that"),
        nc("lqr-cross-term-ok", "lqr", 0)
            .file("p.json", DI.replace("\"R\"", "\"S\": [[0], [0.5]],\n\"R\""))
            .says("\"status\": \"ok\""),
        nc("lqr-r-zero", "lqr", 2)
            .file("p.json", DI.replace("[[1]]", "[[0]]"))
            .says("p.json:5: R: must be positive definite"),
        nc("lqr-missing-b", "lqr", 2)
            .file("p.json", DI.replace("\"B\": [[0], [1]],\n", ""))
            .says("key \"B\" missing"),
        nc("lqr-g-not-used", "lqr", 2)
            .file("p.json", DI.replace("\"R\"", "\"G\": [[1, 0], [0, 1]],\n\"R\""))
            .says("p.json:5: G: not used by lqr"),
        // ---- dlqr ----
        nc("dlqr-ok", "dlqr", 0).file("p.json", DDI).says("\"status\": \"ok\""),
        nc("dlqr-indefinite-q", "dlqr", 2)
            .file("p.json", DDI.replace("[[1, 0], [0, 1]]", "[[-1, 0], [0, 1]]"))
            .says("p.json:4: Q: must be positive semidefinite"),
        nc("dlqr-poles-not-used", "dlqr", 2)
            .file("p.json", DDI.replace("\"R\"", "\"poles\": [0.5, 0.5],\n\"R\""))
            .says("p.json:5: poles: not used by dlqr"),
        // ---- lqe ----
        nc("lqe-ok", "lqe", 0)
            .file("p.json", lqe_file("[[0, 1], [0, 0]]", "[[1, 0], [0, 1]]", "[[1]]"))
            .says("\"status\": \"ok\"")
            .says("\"L\""),
        nc("lqe-indefinite-process-noise", "lqe", 2)
            .file("p.json", lqe_file("[[0, 1], [0, 0]]", "[[1, 0], [0, -1]]", "[[1]]"))
            .says("p.json:4: Q: must be positive semidefinite"),
        nc("lqe-missing-c", "lqe", 2)
            .file("p.json", "{\"A\": [[0]], \"Q\": [[1]], \"R\": [[1]]}")
            .says("key \"C\" missing"),
        nc("lqe-b-not-used", "lqe", 2)
            .file(
                "p.json",
                lqe_file("[[0, 1], [0, 0]]", "[[1, 0], [0, 1]]", "[[1]],\n\"B\": [[0], [1]]"),
            )
            .says("p.json:6: B: not used by lqe"),
        nc("lqe-g-and-e", "lqe", 2)
            .file(
                "p.json",
                lqe_file(
                    "[[0, 1], [0, 0]]",
                    "[[1, 0], [0, 1]]",
                    "[[1]],\n\"G\": [[1, 0], [0, 1]],\n\"E\": [[1, 0], [0, 1]]",
                ),
            )
            .says("p.json:7: E: give the noise input matrix as \"G\" or \"E\", not both"),
        nc("lqe-s-not-used", "lqe", 2)
            .file(
                "p.json",
                lqe_file("[[0, 1], [0, 0]]", "[[1, 0], [0, 1]]", "[[1]],\n\"S\": [[0], [0]]"),
            )
            .says("p.json:6: S: not used by lqe"),
        // ---- dlqe ----
        nc("dlqe-ok", "dlqe", 0)
            .file("p.json", lqe_file("[[1, 1], [0, 1]]", "[[1, 0], [0, 1]]", "[[1]]"))
            .says("\"status\": \"ok\""),
        nc("dlqe-r-not-positive", "dlqe", 2)
            .file("p.json", lqe_file("[[1, 1], [0, 1]]", "[[1, 0], [0, 1]]", "[[-1]]"))
            .says("p.json:5: R: must be positive definite"),
        nc("dlqe-c-wrong-columns", "dlqe", 2)
            .file(
                "p.json",
                lqe_file("[[1, 1], [0, 1]]", "[[1, 0], [0, 1]]", "[[1]]")
                    .replace("[[1, 0]]", "[[1, 0, 0]]"),
            )
            .says("p.json:3: C (measurement, p x n): expected"),
        // ---- place ----
        nc("place-ok", "place", 0)
            .file("p.json", OGATA)
            .says("\"status\": \"ok\"")
            .says("\"pole_tolerance\""),
        Case::new("place-text-output", "place --input {dir}/p.json", 0)
            .file("p.json", OGATA)
            .says("status = \"ok\""),
        // issue 7: a triple pole with two inputs (K = [[1, 2, 0], [0, 0, 1]] places it)
        nc("place-issue-multiplicity-above-rank", "place", 0)
            .file(
                "p.json",
                "{\"A\": [[0, 1, 0], [0, 0, 0], [0, 0, 0]], \"B\": [[0, 0], [1, 0], [0, 1]], \"poles\": [-1, -1, -1]}",
            )
            .says("\"status\": \"ok\"")
            .never("MultiplicityExceedsRank"),
        // issue 7: n = 30 single input is not "ok" with a pole error of 1e20
        nc("place-issue-random-single-input-30", "place", 1)
            .file("p.json", random_single_input(30))
            .says("\"status\": \"inaccurate\"")
            .never("\"status\": \"ok\""),
        nc("place-uncontrollable", "place", 1)
            .file(
                "p.json",
                "{\"A\": [[1, 0], [0, 2]], \"B\": [[0], [1]], \"poles\": [-1, -2]}",
            )
            .says("\"status\": \"uncontrollable\"")
            .never("Uncontrollable {"),
        // issue 7: a pole given as [re] is named, not "untagged enum Pole"
        nc("place-pole-one-element-array", "place", 2)
            .file("p.json", OGATA.replace("-10]", "[-10]]"))
            .says("p.json:4: poles[2]: expected a number or a [re, im] pair")
            .never("untagged"),
        nc("place-pole-string", "place", 2)
            .file("p.json", OGATA.replace("-10]", "\"nan\"]"))
            .says("p.json:4: poles[2]: expected a number or a [re, im] pair, got the string"),
        nc("place-poles-not-a-list", "place", 2)
            .file("p.json", OGATA.replace("[[-2, 4], [-2, -4], -10]", "-1"))
            .says("p.json:4: poles: expected a list of poles"),
        nc("place-poles-missing", "place", 2)
            .file("p.json", "{\"A\": [[0]], \"B\": [[1]]}")
            .says("key \"poles\" missing"),
        nc("place-poles-empty", "place", 2)
            .file("p.json", OGATA.replace("[[-2, 4], [-2, -4], -10]", "[]"))
            .says("p.json:4: poles: expected n poles"),
        nc("place-poles-wrong-count", "place", 2)
            .file("p.json", OGATA.replace("[[-2, 4], [-2, -4], -10]", "[-1, -2]"))
            .says("p.json:4: poles: expected 3 poles"),
        nc("place-pole-without-conjugate", "place", 2)
            .file("p.json", OGATA.replace("[-2, -4]", "-3"))
            .says("p.json:4: poles[0] imaginary part")
            .says("conjugate"),
        nc("place-q-not-used", "place", 2)
            .file("p.json", OGATA.replace("\"poles\"", "\"Q\": [[1]],\n\"poles\""))
            .says("p.json:4: Q: not used by place"),
        nc("place-b-wrong-rows", "place", 2)
            .file("p.json", OGATA.replace("[[0], [0], [1]]", "[[0], [1]]"))
            .says("p.json:3: B"),
        nc("place-missing-b", "place", 2)
            .file("p.json", "{\"A\": [[0]], \"poles\": [-1]}")
            .says("key \"B\" missing"),
        nc("place-repeat-zero", "place", 2)
            .arg("--repeat")
            .arg("0")
            .file("p.json", OGATA)
            .says("--repeat"),
    ]
}
