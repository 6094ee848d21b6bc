//! Samples: line samples ([`line`]) and point samples ([`point`]).

pub mod line;
pub mod point;
