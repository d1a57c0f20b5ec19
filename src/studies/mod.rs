//! Studies above the harness: what users ask of a part beyond one report
//! row (here, the effective number of bits of the analog array, [`enob`]).

pub mod enob;
