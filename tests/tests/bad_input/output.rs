//! Bad-input cases: output.

use agon_tests::cli::Case;

/// The table.
pub fn cases() -> Vec<Case> {
    vec![]
}
