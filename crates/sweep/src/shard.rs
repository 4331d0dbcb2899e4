//! Sharded runs: one shard's units into `DIR/shards/I/` ([`run_shard`],
//! `judder sweep --shard I/N`), and the merge of every shard into exactly
//! the files of the unsharded run ([`merge_shards`], `judder merge DIR`).
//!
//! A shard is a checkpoint store of its own (`DIR/shards/I/.partial`,
//! locked, resumable) holding the units I, I + N, I + 2N, … of the plan
//! (see [`Shard`]), and a record, `DIR/shards/I/shard.json`
//! ([`ShardDoc`]): the sweep it belongs to (fingerprint, the resolved sweep
//! file and its parameter document, so that the merge needs neither), I, N,
//! its units and whether it is complete. It writes nothing else. The merge
//! checks every record (present, complete, of the same sweep and the same
//! N) and every unit's checkpoint before it writes anything, then streams
//! the units in order through [`merge::merge_map`] with a store view that
//! reads unit k from shard k mod N: the files are the unsharded run's,
//! byte for byte, but for summary.json's `run`, which records the shards.

use std::path::Path;
use std::time::Instant;

use judder_results::{SHARD_JSON, SHARD_SCHEMA_VERSION, ShardDoc, ShardRunInfo, ShardSweepDoc, write_json};
use rayon::prelude::*;

use crate::merge::{self, RunContext};
use crate::plan::{Plan, Shard, UnitId};
use crate::store::{SHARDS_DIR, Store};
use crate::{
    RootsFormat, RunOptions, RunReport, RunSource, Study, StudyReport, SweepDefinition, SweepError,
    check_size, check_study_size, execute, remove_temporary_files, study_plan, thread_pool, write_study,
};

/// What a merge wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    /// Each shard's run, by index (as summary.json's `run.shards`).
    pub shards: Vec<ShardRunInfo>,
    /// The merged sweep or study.
    pub merged: Merged,
}

/// The run a merge wrote the files of.
#[derive(Debug, Clone, PartialEq)]
pub enum Merged {
    /// One sweep: the files of `judder sweep` in DIR.
    Sweep(Box<SweepDefinition>, Box<RunReport>),
    /// A study: the files of `judder sweep` of a study in DIR.
    Study(Box<Study>, Box<StudyReport>),
}

/// A run resolved for sharding: its plan, kind and fingerprint.
struct Resolved {
    run: crate::Run,
    plan: Plan,
    kind: &'static str,
    name: String,
    fingerprint: String,
}

fn resolve(source: &RunSource) -> Result<Resolved, SweepError> {
    let run = source.resolve()?;
    Ok(match &run {
        crate::Run::Sweep(def) => {
            let plan = Plan::single((**def).clone());
            let fingerprint = plan.maps()[0].fingerprint().to_owned();
            Resolved { name: def.name().to_owned(), run, plan, kind: "sweep", fingerprint }
        }
        crate::Run::Study(study) => {
            let plan = study_plan(study);
            let fingerprint = plan.study_fingerprint();
            Resolved { name: study.name().to_owned(), run, plan, kind: "study", fingerprint }
        }
    })
}

fn write_error(path: &Path, source: std::io::Error) -> SweepError {
    SweepError::Io(judder_io::IoError::Write { path: path.to_owned(), source })
}

