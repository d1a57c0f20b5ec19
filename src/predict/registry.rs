//! The predictors this build knows: the one list of them, as
//! [`crate::hardware::registry`] is for kinds of part. Each line names a
//! [`Method`] variant and the type that implements [`Predictor`] for it
//! (its `--method` name, its report title, whether it is a filter, its host
//! operation count from the model's shape, its constructor); [`Method`],
//! [`Method::ALL`] and every property of a method are generated from the
//! list, so nothing outside it and the predictors' own types matches on a
//! method.
//!
//! A new predictor is one module under `src/predict/` whose type implements
//! [`Predictor`], and one line here (docs/architecture.md, "How to add a
//! predictor").

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

pub use super::method::Predictor;
use super::method::{HostOperations, OnlineConfig, OnlinePredictor};
use crate::{Error, Result};

/// What a [`Predictor`] says of itself, as values (one per method).
struct Entry {
    name: &'static str,
    title: &'static str,
    filter: bool,
    paper_module: bool,
    needs_network: bool,
    host_operations: fn(&[usize]) -> HostOperations,
    build: for<'a> fn(&OnlineConfig<'a>) -> Result<Box<dyn OnlinePredictor + 'a>>,
}

impl Entry {
    const fn of<P: Predictor>() -> Entry {
        Entry {
            name: P::NAME,
            title: P::TITLE,
            filter: P::FILTER,
            paper_module: P::PAPER_MODULE,
            needs_network: P::NEEDS_NETWORK,
            host_operations: P::host_operations,
            build: P::build,
        }
    }
}

// Generates [`Method`], [`Method::ALL`] and the entries from the list.
macro_rules! methods {
    ($($(#[$doc:meta])* $variant:ident($ty:ty),)+) => {
        /// A predictor, named as `--method` names it; the list is
        /// `predict/registry.rs`'s.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        #[serde(rename_all = "kebab-case")]
        pub enum Method {
            $($(#[$doc])* $variant,)+
        }

        impl Method {
            /// Every method, in the order of the list (the report's order).
            pub const ALL: [Method; [$(Method::$variant),+].len()] = [$(Method::$variant),+];
        }

        /// The entry of every method, indexed by the variant.
        const ENTRIES: [Entry; Method::ALL.len()] = [$(Entry::of::<$ty>(),)+];
    };
}

methods! {
    /// The paper's conditioning modules with the trained network.
    Network(super::methods::Network),
    /// The paper's conditioning modules with the paper's cubic (Appendix A).
    Cubic(super::methods::Cubic),
    /// The paper's conditioning modules with exact cubic extrapolation.
    ExactCubic(super::methods::ExactCubic),
    /// Least-squares line through the six-sample window.
    LsLine(super::methods::LsLine),
    /// Least-squares parabola through the six-sample window.
    LsQuadratic(super::methods::LsQuadratic),
    /// Least-squares cubic through the six-sample window.
    LsCubic(super::methods::LsCubic),
    /// The critically damped alpha-beta-gamma (g-h-k) tracker.
    Abg(super::methods::Abg),
    /// The constant-velocity Kalman filter.
    KalmanCv(super::methods::KalmanCv),
    /// The constant-acceleration Kalman filter.
    KalmanCa(super::methods::KalmanCa),
}

/// How many of [`Method::ALL`] are not paper modules.
const CLASSICAL_COUNT: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < ENTRIES.len() {
        if !ENTRIES[i].paper_module {
            n += 1;
        }
        i += 1;
    }
    n
};

impl Method {
    /// The classical predictors (every method that does not run the
    /// paper's modules), in the order of the list: the f64 rows a report
    /// shows after the chips.
    pub const CLASSICAL: [Method; CLASSICAL_COUNT] = {
        let mut out = [Method::ALL[0]; CLASSICAL_COUNT];
        let (mut i, mut n) = (0, 0);
        while i < ENTRIES.len() {
            if !ENTRIES[i].paper_module {
                out[n] = Method::ALL[i];
                n += 1;
            }
            i += 1;
        }
        out
    };

    fn entry(self) -> &'static Entry {
        &ENTRIES[self as usize]
    }

    /// The name `--method` takes (`ls-line`, ...).
    pub fn name(self) -> &'static str {
        self.entry().name
    }

    /// How a report names it (`least-squares line`).
    pub fn title(self) -> &'static str {
        self.entry().title
    }

    /// Whether it runs the paper's conditioning modules with a displacement
    /// map (and so takes the normalisation factors rho).
    pub fn is_paper_module(self) -> bool {
        self.entry().paper_module
    }

    /// Whether it needs the trained network.
    pub fn needs_network(self) -> bool {
        self.entry().needs_network
    }

    /// Whether it carries a state along a segment (a filter) rather than
    /// seeing the six-sample window only.
    pub fn is_filter(self) -> bool {
        self.entry().filter
    }

    /// Operations of one step ahead for an object of `dofs` DOFs on the
    /// host ([`HostOperations`]), the network (where the method runs one)
    /// of `network_shape`; each predictor's count is documented on its type
    /// in [`super::methods`].
    pub fn host_operations(self, network_shape: &[usize], dofs: usize) -> HostOperations {
        (self.entry().host_operations)(network_shape).scaled(dofs)
    }

    /// The predictor for `config` ([`super::online::build`] checks the
    /// horizon first).
    pub(super) fn construct<'a>(
        self,
        config: &OnlineConfig<'a>,
    ) -> Result<Box<dyn OnlinePredictor + 'a>> {
        (self.entry().build)(config)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
                Error::invalid(
                    "method",
                    format!("{s:?}"),
                    format!("expected one of {}", names.join(", ")),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kebab case of a variant's name as serde writes it.
    fn serde_name(m: Method) -> String {
        serde_json::to_string(&m)
            .unwrap()
            .trim_matches('"')
            .to_string()
    }

    #[test]
    fn every_name_is_the_variants_serde_name_and_unique() {
        for m in Method::ALL {
            assert_eq!(m.name(), serde_name(m), "{m:?}");
            assert_eq!(
                Method::ALL.iter().filter(|n| n.name() == m.name()).count(),
                1
            );
            assert_eq!(Method::ALL[m as usize], m);
        }
        // Broken case: a name that is not the variant's does not match.
        assert_ne!(serde_name(Method::KalmanCv), "kalman_cv");
    }

    #[test]
    fn the_classical_rows_are_the_methods_without_the_paper_modules() {
        // The report's six classical rows (the list), by hand.
        let want = [
            Method::LsLine,
            Method::LsQuadratic,
            Method::LsCubic,
            Method::Abg,
            Method::KalmanCv,
            Method::KalmanCa,
        ];
        assert_eq!(Method::CLASSICAL, want);
        assert!(Method::CLASSICAL.iter().all(|m| !m.is_paper_module()));
        // Broken case: the paper's cubic is a module, not a classical row.
        assert!(!Method::CLASSICAL.contains(&Method::Cubic));
    }
}
