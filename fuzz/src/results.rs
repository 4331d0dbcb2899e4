//! A result directory written from a container input (see
//! [`crate::container`]), for the `results_dir` and `report` targets.

use std::path::Path;

use judder_results::{FileEntry, MANIFEST_JSON, SIMULATION_RUN, SWEEP_RUN, THERMAL_RUN, finish_run};

use crate::container;

/// The files a result-directory container may hold, each with the run
/// that writes it (`None`: the manifest), shared with the seed generator.
pub const RESULT_FILES: &[(&str, Option<&str>)] = &[
    ("roots.csv", Some(SWEEP_RUN)),
    ("bands.json", Some(SWEEP_RUN)),
    ("summary.json", Some(SWEEP_RUN)),
    ("rates.csv", Some(SWEEP_RUN)),
    ("thermal.csv", Some(THERMAL_RUN)),
    ("revolutions.csv", Some(THERMAL_RUN)),
    ("simulation.json", Some(SIMULATION_RUN)),
    ("waveform.csv", Some(SIMULATION_RUN)),
    ("spectrum.csv", Some(SIMULATION_RUN)),
    ("profile.csv", Some(SIMULATION_RUN)),
    ("hotspots.csv", Some(SIMULATION_RUN)),
    (MANIFEST_JSON, None),
];

/// The runs whose files a container holds.
pub const KINDS: &[&str] = &[SWEEP_RUN, THERMAL_RUN, SIMULATION_RUN];

/// What [`write_dir`] did.
#[derive(Debug, Clone, Default)]
pub struct Written {
    /// The first byte of the preamble (the flags below), 0 without one.
    pub flags: u8,
    /// Whether the container held a manifest.json (written over the
    /// recorded one).
    pub manifest_given: bool,
    /// Files recorded one byte longer than they are: (kind, name).
    pub changed: Vec<(&'static str, &'static str)>,
}

/// Writes the files of the container `data` into the (empty) directory
/// `dir` and records them in its manifest with `finish_run`, each under the
/// run that writes it, so that readers get past the manifest check to the
/// parsers; a `manifest.json` of the container is written last, over the
/// recorded one. Flags (the preamble's first byte): 1 records nothing, 2
/// records every file under every kind, 4 records the first file of each
/// kind one byte longer than it is (a file changed since its run).
pub fn write_dir(dir: &Path, data: &[u8]) -> Written {
    let names: Vec<&str> = RESULT_FILES.iter().map(|f| f.0).collect();
    let input = container::decode(data, &names);
    let flags = input.preamble.first().copied().unwrap_or(0);
    // The last content of each name.
    let mut contents: Vec<Option<&[u8]>> = vec![None; RESULT_FILES.len()];
    for file in &input.files {
        contents[file.name] = Some(&file.bytes);
    }
    for (i, content) in contents.iter().enumerate() {
        if let (Some(bytes), Some(_)) = (content, RESULT_FILES[i].1) {
            std::fs::write(dir.join(RESULT_FILES[i].0), bytes).expect("scratch files can be written");
        }
    }
    let mut written = Written { flags, ..Written::default() };
    if flags & 1 == 0 {
        for &kind in KINDS {
            let mut entries = Vec::new();
            for (i, content) in contents.iter().enumerate() {
                let (name, owner) = RESULT_FILES[i];
                let Some(bytes) = content else { continue };
                if owner == Some(kind) || (flags & 2 != 0 && owner.is_some()) {
                    let mut entry = FileEntry::of_bytes(name, bytes);
                    if flags & 4 != 0 && owner == Some(kind) && !written.changed.iter().any(|c| c.0 == kind) {
                        entry.bytes += 1;
                        written.changed.push((kind, name));
                    }
                    entries.push(entry);
                }
            }
            if !entries.is_empty() {
                finish_run(dir, kind, "fuzz", entries).expect("the manifest can be written");
            }
        }
    }
    if let Some(bytes) = contents[RESULT_FILES.len() - 1] {
        std::fs::write(dir.join(MANIFEST_JSON), bytes).expect("scratch files can be written");
        written.manifest_given = true;
    }
    written
}