/// Computes shard `shard` of the run of `source` into
/// `options.out_dir/shards/I/`: its units' checkpoints (resumable with
/// `options.resume`, refused without `resume` or `restart` when some are
/// there, as a plain run) and its record `shard.json`, written with
/// `complete: false` before anything is computed and with `complete: true`
/// once every unit of the shard has its checkpoint. The shard's directory
/// is locked for the run; the cell limit applies to the whole grid.
/// `progress` gets the cells of this shard done so far.
pub fn run_shard(
    source: &RunSource,
    shard: Shard,
    options: &RunOptions,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<ShardDoc, SweepError> {
    let started = Instant::now();
    let resolved = resolve(source)?;
    match &resolved.run {
        crate::Run::Sweep(def) => check_size(def, options)?,
        crate::Run::Study(study) => check_study_size(study, options)?,
    }
    let plan = &resolved.plan;
    let dir = Store::shard_dir(&options.out_dir, shard.index());
    std::fs::create_dir_all(&dir).map_err(|e| write_error(&dir, e))?;
    let _lock =
        judder_io::DirLock::acquire(&dir, &format!("judder sweep --shard {shard} ({})", resolved.name))?;
    let store = Store::in_dir(&dir);
    remove_temporary_files(&dir)?;
    remove_temporary_files(store.dir())?;
    store.prepare(options.resume, options.restart)?;
    let units: Vec<UnitId> = plan.shard_units(shard).collect();
    let cells = units.iter().map(|&u| plan.unit_cells(u)).sum();
    let mut doc = ShardDoc {
        schema_version: SHARD_SCHEMA_VERSION,
        program: format!("judder {}", env!("CARGO_PKG_VERSION")),
        sweep: ShardSweepDoc {
            kind: resolved.kind.to_owned(),
            name: resolved.name.clone(),
            fingerprint: resolved.fingerprint.clone(),
            file_sha256: source.file_sha256().to_owned(),
            definition: serde_json::to_value(source.file()).expect("sweep files serialise"),
            params: source.params().clone(),
        },
        index: shard.index(),
        count: shard.count(),
        plan_units: plan.unit_count(),
        units: units.len(),
        cells,
        units_done: 0,
        complete: false,
        run: None,
    };
    let record = dir.join(SHARD_JSON);
    write_json(&record, &doc)?;
    let pool = thread_pool(options.threads)?;
    let threads = pool.current_num_threads();
    let executed =
        pool.install(|| execute::execute(plan, &units, &store, options.resume, &options.cancel, progress))?;
    doc.units_done = units.len();
    doc.complete = true;
    doc.run = Some(ShardRunInfo {
        index: shard.index(),
        units: units.len(),
        cells,
        grid_s: started.elapsed().as_secs_f64(),
        threads,
        resumed_units: executed.resumed_units,
    });
    write_json(&record, &doc)?;
    Ok(doc)
}

/// Merges the shards in `out/shards/` into the files the unsharded run
/// writes in `out` (a sweep's, or a study's whole layout), with `threads`
/// workers for the band analysis (0: one per core) and the roots files of
/// `roots` (those the unsharded run writes with the same format).
///
/// Before anything is written, every shard 0..N−1 must be present, read
/// complete, be of the same sweep (the same record of the sweep, whose
/// fingerprint this judder computes again) and the same N, and every unit
/// must have a valid checkpoint in its shard; otherwise
/// [`SweepError::Shard`] names the first shard at fault (or
/// [`SweepError::NoShards`]). `out` is locked for the merge; the shards are
/// kept.
pub fn merge_shards(out: &Path, threads: usize, roots: RootsFormat) -> Result<MergeReport, SweepError> {
    let started = Instant::now();
    let root = out.join(SHARDS_DIR);
    if !root.is_dir() {
        return Err(SweepError::NoShards { dir: root });
    }
    let _lock = judder_io::DirLock::acquire(out, "judder merge")?;
    remove_temporary_files(out)?;
    let records = read_records(out)?;
    let reference = &records[0];
    let count = reference.count;
    let fault = |index: usize, problem: String| SweepError::Shard {
        dir: Store::shard_dir(out, index),
        index,
        problem,
    };
    let origin = Store::shard_dir(out, 0).join(SHARD_JSON).display().to_string();
    let sweep = &reference.sweep;
    let source = RunSource::from_parts(&sweep.definition, sweep.params.clone(), &sweep.file_sha256, &origin)
        .map_err(|e| fault(0, format!("records a sweep this judder cannot read: {e}")))?;
    let resolved =
        resolve(&source).map_err(|e| fault(0, format!("records a sweep this judder refuses: {e}")))?;
    if resolved.kind != sweep.kind || resolved.fingerprint != sweep.fingerprint {
        return Err(fault(
            0,
            format!(
                "was computed by another judder or its record was changed: its fingerprint is {}, this judder \
                 ({}) computes {} for the sweep it records",
                sweep.fingerprint,
                env!("CARGO_PKG_VERSION"),
                resolved.fingerprint
            ),
        ));
    }
    let plan = &resolved.plan;
    for doc in &records {
        let units = plan.shard_units(Shard::new(doc.index, count).expect("checked")).count();
        if doc.plan_units != plan.unit_count() || doc.units != units {
            return Err(fault(
                doc.index,
                format!(
                    "records {} of {} units, not the {units} of {} this sweep deals it",
                    doc.units,
                    doc.plan_units,
                    plan.unit_count()
                ),
            ));
        }
    }
    let pool = thread_pool(threads)?;
    let threads = pool.current_num_threads();
    let half_written = |global: usize| {
        let shard = Shard::owner(global, count);
        fault(
            shard,
            format!(
                "has no valid checkpoint of unit {global} (a half-written shard): run it again with \
                 --shard {shard}/{count} --resume"
            ),
        )
    };
    let shards: Vec<ShardRunInfo> =
        records.iter().map(|doc| doc.run.clone().expect("a complete shard records its run")).collect();
    let run = RunContext {
        started,
        grid_s: 0.0,
        threads,
        resumed_units: shards.iter().map(|s| s.resumed_units).sum(),
        shards: Some(shards.clone()),
        roots,
    };
    let view = Store::sharded(out, count);
    let merged = pool.install(|| match resolved.run {
        // One map: merge_map checks every unit as it streams them into
        // temporary files and writes nothing when one is missing.
        crate::Run::Sweep(def) => match merge::merge_map(plan, 0, &view, out, run) {
            Ok(report) => Ok(Merged::Sweep(def, Box::new(report))),
            Err(SweepError::MissingUnit { unit, .. }) => Err(half_written(unit)),
            Err(e) => Err(e),
        },
        // A study writes its sets one after the other: every checkpoint is
        // checked before the first, and then only parsed.
        crate::Run::Study(study) => {
            let digests: Vec<Option<crate::store::VerifiedUnit>> = (0..plan.unit_count())
                .into_par_iter()
                .with_max_len(1)
                .map(|g| view.verify(plan, plan.unit(g)))
                .collect();
            if let Some(global) = digests.iter().position(Option::is_none) {
                return Err(half_written(global));
            }
            let view = view.with_verified(digests);
            let report = write_study(&study, plan, &view, out, &run)?;
            Ok(Merged::Study(study, Box::new(report)))
        }
    })?;
    Ok(MergeReport { shards, merged })
}

/// The records of shards 0..N−1 of `out`, checked: present, readable,
/// complete, of one sweep and one N (that of the lowest shard present);
/// and no other shard directory.
fn read_records(out: &Path) -> Result<Vec<ShardDoc>, SweepError> {
    let root = out.join(SHARDS_DIR);
    let fault = |index: usize, problem: String| SweepError::Shard {
        dir: Store::shard_dir(out, index),
        index,
        problem,
    };
    let mut present = Vec::new();
    for entry in std::fs::read_dir(&root).map_err(|e| write_error(&root, e))? {
        let entry = entry.map_err(|e| write_error(&root, e))?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        match name.parse::<usize>() {
            Ok(index) if index.to_string() == name => present.push(index),
            _ if name.starts_with('.') => {}
            _ => {
                return Err(SweepError::Invalid {
                    origin: root.display().to_string(),
                    message: format!("{name:?} is not a shard directory (0, 1, …): remove it"),
                });
            }
        }
    }
    present.sort_unstable();
    let Some(&first) = present.first() else {
        return Err(SweepError::NoShards { dir: root });
    };
    let read = |index: usize| {
        let dir = Store::shard_dir(out, index);
        if !dir.join(SHARD_JSON).is_file() {
            return Err(fault(
                index,
                format!("is missing (no {}): run it with --shard {index}/N", dir.join(SHARD_JSON).display()),
            ));
        }
        ShardDoc::read(&dir).map_err(|e| fault(index, format!("has a damaged record: {e}")))
    };
    let reference = read(first)?;
    let count = reference.count;
    if let Some(&extra) = present.iter().find(|&&i| i >= count) {
        return Err(fault(
            extra,
            format!(
                "is not one of the {count} shards shard {first} belongs to (left from another run? remove it)"
            ),
        ));
    }
    let mut records = Vec::with_capacity(count);
    for index in 0..count {
        let doc = if index == first { reference.clone() } else { read(index)? };
        let doc = match check_record(doc, index, count) {
            Ok(doc) => doc,
            Err(problem) => return Err(fault(index, problem)),
        };
        if doc.sweep != reference.sweep {
            let other = if doc.sweep.fingerprint == reference.sweep.fingerprint {
                "the same grid and parameters, but another sweep file".to_owned()
            } else {
                format!("fingerprint {}", doc.sweep.fingerprint)
            };
            return Err(fault(
                index,
                format!(
                    "is of another sweep: {:?} ({other}), shard {first} of {:?} (fingerprint {})",
                    doc.sweep.name, reference.sweep.name, reference.sweep.fingerprint
                ),
            ));
        }
        records.push(doc);
    }
    Ok(records)
}

/// Checks that a record says shard `index` of `count` and is complete.
fn check_record(doc: ShardDoc, index: usize, count: usize) -> Result<ShardDoc, String> {
    if doc.index != index || doc.count != count {
        return Err(format!(
            "is of another run: its record says shard {}/{}, not {index}/{count}",
            doc.index, doc.count
        ));
    }
    if !doc.complete || doc.run.is_none() {
        return Err(format!(
            "is incomplete ({} of {} units done when its record was written; still running, or killed): \
             finish it with --shard {index}/{count} --resume",
            doc.units_done, doc.units
        ));
    }
    Ok(doc)
}
