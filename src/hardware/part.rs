//! The seam every kind of part plugs into: the [`PartKind`] trait its
//! chip-file section implements, and what a kind is given besides its own
//! section: the chip file's header ([`ChipHeader`]: name, number of parts,
//! host), the [`Deployment`] and the golden vectors' [`VectorPath`].
//!
//! This module, like everything a kind imports (`check`, `host`, `cost`,
//! `vectors`, `overflow`), names no kind of part: the kinds import it, and
//! only [`crate::hardware::registry`] lists them.

use std::fmt::Debug;
use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::host::HostSpec;
use super::implementation::{Implementation, ImplementationKind};
use super::vectors::{VectorModel, VectorPath};
use crate::net::Network;
use crate::predict::{ObjectKind, RhoTable};
use crate::{Error, Result};

/// The most parts a deployment may use.
pub const MAX_PARTS: u32 = 1024;

/// How many parts the deployment uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Parts {
    /// Exactly this many (modules are split between them).
    Exactly(u32),
    /// As many as the mapping needs, up to this many.
    AsNeeded(u32),
}

impl Parts {
    /// The largest number of parts allowed.
    pub fn max(&self) -> u32 {
        match *self {
            Parts::Exactly(n) | Parts::AsNeeded(n) => n,
        }
    }
}

/// What is deployed: the trained network, the object, the sampling period,
/// the normalisation, and the seed of any random draw (chip instances,
/// analog noise).
#[derive(Clone, Debug)]
pub struct Deployment {
    /// The trained network (one serves every module).
    pub network: Network,
    /// Planar (9 modules) or spatial (18).
    pub kind: ObjectKind,
    /// Sampling period, seconds.
    pub period: f64,
    /// Normalisation factors per DOF.
    pub rho: RhoTable,
    /// Seed of the chip instance (fixed-pattern effects) and of read noise.
    pub seed: u64,
}

/// What a kind of part reads of its chip file besides its own section.
pub trait ChipHeader {
    /// Part name (`TI TMS320C25`).
    fn name(&self) -> &str;
    /// How many of it the deployment uses.
    fn parts(&self) -> Parts;
    /// The processor that runs what the part cannot, if the file names one.
    fn host(&self) -> Option<&HostSpec>;
}

/// A chip file's header, owned (what a golden-vector model keeps).
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// Part name.
    pub name: String,
    /// How many of it the deployment uses.
    pub parts: Parts,
    /// The host processor, if any.
    pub host: Option<HostSpec>,
}

impl Header {
    /// A copy of `chip`'s header.
    pub fn of(chip: &dyn ChipHeader) -> Self {
        Header {
            name: chip.name().to_string(),
            parts: chip.parts(),
            host: chip.host().cloned(),
        }
    }
}

impl ChipHeader for Header {
    fn name(&self) -> &str {
        &self.name
    }
    fn parts(&self) -> Parts {
        self.parts
    }
    fn host(&self) -> Option<&HostSpec> {
        self.host.as_ref()
    }
}

/// A kind of part, as its chip-file section describes it: the section's
/// type implements this trait, and one line of
/// [`crate::hardware::registry`] names it with the variant the chip file
/// uses (`part: Dsp((...))`). The planner, the golden vectors and the
/// conformance suite reach every kind through that registry.
pub trait PartKind:
    Clone + Debug + PartialEq + Serialize + DeserializeOwned + Send + Sync + 'static
{
    /// The prefix of this kind's field paths in errors and in `sources`
    /// (`dsp`); also the kind its golden vectors' manifest records.
    const PREFIX: &'static str;
    /// How reports name an implementation of this kind.
    const IMPLEMENTATION: ImplementationKind;
    /// The kind in a few words, for messages (`an analog array`).
    const DESCRIPTION: &'static str;
    /// The conformance suite's ceiling on the position RMS loss (in % of the
    /// working range) of every shipped chip file of this kind: fixed here,
    /// independent of the tolerance a model declares from its own error, so
    /// that a model made worse is still caught.
    const CONFORMANCE_CEILING_PCT: f64;
    /// Whether the kind writes golden vectors ([`PartKind::vectors`]).
    const VECTORS: bool = false;

    /// Checks every field of the section; `prefix` is its field path.
    fn validate(&self, source: &str, prefix: &str) -> Result<()>;

    /// The implementation of `deployment` on the part (`path` is the chip
    /// file, for errors and reports).
    fn build(
        &self,
        chip: &dyn ChipHeader,
        path: Option<&Path>,
        deployment: &Deployment,
    ) -> Result<Box<dyn Implementation>>;

    /// The golden-vector model of `path` on the part; `source` names the
    /// chip file in errors. A kind without a bit-exact result has none.
    fn vectors(
        &self,
        chip: &Header,
        path: VectorPath,
        source: &str,
    ) -> Result<Box<dyn VectorModel>> {
        let _ = (chip, path);
        Err(Error::Unsupported(format!(
            "{source}: {} has no bit-exact result to write golden vectors of",
            Self::DESCRIPTION
        )))
    }
}
