//! agon-synth.
