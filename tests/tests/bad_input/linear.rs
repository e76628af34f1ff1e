//! Bad-input cases: linear.

use agon_tests::cli::Case;

/// The table.
pub fn cases() -> Vec<Case> {
    vec![]
}
