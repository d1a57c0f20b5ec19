//! The commands of the command-line tool, as library functions that take a
//! validated configuration: the binary only parses flags into these.

pub mod analog;
pub mod compare;
pub mod predict;
pub mod train;
pub mod vectors;
