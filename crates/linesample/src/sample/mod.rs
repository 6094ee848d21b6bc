//! Samples: line samples ([`mod@line`]), point samples ([`nearest`]), and the sample patterns of
//! supersampling ([`stratified`], drawn from [`rng`]).

pub mod directed;
pub mod line;
pub mod nearest;
pub mod rng;
pub mod stratified;
