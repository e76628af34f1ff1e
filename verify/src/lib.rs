//! agon-verify.
