//! agon-reports.
