//! The output contract: output paths are checked before any computation, the input files are never
//! overwritten, and the files of one command are written together or not at all.
//!
//! Each file is first written to a temporary name beside its destination; only when every file of the command
//! is written are they renamed into place (a rename within a folder is atomic). A failure removes the temporary
//! files, so a failed run leaves no partial output behind.

use crate::error::{Error, InputError};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The input files of this run (canonical paths), which no output may replace.
static INPUTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Record an input file so that no output of this run replaces it.
pub(crate) fn protect(path: &Path) {
    if let Ok(p) = path.canonicalize() {
        INPUTS.lock().unwrap_or_else(|e| e.into_inner()).push(p);
    }
}

fn input_at(path: &Path) -> Option<PathBuf> {
    let p = path.canonicalize().ok()?;
    INPUTS.lock().unwrap_or_else(|e| e.into_inner()).iter().find(|i| **i == p).cloned()
}

/// What an output option names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A file (`--csv`, `--plot`, `--write`).
    File,
    /// A folder that receives several files (`--out`).
    Folder,
}

/// Check an output path before the computation: it is not an input file, it has the right kind, and its
/// folder (or the nearest existing ancestor, which will be created below) accepts a new file.
pub(crate) fn check(argument: &str, path: &Path, kind: Kind) -> Result<(), Error> {
    let bad = |m: String| -> Error { InputError::argument(argument, m).into() };
    if path.as_os_str().is_empty() {
        return Err(bad("is empty; give a path".into()));
    }
    if let Some(input) = input_at(path) {
        return Err(bad(format!("`{}` is an input of this run; torvib never overwrites its input", input.display())));
    }
    match kind {
        Kind::File if path.is_dir() => return Err(bad(format!("`{}` is a folder; give a file name", path.display()))),
        Kind::Folder if path.exists() && !path.is_dir() => {
            return Err(bad(format!("`{}` exists and is not a folder", path.display())));
        }
        Kind::File if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) => {
            // a device or a pipe (`/dev/stdout`) is written directly at the end; whether it takes the bytes is
            // only known then (a failure there exits 1)
            return Ok(());
        }
        _ => {}
    }
    let start = match kind {
        Kind::File => path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")),
        Kind::Folder => path,
    };
    let mut dir = start;
    while !dir.exists() {
        dir = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
    }
    if !dir.is_dir() {
        return Err(bad(format!("`{}` is not a folder, so `{}` cannot be created", dir.display(), path.display())));
    }
    let probe = dir.join(format!(".torvib-probe-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .and_then(|_| std::fs::remove_file(&probe))
        .map_err(|e| bad(format!("cannot write in `{}`: {e}", dir.display())))
}

/// The files one command writes, committed together.
#[derive(Debug, Default)]
pub(crate) struct Staged {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Staged {
    /// Add a file to write.
    pub(crate) fn add(&mut self, path: PathBuf, content: impl Into<Vec<u8>>) {
        self.files.push((path, content.into()));
    }

    /// Write every file or none: all to temporary names first, then rename them into place.
    ///
    /// `done` says what the computation reached (e.g. "verdict PASS"); it goes into the error so that a
    /// finished check whose output could not be written is told apart from a failed check.
    pub(crate) fn commit(self, done: Option<&str>) -> Result<(), Error> {
        let fail = |path: &Path, reason: String| Error::Output {
            path: path.display().to_string(),
            reason: match done {
                Some(d) => format!("{reason} (the computation finished, {d}, but none of its files were written)"),
                None => format!("{reason} (none of the command's files were written)"),
            },
        };
        for (path, _) in &self.files {
            if let Some(input) = input_at(path) {
                return Err(fail(
                    path,
                    format!("`{}` is an input of this run and is never overwritten", input.display()),
                ));
            }
        }
        // the destination of each file: an existing path is followed through symbolic links (the link stays, its
        // target gets the new content); an existing device or pipe (`/dev/stdout`, a FIFO) cannot be replaced by
        // a rename and is written directly, after every regular file is staged
        let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
        let mut direct: Vec<(&Path, &[u8])> = Vec::new();
        let clean = |staged: &[(PathBuf, PathBuf)]| staged.iter().for_each(|(t, _)| drop(std::fs::remove_file(t)));
        for (path, content) in &self.files {
            let target = match std::fs::metadata(path) {
                Ok(m) if !m.is_file() && !m.is_dir() => {
                    direct.push((path, content));
                    continue;
                }
                Ok(_) => path.canonicalize().unwrap_or_else(|_| path.clone()),
                Err(_) => path.clone(),
            };
            if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty())
                && let Err(e) = std::fs::create_dir_all(dir)
            {
                clean(&staged);
                return Err(fail(dir, e.to_string()));
            }
            let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let temp = target.with_file_name(format!(".{name}.torvib-{}.tmp", std::process::id()));
            if let Err(e) = std::fs::write(&temp, content) {
                drop(std::fs::remove_file(&temp));
                clean(&staged);
                return Err(fail(path, e.to_string()));
            }
            staged.push((temp, target));
        }
        for (path, content) in direct {
            if let Err(e) = std::fs::write(path, content) {
                clean(&staged);
                return Err(fail(path, e.to_string()));
            }
        }
        for (k, (temp, target)) in staged.iter().enumerate() {
            if let Err(e) = std::fs::rename(temp, target) {
                clean(&staged[k..]);
                return Err(fail(target, e.to_string()));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_file_leaves_none_of_the_others_behind() {
        let dir = std::env::temp_dir().join(format!("torvib-staged-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let blocker = dir.join("blocker");
        std::fs::write(&blocker, "a file where a folder is needed").unwrap();
        let mut s = Staged::default();
        s.add(dir.join("first.csv"), "1\n");
        s.add(blocker.join("second.csv"), "2\n");
        let e = s.commit(Some("verdict PASS")).unwrap_err().to_string();
        assert!(e.contains("verdict PASS") && e.contains("none of its files were written"), "{e}");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, vec![std::ffi::OsString::from("blocker")], "left behind: {left:?}");
        let mut s = Staged::default();
        s.add(dir.join("first.csv"), "1\n");
        s.commit(None).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("first.csv")).unwrap(), "1\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_input_file_is_refused_as_an_output() {
        let f = std::env::temp_dir().join(format!("torvib-input-{}.toml", std::process::id()));
        std::fs::write(&f, "name = \"x\"\n").unwrap();
        protect(&f);
        let e = check("--csv", &f, Kind::File).unwrap_err().to_string();
        assert!(e.contains("never overwrites its input"), "{e}");
        let mut s = Staged::default();
        s.add(f.clone(), "overwritten");
        assert!(s.commit(None).is_err());
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "name = \"x\"\n");
        std::fs::remove_file(&f).unwrap();
    }
}
