//! Reading input files with bounds: only regular files, and only up to a stated size, so that a path such as
//! `/dev/zero`, a FIFO or a directory ends with a one-line error instead of an unbounded read.

use crate::error::InputError;
use std::io::Read;
use std::path::Path;

/// Largest model or coupling parameter file read as one document \[bytes\]. The toml crate holds the tokens,
/// the parser events and the document tree of a whole document at once, about 37 bytes per byte of a chain's
/// text (≈ 2.4 GB at this limit); a 100 000-node chain in the verbose `[[inertia]]`/`[[shaft]]` form is 13 MiB.
pub const MAX_MODEL_FILE_BYTES: u64 = 64 << 20;

/// Largest model file read at all \[bytes\]. Its `[[inertia]]` and `[[shaft]]` tables are read a few hundred at
/// a time, and the rest of the file, as one document, stays under [`MAX_MODEL_FILE_BYTES`]: a file above that
/// which cannot be read so is refused (exit 2, naming the file and both limits). Loaded, a chain holds about
/// 10 bytes per byte of its text: the 1 000 000-inertia chain (135 MiB) peaks at 1.4 GB; 160 MiB leaves room
/// for comments and descriptions.
pub const MAX_MODEL_FILE_IN_PIECES_BYTES: u64 = 160 << 20;

/// Largest `ice-sweep` shard file read by `ice-merge` \[bytes\]: about 1 kB per case, so 256 MiB holds far more
/// cases than the sweep's own case limit.
pub const MAX_SHARD_FILE_BYTES: u64 = 256 << 20;

/// The text of a regular UTF-8 file of at most `limit` bytes.
///
/// Input: `path`, and `limit` \[bytes\].
/// Output: the text, or [`InputError::Read`] naming the file and what it is (a directory, a device, too large,
/// not UTF-8). The size is checked before reading and the read itself stops one byte past the limit, so a file
/// that grows while it is read cannot exceed it either.
pub fn read_text(path: &Path, limit: u64) -> Result<String, InputError> {
    let file = path.display().to_string();
    let fail = |reason: String| InputError::Read { file: file.clone(), reason };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if meta.is_dir() {
        return Err(fail("it is a directory, not a file".into()));
    }
    if !meta.is_file() {
        return Err(fail("it is not a regular file (a device, a FIFO or a socket); give the path of a file".into()));
    }
    let too_large =
        |size: u64| fail(format!("the file is {}, above the limit of {} for this kind of file", mib(size), mib(limit)));
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| fail(e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        fail(format!("the file is not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()))
    })
}

/// A size in MiB for messages, e.g. `64.0 MiB (67108864 bytes)`.
pub(crate) fn mib(bytes: u64) -> String {
    format!("{:.1} MiB ({bytes} bytes)", bytes as f64 / (1024.0 * 1024.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_device_a_directory_and_an_oversized_file_are_refused_by_kind() {
        let dir = std::env::temp_dir();
        let e = read_text(&dir, MAX_MODEL_FILE_BYTES).unwrap_err().to_string();
        assert!(e.contains("directory"), "{e}");
        if Path::new("/dev/zero").exists() {
            let e = read_text(Path::new("/dev/zero"), MAX_MODEL_FILE_BYTES).unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
        let f = dir.join(format!("torvib-read-test-{}.toml", std::process::id()));
        std::fs::write(&f, "x".repeat(2048)).unwrap();
        let e = read_text(&f, 1024).unwrap_err().to_string();
        assert!(e.contains("2048 bytes"), "{e}");
        assert_eq!(read_text(&f, 4096).unwrap().len(), 2048);
        std::fs::write(&f, [0x66, 0xff, 0x66]).unwrap();
        let e = read_text(&f, 4096).unwrap_err().to_string();
        assert!(e.contains("not UTF-8") && e.contains("offset 1"), "{e}");
        std::fs::remove_file(&f).unwrap();
    }
}
