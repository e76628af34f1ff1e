//! Bad-input cases: args.

use agon_tests::cli::Case;

/// The table.
pub fn cases() -> Vec<Case> {
    vec![]
}
