//! Bounded reading of the text files the core loads (URDF, robot description, scenario).
//!
//! [`read_text`] refuses what is not a regular file before opening it (opening a FIFO blocks
//! until a writer appears; a character device such as `/dev/zero` never ends), reads at most a
//! given number of bytes (so a huge or growing file cannot exhaust memory), and requires UTF-8.
//! Every refusal names the path, and for size the size and the limit.
//!
//! The file type is checked on the path before opening and again on the opened file; a path
//! swapped for a FIFO between the two checks could still block the open (a race with another
//! process that we do not defend against: the inputs are the user's own files).

use std::fmt;
use std::fs::File;
use std::io::Read;
use std::path::Path;

/// The largest URDF read (bytes): 32 MiB. Real robot descriptions are far smaller (the
/// bundled humanoid's 40 KB, TALOS's about 200 KB, a URDF with every mesh inlined as
/// collision boxes a few MB); the limit only keeps a wrong path (a disk image, a log) from
/// being read whole into memory.
pub const MAX_URDF_BYTES: u64 = 32 << 20;

/// The largest robot description or scenario TOML read (bytes): 1 MiB. Both are a few KB of
/// hand-written text; a scenario of thousands of explicit steps stays under 1 MiB.
pub const MAX_TOML_BYTES: u64 = 1 << 20;

/// A text file could not be read (see [`read_text`]).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum ReadError {
    /// The operating system refused (not found, permission denied, ...).
    Io {
        /// The path.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The path names a directory, a FIFO, a socket or a device: not a regular file.
    NotRegular {
        /// The path.
        path: String,
        /// What it is (`"a directory"`, `"a FIFO"`, ...).
        kind: &'static str,
    },
    /// The file is larger than the limit.
    TooLarge {
        /// The path.
        path: String,
        /// Its size (bytes), or `limit + 1` when it grows while being read.
        size: u64,
        /// The limit (bytes).
        limit: u64,
    },
    /// The file is not UTF-8 text.
    NotUtf8 {
        /// The path.
        path: String,
        /// Byte offset of the first invalid sequence.
        offset: usize,
    },
}

impl ReadError {
    /// The path the error is about.
    pub fn path(&self) -> &str {
        match self {
            ReadError::Io { path, .. }
            | ReadError::NotRegular { path, .. }
            | ReadError::TooLarge { path, .. }
            | ReadError::NotUtf8 { path, .. } => path,
        }
    }

    /// What is wrong, without the path (for errors that print the path themselves).
    pub fn reason(&self) -> String {
        match self {
            ReadError::Io { reason, .. } => reason.clone(),
            ReadError::NotRegular { kind, .. } => {
                format!("it is {kind}, not a regular file")
            }
            ReadError::TooLarge { size, limit, .. } => {
                format!("the file has {size} bytes, more than the limit of {limit} bytes")
            }
            ReadError::NotUtf8 { offset, .. } => {
                format!("not UTF-8 text (invalid byte sequence at byte {offset})")
            }
        }
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot read {}: {}", self.path(), self.reason())
    }
}

impl std::error::Error for ReadError {}

/// What a non-regular file type is, for messages.
fn kind_of(file_type: std::fs::FileType) -> Option<&'static str> {
    if file_type.is_file() {
        return None;
    }
    if file_type.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if file_type.is_socket() {
            return Some("a socket");
        }
        if file_type.is_char_device() {
            return Some("a character device");
        }
        if file_type.is_block_device() {
            return Some("a block device");
        }
    }
    Some("not a regular file")
}

/// The operating system's reason, with the length of the path when it is too long.
fn io_reason(path: &Path, e: &std::io::Error) -> String {
    let length = path.as_os_str().len();
    // ENAMETOOLONG: 36 on Linux, 63 on the BSDs and macOS.
    const ENAMETOOLONG: i32 = if cfg!(target_os = "linux") { 36 } else { 63 };
    if e.raw_os_error() == Some(ENAMETOOLONG) {
        // Say how long, and the usual limits.
        return format!(
            "{e}: the path has {length} bytes; file systems allow 255 bytes per name and \
             4096 per path"
        );
    }
    if length == 0 {
        return "the path is empty".to_owned();
    }
    e.to_string()
}

/// Reads the regular file at `path` as UTF-8 text of at most `limit` bytes.
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    let display = path.display().to_string();
    let io = |e: std::io::Error| ReadError::Io {
        path: display.clone(),
        reason: io_reason(path, &e),
    };
    if path.as_os_str().is_empty() {
        return Err(ReadError::Io {
            path: display,
            reason: "the path is empty".to_owned(),
        });
    }
    let not_regular = |kind| ReadError::NotRegular {
        path: display.clone(),
        kind,
    };
    let metadata = std::fs::metadata(path).map_err(io)?;
    if let Some(kind) = kind_of(metadata.file_type()) {
        return Err(not_regular(kind));
    }
    let file = File::open(path).map_err(io)?;
    let metadata = file.metadata().map_err(io)?;
    if let Some(kind) = kind_of(metadata.file_type()) {
        return Err(not_regular(kind));
    }
    let too_large = |size| ReadError::TooLarge {
        path: display.clone(),
        size,
        limit,
    };
    if metadata.len() > limit {
        return Err(too_large(metadata.len()));
    }
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    // One byte past the limit tells a file that grew while being read.
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(limit + 1));
    }
    String::from_utf8(bytes).map_err(|e| ReadError::NotUtf8 {
        path: display.clone(),
        offset: e.utf8_error().valid_up_to(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("gait-io-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    #[test]
    fn a_directory_is_refused_by_name() {
        let dir = temp("dir");
        let err = read_text(&dir, 100).expect_err("a directory");
        assert!(
            matches!(
                err,
                ReadError::NotRegular {
                    kind: "a directory",
                    ..
                }
            ),
            "{err}"
        );
        assert!(
            err.to_string().contains(&dir.display().to_string()),
            "{err}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_file_over_the_limit_names_size_and_limit() {
        let dir = temp("big");
        let path = dir.join("big.txt");
        std::fs::write(&path, vec![b'a'; 101]).expect("write");
        let err = read_text(&path, 100).expect_err("too large");
        assert_eq!(
            err,
            ReadError::TooLarge {
                path: path.display().to_string(),
                size: 101,
                limit: 100
            }
        );
        assert!(err.to_string().contains("101 bytes"), "{err}");
        assert!(err.to_string().contains("limit of 100 bytes"), "{err}");
        assert_eq!(read_text(&path, 101).expect("at the limit").len(), 101);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn invalid_utf8_is_named_with_its_offset() {
        let dir = temp("utf8");
        let path = dir.join("latin1.txt");
        std::fs::write(&path, b"abc\xe9def").expect("write");
        let err = read_text(&path, 100).expect_err("not UTF-8");
        assert!(
            matches!(err, ReadError::NotUtf8 { offset: 3, .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("not UTF-8"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn an_endless_device_is_refused_without_reading() {
        let err = read_text(Path::new("/dev/zero"), 100).expect_err("a device");
        assert!(
            matches!(
                err,
                ReadError::NotRegular {
                    kind: "a character device",
                    ..
                }
            ),
            "{err:?}"
        );
    }

    #[test]
    fn an_empty_or_too_long_path_says_so() {
        let err = read_text(Path::new(""), 100).expect_err("empty");
        assert!(err.to_string().contains("the path is empty"), "{err}");
        let long = "x".repeat(5000);
        let err = read_text(Path::new(&long), 100).expect_err("too long");
        assert!(err.to_string().contains("5000 bytes"), "{err}");
    }
}
