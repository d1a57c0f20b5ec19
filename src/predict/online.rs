//! Every predictor the tool runs behind one object-safe trait fed one sample
//! at a time: [`build`] makes the one a [`Method`] names, through the
//! registry ([`super::registry`]: the paper's network and cubic, the exact
//! cubic, the least-squares window fits, the alpha-beta-gamma tracker and the
//! Kalman filters). What a predictor is ([`OnlinePredictor`],
//! [`OnlineConfig`], [`HostOperations`], [`ClassicalParams`]) is
//! [`super::method`]'s, below the list.

pub use super::method::{
    ClassicalParams, GroupParams, HostOperations, OnlineConfig, OnlinePredictor,
};
pub use super::registry::Method;
use crate::{Error, Result};

/// Builds the predictor `method` for `config` (through the registry,
/// [`super::registry`]).
pub fn build<'a>(
    method: Method,
    config: &OnlineConfig<'a>,
) -> Result<Box<dyn OnlinePredictor + 'a>> {
    if config.horizon == 0 {
        return Err(Error::invalid(
            "predictor",
            "horizon",
            "0 periods: must be at least 1",
        ));
    }
    method.construct(config)
}
