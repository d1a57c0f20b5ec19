//! Running a report's sources over its tracks on the thread pool: the
//! (source, instance, track) runs are independent and of very uneven cost
//! (a fixed-point DSP emulated over a measured file takes hundreds of times
//! a classical filter's run), so they are started costliest first, each
//! thread taking the next one as it comes free, and their results are put
//! back in their fixed order; each source's row is then summarised in
//! parallel too. Nothing depends on which thread ran what, so the result is
//! the same bits on any thread count.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::observe::ProfileObserver;
use super::{
    Common, Failure, ImplementationReport, InstanceSpread, Source, SpreadStats, bootstrap,
    instance_seed, metrics, run_one, summarise, track,
};
use crate::hardware::profile::Profile;
use crate::{Error, Result};

/// `f` over `items`, in the order of `items`, run on the current pool with
/// the costliest items (by `cost`; ties in their order) started first and
/// each thread taking the next item as it comes free: the longest run is
/// not left to start last, when the other threads have nothing left to do.
pub(crate) fn map_costliest_first<T, R>(
    items: &[T],
    cost: impl Fn(&T) -> u64,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R>
where
    T: Sync,
    R: Send,
{
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(cost(&items[i])));
    let next = AtomicUsize::new(0);
    let threads = rayon::current_num_threads().clamp(1, items.len().max(1));
    let mut done: Vec<(usize, R)> = (0..threads)
        .into_par_iter()
        .with_max_len(1)
        .flat_map_iter(|_| {
            let mut mine = Vec::new();
            loop {
                let n = next.fetch_add(1, Ordering::Relaxed);
                let Some(&i) = order.get(n) else {
                    break;
                };
                mine.push((i, f(&items[i])));
            }
            mine
        })
        .collect();
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// What one source's runs come to.
enum Row {
    /// A chip that failed.
    Failed(Failure),
    /// A reference that failed: the whole run fails.
    Broken(Error),
    /// Its summary.
    Summary(Box<ImplementationReport>),
}

impl Source {
    /// What one run of it costs, relative to a step of an f64 row: its
    /// part kind's weight-visit cost (`visit_cost` of the kind's identity,
    /// what the work budget counts) for a part, 1 for a row on the host.
    fn run_cost(&self) -> u64 {
        match self {
            Source::Chip(c) | Source::ChipMethod(c, _) => c.chip.part.kind().identity().visit_cost,
            _ => 1,
        }
    }
}

/// Runs every source (every instance of an analog part) over every track,
/// in parallel but in a fixed order, and summarises each source into one
/// row; a chip that fails goes to `failures`. With `common.profile`, also
/// the fixed-point profile of the rows, observed over the windows each
/// chip's instance 0 predicted from.
pub(crate) fn run_sources(
    sources: &[Source],
    tracks: &[track::Track],
    common: &Common,
    failures: &mut Vec<Failure>,
) -> Result<(Vec<ImplementationReport>, Option<Profile>)> {
    // (source, instance, track) in a fixed order; the results come back in
    // it, so the result does not depend on the thread count.
    let counts: Vec<usize> = sources
        .iter()
        .map(|s| s.instances(common.chips_sampled))
        .collect();
    let n_tracks = tracks.len();
    let triples: Vec<(usize, usize, usize)> = (0..sources.len())
        .flat_map(|i| (0..counts[i]).flat_map(move |k| (0..n_tracks).map(move |j| (i, k, j))))
        .collect();
    let cost = |&(i, _, j): &(usize, usize, usize)| {
        sources[i]
            .run_cost()
            .saturating_mul(tracks[j].measured.len() as u64)
    };
    let runs: Vec<Result<track::TrackRun>> = map_costliest_first(&triples, cost, |&(i, k, j)| {
        crate::placement::task_started();
        let seed = instance_seed(common.seed, k);
        let observe = common.profile && k == 0 && sources[i].chip().is_some();
        run_one(&sources[i], &tracks[j], common, seed, observe)
    });
    let starts: Vec<usize> = counts
        .iter()
        .scan(0, |start, &c| {
            let s = *start;
            *start += c * n_tracks;
            Some(s)
        })
        .collect();
    let rows: Vec<Row> = (0..sources.len())
        .into_par_iter()
        .with_max_len(1)
        .map(|i| {
            let mine = &runs[starts[i]..starts[i] + counts[i] * n_tracks];
            summarise_source(&sources[i], mine, counts[i], n_tracks, common)
        })
        .collect();
    let mut implementations = Vec::new();
    let mut profile = common.profile.then(ProfileObserver::default);
    for (i, row) in rows.into_iter().enumerate() {
        let report = match row {
            Row::Failed(f) => {
                failures.push(f);
                continue;
            }
            Row::Broken(e) => return Err(e),
            Row::Summary(report) => *report,
        };
        if let Some(p) = &mut profile {
            let ok: Vec<&track::TrackRun> = runs[starts[i]..starts[i] + n_tracks]
                .iter()
                .filter_map(|r| r.as_ref().ok())
                .collect();
            p.row(&report, &ok, tracks, common)?;
        }
        implementations.push(report);
    }
    // The runs' buffers are freed on the pool too: on one thread, freeing
    // them all took a few per cent of a report's time.
    runs.into_par_iter().with_max_len(1).for_each(drop);
    Ok((implementations, profile.map(|p| p.profile)))
}

/// One source's row from its runs (`count` instances x `n_tracks` tracks,
/// instance by instance).
fn summarise_source(
    source: &Source,
    mine: &[Result<track::TrackRun>],
    count: usize,
    n_tracks: usize,
    common: &Common,
) -> Row {
    if let Some(Err(e)) = mine.iter().find(|r| r.is_err()) {
        return match source {
            Source::Chip(c) | Source::ChipMethod(c, _) => Row::Failed(Failure {
                chip_file: c.path.clone(),
                error: e.to_string(),
            }),
            _ => Row::Broken(Error::Unsupported(format!(
                "the float reference failed: {e}"
            ))),
        };
    }
    let ok: Vec<&track::TrackRun> = mine.iter().filter_map(|r| r.as_ref().ok()).collect();
    let method = source.method();
    let shape = common.network.shape();
    let mut report = summarise(&ok, common.vision_latency, method, &shape);
    if let Some(e) = &mut report.error_vs_next {
        report.scored_steps = bootstrap::scored_steps(&ok);
        (e.position_rms_mm_ci95, e.orientation_rms_deg_ci95) =
            bootstrap::intervals_of(&report.scored_steps, common.seed);
    }
    if count > 1 {
        let per_instance: Vec<f64> = ok
            .chunks(n_tracks)
            .map(|runs| {
                let mut loss = metrics::AccuracyAccumulator::default();
                for r in runs {
                    loss.merge(&r.loss);
                }
                loss.stats().position.rms_pct
            })
            .collect();
        let first = summarise(&ok[..n_tracks], common.vision_latency, method, &shape);
        report.latency = first.latency;
        report.budget = first.budget;
        report.notes = first.notes;
        report.instances = Some(InstanceSpread {
            count,
            position_rms_pct: SpreadStats::of(&per_instance),
        });
    }
    report.chip = source.chip().cloned();
    Row::Summary(Box::new(report))
}

#[cfg(test)]
mod tests {
    use super::map_costliest_first;
    use std::sync::Mutex;

    /// On one thread the runs start in the order of falling cost (ties in
    /// their own order), and on any thread count the results come back in
    /// the items' order. Broken case: the items' own order is not the cost
    /// order, so a map that ran them as listed would fail the first check.
    #[test]
    fn costliest_start_first_and_results_keep_their_order() {
        let items: Vec<u64> = vec![3, 50, 1, 50, 7, 0, 20];
        let by_cost = vec![1, 3, 6, 4, 0, 2, 5];
        assert_ne!(by_cost, (0..items.len()).collect::<Vec<_>>());
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let started = Mutex::new(Vec::new());
            let out = pool.install(|| {
                map_costliest_first(
                    &items,
                    |&c| c,
                    |&c| {
                        started.lock().unwrap().push(c);
                        c * 2
                    },
                )
            });
            assert_eq!(out, items.iter().map(|c| c * 2).collect::<Vec<_>>());
            if threads == 1 {
                let order: Vec<u64> = by_cost.iter().map(|&i| items[i]).collect();
                assert_eq!(*started.lock().unwrap(), order);
            }
        }
        assert!(map_costliest_first(&[] as &[u64], |&c| c, |&c| c).is_empty());
    }
}
