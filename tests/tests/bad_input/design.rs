//! Bad-input cases: design.

use agon_tests::cli::Case;

/// The table.
pub fn cases() -> Vec<Case> {
    vec![]
}
