//! Closed forms shared by the verify tests.

/// `lambda_min` of the 2-link arm's `M(q2)` in closed form (Spong, Hutchinson,
/// Vidyasagar 2006, sec. 7.4.1, with l = m = 1, lc = 0.5, I = 1/12):
/// `M = [[a + 2b cos q2, c + b cos q2], [c + b cos q2, c]]`.
pub fn lambda_min_2link(q2: f64) -> f64 {
    let (a, b, c) = (0.25 + 1.0 + 0.25 + 2.0 / 12.0, 0.5, 0.25 + 1.0 / 12.0);
    let cs = q2.cos();
    let tr = a + c + 2.0 * b * cs;
    let det = (a + 2.0 * b * cs) * c - (c + b * cs).powi(2);
    (tr - (tr * tr - 4.0 * det).sqrt()) / 2.0
}
