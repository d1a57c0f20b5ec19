//! The chip files of one run, each read once ([`ChipSet::load`]): the
//! loaded chips that the run's rows share (with their hash, for the
//! report's metadata) and the files that could not be loaded, in the order
//! given. A command loads its set before it estimates its work and hands
//! the same set to the harness and to the report, so no layer reads a chip
//! file again.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;

use crate::hardware::chip_file::{ChipFile, LoadedChip};

use super::Failure;

/// One chip file of a run, as read.
#[derive(Clone, Debug)]
pub struct ChipEntry {
    /// The file as given.
    pub path: PathBuf,
    /// SHA-256 of its bytes, when they could be read as text.
    pub sha256: Option<String>,
    /// The loaded chip, or why it could not be loaded.
    pub loaded: Result<Arc<LoadedChip>, String>,
}

/// The chip files of a run, each read once, in the order given.
#[derive(Clone, Debug, Default)]
pub struct ChipSet {
    /// One entry per file.
    pub entries: Vec<ChipEntry>,
}

impl ChipSet {
    /// Reads, hashes, parses and validates every file of `paths` once,
    /// the files in parallel (each on its own; kept in the order given).
    pub fn load(paths: &[PathBuf]) -> ChipSet {
        ChipSet {
            entries: paths.par_iter().map(|p| Self::entry(p)).collect(),
        }
    }

    fn entry(path: &Path) -> ChipEntry {
        let read = ChipFile::read(path);
        ChipEntry {
            path: read.path,
            sha256: read.sha256,
            loaded: read.loaded.map(Arc::new).map_err(|e| e.to_string()),
        }
    }

    /// A set of chips already loaded (a command that loaded one file for
    /// its own use, as `sweep` does its base).
    pub fn of_loaded(chips: impl IntoIterator<Item = LoadedChip>) -> ChipSet {
        ChipSet {
            entries: chips
                .into_iter()
                .map(|c| ChipEntry {
                    path: c.path.clone(),
                    sha256: c.sha256.clone(),
                    loaded: Ok(Arc::new(c)),
                })
                .collect(),
        }
    }

    /// The chips that loaded, in order.
    pub fn loaded(&self) -> impl Iterator<Item = &Arc<LoadedChip>> {
        self.entries.iter().filter_map(|e| e.loaded.as_ref().ok())
    }

    /// The files that did not load, with why.
    pub fn failures(&self) -> Vec<Failure> {
        self.entries
            .iter()
            .filter_map(|e| {
                e.loaded.as_ref().err().map(|error| Failure {
                    chip_file: e.path.clone(),
                    error: error.clone(),
                })
            })
            .collect()
    }

    /// The paths, in order.
    pub fn paths(&self) -> Vec<PathBuf> {
        self.entries.iter().map(|e| e.path.clone()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::{HarnessConfig, Source};
    use crate::motion::Scenario;

    fn shipped(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("chips")
            .join(name)
    }

    #[test]
    fn a_file_is_hashed_from_the_bytes_read_even_when_it_does_not_parse() {
        let dir = tempfile::tempdir().unwrap();
        let abc = dir.path().join("abc.ron");
        std::fs::write(&abc, "abc").unwrap();
        let abd = dir.path().join("abd.ron");
        std::fs::write(&abd, "abd").unwrap();
        let set = ChipSet::load(&[abc.clone(), abd, dir.path().join("none.ron")]);
        // FIPS 180-2's test vector of "abc".
        let abc_sha = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
        assert_eq!(set.entries[0].sha256.as_deref(), Some(abc_sha));
        // Broken case: other bytes, another hash.
        assert_ne!(set.entries[1].sha256.as_deref(), Some(abc_sha));
        // Not read at all: no hash; every file is a failure, in order.
        assert_eq!(set.entries[2].sha256, None);
        let failures = set.failures();
        assert_eq!(failures.len(), 3);
        assert_eq!(failures[0].chip_file, abc);
        assert!(
            failures[0].error.contains("abc.ron:1:"),
            "{}",
            failures[0].error
        );
        assert_eq!(set.loaded().count(), 0);
    }

    #[test]
    fn a_shipped_file_loads_once_with_the_hash_of_its_bytes() {
        let path = shipped("ti-tms320c25.ron");
        let set = ChipSet::load(std::slice::from_ref(&path));
        let chip = set.loaded().next().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(
            chip.sha256.as_deref(),
            Some(&*crate::io::sha256_hex(&bytes))
        );
        assert_eq!(set.entries[0].sha256, chip.sha256);
        assert_eq!(chip.chip.name, "TI TMS320C25");
    }

    #[test]
    fn every_row_of_a_chip_shares_the_one_loaded_copy() {
        let set = ChipSet::load(&[shipped("ti-tms320c25.ron")]);
        let config = HarnessConfig {
            chips: set.paths(),
            loaded_chips: vec![],
            scenarios: vec![Scenario::resolve("circle").unwrap()],
            network: crate::net::load_model(None).unwrap().1,
            period: None,
            vision_latency: 0.0,
            seed: 0,
            noise: None,
            include_cubic_references: true,
            chips_sampled: 1,
        };
        let report = crate::harness::run_loaded(&config, &set, false).unwrap();
        let loaded = set.loaded().next().unwrap();
        let rows: Vec<_> = report
            .implementations
            .iter()
            .filter(|r| r.chip_file.is_some())
            .collect();
        // The network and the three FIR programs of the DSP.
        assert_eq!(rows.len(), 4);
        for r in &rows {
            assert!(Arc::ptr_eq(r.chip.as_ref().unwrap(), loaded), "{}", r.name);
        }
        // The references have none.
        assert!(report.implementations[0].chip.is_none());
        // The sources of a run of the set are its chips, not new reads.
        let own = crate::harness::own_predictor_sources(&[Source::Chip(loaded.clone())]);
        assert_eq!(own.len(), 3);
    }
}
