//! One integration-test binary (links once on two cores); each module tests
//! one part of the crate through its public interface.

mod analog;
mod digital;
mod dsp;
mod experiments;
