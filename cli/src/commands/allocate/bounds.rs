//! The torque bounds of `agon allocate`: from a flag, else the batch file, else the
//! design, each with where it came from, checked by the bounds' own rule and worded
//! for that origin.

use agon_synth::allocation::TorqueBounds;
use agon_synth::BoundsError;

use super::AllocateArgs;
use crate::commands::input::JsonFile;

/// A finite number given to `flag`.
pub(super) fn number(flag: &str, s: &str, unit: &str) -> anyhow::Result<f64> {
    let v: f64 = s.trim().parse().map_err(|_| {
        anyhow::anyhow!("{flag}: \"{s}\" is not a number (expected a torque in {unit})")
    })?;
    if !v.is_finite() {
        anyhow::bail!("{flag}: {s} is not finite (expected a finite torque in {unit})");
    }
    Ok(v)
}

/// A torque bound and where it came from (for messages).
pub(super) struct Bound {
    pub(super) value: f64,
    /// `--tmin`, `FILE:LINE: tmin` or `DESIGN: controller.torque_min`.
    pub(super) origin: String,
    /// Given by the user for this run (flag or batch file), not the design's default.
    pub(super) given: bool,
}

/// The line of `key = ...` in a TOML file's text (for messages naming the design's keys).
fn toml_key_line(text: &str, key: &str) -> Option<usize> {
    text.lines().position(|l| {
        l.trim_start()
            .strip_prefix(key)
            .is_some_and(|rest| rest.trim_start().starts_with('='))
    })
}

/// `DESIGN:LINE: key` for the design file of `args` named `source` in messages (or
/// `DESIGN: key` when the line is not found).
pub(super) fn design_key(args: &AllocateArgs, source: &str, key: &str) -> String {
    let line = args
        .design
        .as_ref()
        .and_then(|p| std::fs::read_to_string(p).ok())
        .and_then(|text| toml_key_line(&text, key.rsplit('.').next().unwrap_or(key)));
    match line {
        Some(l) => format!("{source}:{}: {key}", l + 1),
        None => format!("{source}: {key}"),
    }
}

/// Where the values of a run come from, for messages: the flags, the batch file and
/// the design file.
pub(super) struct Origins<'a> {
    pub(super) args: &'a AllocateArgs,
    pub(super) input: Option<&'a JsonFile>,
    /// The design's name in messages (its path, or the built-in rig's name).
    pub(super) source: &'a str,
}

impl Origins<'_> {
    /// The bound of `flag`, else the batch file's `key`, else the design's `design_name`.
    pub(super) fn bound(
        &self,
        flag: &'static str,
        key: &'static str,
        from_batch: Option<f64>,
        design_value: f64,
        design_name: &str,
    ) -> anyhow::Result<Bound> {
        let given = |value, origin| Bound {
            value,
            origin,
            given: true,
        };
        Ok(
            match (args_value(self.args, flag), from_batch, self.input) {
                (Some(s), _, _) => given(number(flag, s, "N m")?, flag.to_owned()),
                (None, Some(v), Some(f)) => {
                    let origin = match f.key_line(key) {
                        Some(l) => format!("{}:{l}: {key}", f.name),
                        None => format!("{}: {key}", f.name),
                    };
                    given(v, origin)
                }
                _ => Bound {
                    value: design_value,
                    origin: design_key(self.args, self.source, design_name),
                    given: false,
                },
            },
        )
    }
}

/// The bounds' own rule ([`TorqueBounds`]), worded for where each bound came from;
/// `allocate` also needs a finite `tmax`.
pub(super) fn torque_bounds(
    n: usize,
    t_min: &Bound,
    t_max: &Bound,
) -> anyhow::Result<TorqueBounds> {
    Ok(
        match TorqueBounds::uniform(n, t_min.value, t_max.value)
            .and_then(|b| b.require_finite_upper().map(|()| b))
        {
            Ok(b) => b,
            Err(BoundsError::Negative { .. }) => anyhow::bail!(
                "{}: {} N m is negative: expected a torque >= 0 (a tendon can only pull)",
                t_min.origin,
                t_min.value
            ),
            Err(BoundsError::Unbounded { .. }) => {
                anyhow::bail!("{}: expected a finite torque (N m)", t_max.origin)
            }
            Err(BoundsError::Crossed { .. }) => {
                let (blame, other, what) = if t_min.given || !t_max.given {
                    (t_min, t_max, "exceeds the largest torque")
                } else {
                    (t_max, t_min, "is below the smallest torque")
                };
                anyhow::bail!(
                    "{}: {} N m {what} {} N m ({}): expected tmin <= tmax",
                    blame.origin,
                    blame.value,
                    other.value,
                    other.origin
                );
            }
            Err(e) => anyhow::bail!("{} / {}: {e}", t_min.origin, t_max.origin),
        },
    )
}

fn args_value<'a>(args: &'a AllocateArgs, flag: &str) -> Option<&'a String> {
    match flag {
        "--tmin" => args.tmin.as_ref(),
        "--tmax" => args.tmax.as_ref(),
        _ => None,
    }
}
