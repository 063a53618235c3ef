//! The results directory: lock, resolved spec, append-only manifest, staged part files, and
//! the resume decision.
//!
//! Resume protocol. `spec.json` holds the spec hash (see [`crate::plan::spec_hash`]; it covers
//! everything but `runs` and `description`). Opening a directory whose hash differs is refused; a lower `runs`
//! is refused; a higher one extends the campaign. Chunk `k` covers run indices
//! `[k C, min((k + 1) C, total))` for `C = output.chunk_runs`; it counts as done when the
//! manifest has a line for it with the same hash and the same run range and its part files
//! exist. Everything else is (re)computed, and because a part file is named by its chunk and
//! its contents are a pure function of the plan, recomputing never duplicates a run and gives
//! the same bytes. When `runs` grows, the formerly last, partial chunk has a different range and
//! is rewritten whole.
//!
//! The manifest survives a torn last line (a crash in the middle of an append): a final line
//! without its newline is ignored and cut off before the next append.

use super::parquet::{self as pq, RunRecord};
use super::{IoError, file_err};
use crate::plan::{Plan, spec_hash};
use crate::spec::CampaignSpec;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// File of the resolved spec.
pub const SPEC_FILE: &str = "spec.json";
/// Copy of the campaign file as given.
pub const SOURCE_FILE: &str = "campaign.yaml";
/// The manifest.
pub const MANIFEST_FILE: &str = "manifest.jsonl";
/// The lock file.
pub const LOCK_FILE: &str = ".lock";
/// Staging directory.
pub const STAGING_DIR: &str = "staging";
/// Run summaries dataset.
pub const RUNS_DIR: &str = "runs";
/// Time-history dataset.
pub const TRAJECTORIES_DIR: &str = "trajectories";

/// Contents of `spec.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SpecFile {
    /// Spec hash.
    pub spec_hash: String,
    /// sortie version that wrote it.
    pub sortie_version: String,
    /// Model version of the physics.
    pub model_version: u32,
    /// The resolved spec.
    pub spec: CampaignSpec,
}

/// One manifest line: a committed chunk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChunkEntry {
    /// Chunk index.
    pub chunk: u64,
    /// First run index.
    pub start: u64,
    /// One past the last run index.
    pub end: u64,
    /// Successful runs.
    pub ok: u64,
    /// Failed runs.
    pub failed: u64,
    /// Spec hash of the campaign that wrote it.
    pub spec_hash: String,
    /// When it was committed (UTC, RFC 3339).
    pub written_at: String,
}

/// Part file name of chunk `k`.
#[must_use]
pub fn part_name(k: u64) -> String {
    format!("part-{k:06}.parquet")
}

fn sync_dir(dir: &Path) -> Result<(), IoError> {
    File::open(dir).and_then(|f| f.sync_all()).map_err(file_err(dir))
}

/// Writes `bytes` to `dir/name` atomically through the staging directory.
fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), IoError> {
    let tmp = dir.join(STAGING_DIR).join(format!("{name}.tmp"));
    let dst = dir.join(name);
    let mut f = File::create(&tmp).map_err(file_err(&tmp))?;
    f.write_all(bytes).and_then(|_| f.sync_all()).map_err(file_err(&tmp))?;
    fs::rename(&tmp, &dst).map_err(file_err(&dst))?;
    sync_dir(dir)
}

/// Reads the manifest's complete lines. Returns the entries and the byte length of the
/// complete part (a torn last line is excluded).
fn read_manifest(path: &Path) -> Result<(Vec<ChunkEntry>, u64), IoError> {
    let text = match fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((Vec::new(), 0)),
        Err(e) => return Err(file_err(path)(e)),
    };
    let complete = text.iter().rposition(|b| *b == b'\n').map_or(0, |i| i + 1);
    let mut entries = Vec::new();
    for (n, line) in text[..complete].split(|b| *b == b'\n').enumerate() {
        if line.is_empty() {
            continue;
        }
        let e = serde_json::from_slice(line).map_err(|e| IoError::Corrupt {
            path: path.to_path_buf(),
            message: format!("line {}: {e}", n + 1),
        })?;
        entries.push(e);
    }
    Ok((entries, complete as u64))
}

/// Reads `spec.json` of a results directory.
pub fn read_spec(dir: &Path) -> Result<SpecFile, IoError> {
    read_spec_file(dir)?.ok_or_else(|| IoError::NotResults(dir.to_path_buf()))
}

