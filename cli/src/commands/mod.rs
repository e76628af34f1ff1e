//! One module per subcommand.

pub mod plant_eval;
pub mod report;

/// Parses `1.0,2,-3e-2` into numbers; `what` names the flag in the error.
pub fn parse_list(what: &str, s: &str) -> anyhow::Result<Vec<f64>> {
    if s.trim().is_empty() {
        return Ok(Vec::new());
    }
    s.split(',')
        .map(|t| {
            let t = t.trim();
            let v: f64 = t
                .parse()
                .map_err(|_| anyhow::anyhow!("{what}: \"{t}\" is not a number (expected comma-separated numbers, e.g. 0.01,0.02)"))?;
            if !v.is_finite() {
                anyhow::bail!("{what}: {t} is not finite (expected finite numbers)");
            }
            Ok(v)
        })
        .collect()
}
