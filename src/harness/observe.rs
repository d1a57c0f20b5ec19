//! The fixed-point profile as an observer of the harness's pass: the
//! windows each chip row's instance 0 predicted from, profiled by the
//! part's kind ([`crate::hardware::part::PartKind::profile`]) with the
//! deployment of each track.

use std::sync::Arc;

use super::{Common, ImplementationReport, track};
use crate::Result;
use crate::hardware::chip_file::LoadedChip;
use crate::hardware::profile::{ChipProfile, Profile, ProfileRun, Unprofiled};
use crate::hardware::{self, Deployment};

/// The fixed-point profile as it is observed over a run: each chip row's
/// kind profiles the windows its instance 0 predicted from, track by track
/// (a part's own predictor, such as a DSP's FIR program, runs other stages
/// and says so instead of showing the network's).
#[derive(Default)]
pub(crate) struct ProfileObserver {
    pub profile: Profile,
    /// The profiles computed so far, by chip (the `Arc` the rows share).
    done: Vec<(Arc<LoadedChip>, ChipProfile)>,
}

impl ProfileObserver {
    /// Adds `report`'s row from its runs over `tracks`.
    pub fn row(
        &mut self,
        report: &ImplementationReport,
        runs: &[&track::TrackRun],
        tracks: &[track::Track],
        common: &Common,
    ) -> Result<()> {
        let reason = match &report.chip {
            None if report.kind == hardware::ImplementationKind::REFERENCE => {
                "f64 reference on the host: no fixed-point format".to_string()
            }
            None => "no chip file: no fixed-point format".to_string(),
            // A part's own program (a DSP's least-squares FIR) runs other
            // stages than the network's plan: the plan's profile is not its.
            Some(_) if report.method != crate::predict::Method::Network.name() => format!(
                "{} program: its fixed-point stages are not profiled (its overflows and \
                 saturations are in the row's counters); the profile of the part's network is \
                 under its network row",
                report.method
            ),
            Some(chip) => {
                let found = self.done.iter().find(|(c, _)| Arc::ptr_eq(c, chip));
                let chip_profile = match found {
                    Some((_, p)) => p.clone(),
                    None => {
                        let runs: Vec<ProfileRun> = tracks
                            .iter()
                            .zip(runs)
                            .map(|(t, r)| ProfileRun {
                                deployment: deployment_of(t, common, common.seed),
                                windows: r.windows.clone(),
                            })
                            .collect();
                        let p = chip.chip.profile(Some(&chip.path), &runs)?;
                        self.done.push((chip.clone(), p.clone()));
                        p
                    }
                };
                match chip_profile {
                    ChipProfile::Profiled(mut ip) => {
                        ip.name = report.name.clone();
                        self.profile.implementations.push(*ip);
                        return Ok(());
                    }
                    ChipProfile::NotFixedPoint(reason) => reason,
                }
            }
        };
        self.profile.without.push(Unprofiled {
            name: report.name.clone(),
            reason,
        });
        Ok(())
    }
}

/// The deployment of the network on `track` with instance seed `seed`: on
/// the smallest module layout that holds the track's DOFs, the factors of a
/// padded column (always zero, never scored: see [`crate::predict::window`])
/// those of the first DOF.
pub(crate) fn deployment_of(track: &track::Track, common: &Common, seed: u64) -> Deployment {
    let kind = track.dofs.layout();
    Deployment {
        network: common.network.clone(),
        kind,
        period: track.period,
        rho: padded_rho(&track.rho, kind),
        seed,
    }
}

/// `rho` (one entry per DOF of a set) for the module layout `kind`: the
/// columns a set is padded with (always zero, never scored) take the first
/// DOF's factors.
pub(crate) fn padded_rho(
    rho: &crate::predict::RhoTable,
    kind: crate::predict::ObjectKind,
) -> crate::predict::RhoTable {
    let mut rho = rho.clone();
    if let Some(&first) = rho.0.first() {
        rho.0.resize(rho.0.len().max(kind.dofs().len()), first);
    }
    rho
}