fn read_spec_file(dir: &Path) -> Result<Option<SpecFile>, IoError> {
    let path = dir.join(SPEC_FILE);
    match fs::read(&path) {
        Ok(b) => serde_json::from_slice(&b)
            .map(Some)
            .map_err(|e| IoError::Corrupt { path, message: e.to_string() }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(file_err(path)(e)),
    }
}

/// Chunks of `plan` that `entries` show as done in `dir`.
fn done_chunks(dir: &Path, plan: &Plan, hash: &str, entries: &[ChunkEntry]) -> BTreeMap<u64, ChunkEntry> {
    let mut done = BTreeMap::new();
    for e in entries {
        let fits =
            e.spec_hash == hash && e.chunk < plan.n_chunks() && plan.chunk_range(e.chunk) == (e.start, e.end);
        let files = dir.join(RUNS_DIR).join(part_name(e.chunk)).is_file()
            && (!plan.writes_trajectories() || dir.join(TRAJECTORIES_DIR).join(part_name(e.chunk)).is_file());
        if fits && files {
            done.insert(e.chunk, e.clone());
        } else {
            done.remove(&e.chunk);
        }
    }
    done
}

fn now_rfc3339() -> String {
    humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string()
}

/// An open results directory, locked by this process.
#[derive(Debug)]
pub struct Store {
    dir: PathBuf,
    _lock: File,
    manifest: File,
    hash: String,
    done: BTreeMap<u64, ChunkEntry>,
}

impl Store {
    /// Opens (creating if needed) and locks `dir` for running `plan`; decides what is done.
    /// With `restart`, previous results in `dir` are deleted first.
    pub fn open(dir: &Path, plan: &Plan, source: &str, restart: bool) -> Result<Store, IoError> {
        fs::create_dir_all(dir).map_err(file_err(dir))?;
        let lock_path = dir.join(LOCK_FILE);
        let lock = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(file_err(&lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => return Err(IoError::Locked(dir.to_path_buf())),
            Err(fs::TryLockError::Error(e)) => return Err(file_err(&lock_path)(e)),
        }
        if restart {
            for d in [RUNS_DIR, TRAJECTORIES_DIR, STAGING_DIR] {
                let p = dir.join(d);
                if p.exists() {
                    fs::remove_dir_all(&p).map_err(file_err(&p))?;
                }
            }
            for f in [MANIFEST_FILE, SPEC_FILE, SOURCE_FILE] {
                let p = dir.join(f);
                if p.exists() {
                    fs::remove_file(&p).map_err(file_err(&p))?;
                }
            }
        }
        let hash = spec_hash(plan.spec());
        match read_spec_file(dir)? {
            Some(old) if old.spec_hash != hash => {
                return Err(IoError::SpecChanged { dir: dir.to_path_buf(), old: old.spec_hash, new: hash });
            }
            Some(old) if old.spec.runs > plan.spec().runs => {
                return Err(IoError::Shrink {
                    dir: dir.to_path_buf(),
                    old: old.spec.runs,
                    new: plan.spec().runs,
                });
            }
            Some(_) => {}
            None => {
                let runs = dir.join(RUNS_DIR);
                let has_parts = fs::read_dir(&runs).map(|mut d| d.next().is_some()).unwrap_or(false);
                if has_parts || dir.join(MANIFEST_FILE).exists() {
                    return Err(IoError::NotResults(dir.to_path_buf()));
                }
            }
        }
        for d in [STAGING_DIR, RUNS_DIR] {
            let p = dir.join(d);
            fs::create_dir_all(&p).map_err(file_err(&p))?;
        }
        if plan.writes_trajectories() {
            let p = dir.join(TRAJECTORIES_DIR);
            fs::create_dir_all(&p).map_err(file_err(&p))?;
        }
        // Leftovers of an interrupted write.
        let staging = dir.join(STAGING_DIR);
        for e in fs::read_dir(&staging).map_err(file_err(&staging))? {
            let p = e.map_err(file_err(&staging))?.path();
            fs::remove_file(&p).map_err(file_err(&p))?;
        }
        let spec_file = SpecFile {
            spec_hash: hash.clone(),
            sortie_version: crate::SORTIE_VERSION.into(),
            model_version: crate::MODEL_VERSION,
            spec: plan.spec().clone(),
        };
        let json = serde_json::to_vec_pretty(&spec_file).expect("specs serialise");
        write_atomic(dir, SPEC_FILE, &json)?;
        write_atomic(dir, SOURCE_FILE, source.as_bytes())?;

        let mpath = dir.join(MANIFEST_FILE);
        let (entries, complete) = read_manifest(&mpath)?;
        let manifest = OpenOptions::new().create(true).append(true).open(&mpath).map_err(file_err(&mpath))?;
        manifest.set_len(complete).and_then(|_| manifest.sync_all()).map_err(file_err(&mpath))?;
        let done = done_chunks(dir, plan, &hash, &entries);
        Ok(Store { dir: dir.to_path_buf(), _lock: lock, manifest, hash, done })
    }

    /// The results directory.
    #[must_use]
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The spec hash.
    #[must_use]
    pub fn spec_hash(&self) -> &str {
        &self.hash
    }

    /// Chunks still to run, in order.
    #[must_use]
    pub fn pending_chunks(&self, plan: &Plan) -> Vec<u64> {
        (0..plan.n_chunks()).filter(|k| !self.done.contains_key(k)).collect()
    }

    /// Runs done and failed so far.
    #[must_use]
    pub fn done_counts(&self) -> (u64, u64) {
        self.done.values().fold((0, 0), |(d, f), e| (d + e.end - e.start, f + e.failed))
    }

    fn write_part(
        &self,
        plan: &Plan,
        table: &str,
        k: u64,
        batch: arrow_array::RecordBatch,
    ) -> Result<(), IoError> {
        let tmp = self.dir.join(STAGING_DIR).join(format!("{table}-{k}.parquet.tmp"));
        let dst_dir = self.dir.join(table);
        let dst = dst_dir.join(part_name(k));
        let file = File::create(&tmp).map_err(file_err(&tmp))?;
        let props = pq::writer_properties(plan, &self.hash, table);
        let file = pq::write_file(file, batch.schema(), props, [batch])
            .map_err(|e| IoError::Parquet { path: tmp.clone(), message: e.to_string() })?;
        file.sync_all().map_err(file_err(&tmp))?;
        drop(file);
        fs::rename(&tmp, &dst).map_err(file_err(&dst))?;
        sync_dir(&dst_dir)
    }

    /// Writes chunk `k` (its records in run order) and records it in the manifest.
    pub fn commit_chunk(
        &mut self,
        plan: &Plan,
        k: u64,
        records: &[RunRecord],
    ) -> Result<ChunkEntry, IoError> {
        let (start, end) = plan.chunk_range(k);
        debug_assert_eq!(records.len() as u64, end - start);
        let encode =
            |e: arrow_schema::ArrowError| IoError::Parquet { path: self.dir.clone(), message: e.to_string() };
        if plan.writes_trajectories() {
            self.write_part(plan, TRAJECTORIES_DIR, k, pq::trajectory_batch(records).map_err(encode)?)?;
        }
        self.write_part(plan, RUNS_DIR, k, pq::runs_batch(plan, records).map_err(encode)?)?;
        let failed = records.iter().filter(|r| !r.ok()).count() as u64;
        let entry = ChunkEntry {
            chunk: k,
            start,
            end,
            ok: end - start - failed,
            failed,
            spec_hash: self.hash.clone(),
            written_at: now_rfc3339(),
        };
        let mut line = serde_json::to_vec(&entry).expect("entries serialise");
        line.push(b'\n');
        let mpath = self.dir.join(MANIFEST_FILE);
        self.manifest.write_all(&line).and_then(|_| self.manifest.sync_data()).map_err(file_err(&mpath))?;
        self.done.insert(k, entry.clone());
        Ok(entry)
    }
}

/// The state of a results directory, for `sortie status`.
#[derive(Debug, Clone, Serialize)]
pub struct Status {
    /// Campaign name.
    pub name: String,
    /// Spec hash.
    pub spec_hash: String,
    /// Runs planned.
    pub planned: u64,
    /// Runs done (ok or failed).
    pub done: u64,
    /// Runs done and ok.
    pub ok: u64,
    /// Runs done and failed.
    pub failed: u64,
    /// Runs still to do.
    pub pending: u64,
    /// Chunks done.
    pub chunks_done: u64,
    /// Chunks planned.
    pub chunks: u64,
    /// Time of the last committed chunk.
    pub last_written: Option<String>,
    /// Whether a process holds the lock now.
    pub running: bool,
}

/// Reads the state of a results directory without locking it.
pub fn status(dir: &Path) -> Result<Status, IoError> {
    let sf = read_spec_file(dir)?.ok_or_else(|| IoError::NotResults(dir.to_path_buf()))?;
    let plan = Plan::new(sf.spec.clone())
        .map_err(|error| IoError::Plan { origin: dir.join(SPEC_FILE).display().to_string(), error })?;
    let (entries, _) = read_manifest(&dir.join(MANIFEST_FILE))?;
    let done = done_chunks(dir, &plan, &sf.spec_hash, &entries);
    let (n_done, failed) = done.values().fold((0, 0), |(d, f), e| (d + e.end - e.start, f + e.failed));
    let running = match File::open(dir.join(LOCK_FILE)) {
        Ok(f) => matches!(f.try_lock_shared(), Err(fs::TryLockError::WouldBlock)),
        Err(_) => false,
    };
    Ok(Status {
        name: sf.spec.name.clone(),
        spec_hash: sf.spec_hash,
        planned: plan.total_runs(),
        done: n_done,
        ok: n_done - failed,
        failed,
        pending: plan.total_runs() - n_done,
        chunks_done: done.len() as u64,
        chunks: plan.n_chunks(),
        last_written: entries.last().map(|e| e.written_at.clone()),
        running,
    })
}
