//! The record of one shard of a sharded sweep or study
//! (`DIR/shards/I/shard.json`), and what summary.json's `run` keeps of each
//! shard once they are merged.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{ResultsError, check_schema, read_json};

/// Name of a shard's record inside its directory `DIR/shards/I/`.
pub const SHARD_JSON: &str = "shard.json";
/// Version of the shard.json layout.
pub const SHARD_SCHEMA_VERSION: u32 = 1;

/// What a merged summary.json's `run.shards` records of one shard: the
/// volatile facts of its run. The deterministic part of a shard (which
/// units) follows from its index and the shard count.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardRunInfo {
    /// Index I of the shard, from 0.
    pub index: usize,
    /// Units of the shard.
    pub units: usize,
    /// Cells of those units.
    pub cells: u64,
    /// Seconds its run spent computing (or resuming) its units.
    pub grid_s: f64,
    /// Worker threads of its run.
    pub threads: usize,
    /// Units its run took from checkpoints (`--resume`).
    pub resumed_units: usize,
}

/// The sweep a shard belongs to: everything `judder merge` needs to write
/// the files of the unsharded run, without the sweep file or a parameter
/// file. Every shard of one run holds the same.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardSweepDoc {
    /// `sweep` (one map) or `study` (one map per parameter set).
    pub kind: String,
    /// The sweep's name.
    pub name: String,
    /// Fingerprint of everything that determines the results: the map's
    /// (summary.json's `sweep.fingerprint`) or the study's (study.json's
    /// `fingerprint`).
    pub fingerprint: String,
    /// SHA-256 of the sweep file's bytes.
    pub file_sha256: String,
    /// The sweep file as resolved (command-line overrides applied), as
    /// summary.json records it.
    pub definition: serde_json::Value,
    /// The parameter document the file gives (inline, from its params_file,
    /// or from --params/--set), before any parameter axis.
    pub params: judder_io::ParamsDocument,
}

/// `DIR/shards/I/shard.json`: which run a shard belongs to, which shard it
/// is, and whether it is complete. Written (complete = false) before the
/// shard computes anything and again (complete = true) once every unit of
/// the shard has its checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardDoc {
    /// [`SHARD_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// `judder <version>`.
    pub program: String,
    /// The sweep or study.
    pub sweep: ShardSweepDoc,
    /// Index I of this shard, 0 ≤ I < count.
    pub index: usize,
    /// Number N of shards.
    pub count: usize,
    /// Units of the plan over all shards.
    pub plan_units: usize,
    /// Units of this shard (global indices I, I + N, I + 2N, …).
    pub units: usize,
    /// Cells of those units.
    pub cells: u64,
    /// Units with a checkpoint when this record was written.
    pub units_done: usize,
    /// Whether every unit of the shard has its checkpoint.
    pub complete: bool,
    /// The run that completed the shard (absent while it runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run: Option<ShardRunInfo>,
}

impl ShardDoc {
    /// Reads `dir/shard.json`, checking its schema version.
    pub fn read(dir: &Path) -> Result<Self, ResultsError> {
        let path = dir.join(SHARD_JSON);
        let doc: ShardDoc = read_json(&path)?;
        check_schema(&path, doc.schema_version, SHARD_SCHEMA_VERSION)?;
        Ok(doc)
    }
}
