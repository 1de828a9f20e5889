//! Reading the user's scenario files with limits: only regular files (a FIFO, a device or a
//! folder is refused from its metadata, before it is opened, so nothing blocks), at most a
//! size fixed per kind of file, and a `.gz` file's decompressed text bounded too. Every
//! refusal is one [`InputError`] naming the file and the limit.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};

const MIB: u64 = 1 << 20;

/// A size limit for one kind of file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    /// What the file is, as errors say it (`a level file`).
    pub what: &'static str,
    /// The most bytes read (for `.gz`, also the most bytes decompressed).
    pub bytes: u64,
}

impl Limit {
    /// The limit as text: `16 MiB`, or bytes below one MiB.
    pub fn size(&self) -> String {
        if self.bytes >= MIB && self.bytes.is_multiple_of(MIB) {
            format!("{} MiB", self.bytes / MIB)
        } else {
            format!("{} bytes", self.bytes)
        }
    }
}

/// Overcooked level files: 16 MiB (a full 256 x 256 grid is under 0.3 MiB).
pub const LEVEL: Limit = Limit { what: "a level file", bytes: 16 * MIB };

/// Household (WAH) episode files, `.json` or `.json.gz`: 64 MiB, decompressed (the largest WAH
/// episode is about 1 MiB).
pub const EPISODE: Limit = Limit { what: "an episode file", bytes: 64 * MIB };

/// VirtualHome script files (`goma household script --script`): 1 MiB (a script is a few
/// hundred bytes a line).
pub const SCRIPT: Limit = Limit { what: "a script file", bytes: MIB };

/// `goma --config` TOML files: 1 MiB.
pub const CONFIG: Limit = Limit { what: "a config file", bytes: MIB };

/// Why a file was not read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The operating system's error.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A FIFO, a device, a socket or a folder where a file was expected.
    #[error("{}: not a regular file ({kind}); {what} must be one", path.display())]
    NotAFile {
        /// The path.
        path: PathBuf,
        /// What it is instead (`a FIFO`, `a folder`, ...).
        kind: &'static str,
        /// What was expected (`a level file`).
        what: &'static str,
    },
    /// More bytes than the limit.
    #[error("{}: {how} more than {}, the limit for {}", path.display(), limit.size(), limit.what)]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// `is` or `decompresses to`.
        how: &'static str,
        /// The limit passed.
        limit: Limit,
    },
}

/// What a non-regular file is, for errors.
fn kind_of(file_type: fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_char_device() || file_type.is_block_device() {
            return "a device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() {
        "a folder"
    } else {
        "not a file"
    }
}

/// The bytes of the regular file `path`, at most `limit.bytes` of them; a `.gz` file (by its
/// extension) is decompressed, its output bounded by the same limit.
pub fn read_limited(path: &Path, limit: Limit) -> Result<Vec<u8>, InputError> {
    let io = |source| InputError::Io { path: path.to_path_buf(), source };
    let too_large = |how| InputError::TooLarge { path: path.to_path_buf(), how, limit };
    let not_a_file =
        |t: fs::FileType| InputError::NotAFile { path: path.to_path_buf(), kind: kind_of(t), what: limit.what };
    // The file type from the path, before opening: opening a FIFO would block.
    let meta = fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(not_a_file(meta.file_type()));
    }
    if meta.len() > limit.bytes {
        return Err(too_large("is"));
    }
    let file = fs::File::open(path).map_err(io)?;
    // The file opened may not be the one looked at (replaced in between): look again.
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(not_a_file(meta.file_type()));
    }
    let bytes = read_at_most(file, limit.bytes).map_err(io)?.ok_or_else(|| too_large("is"))?;
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gz")) {
        return Ok(bytes);
    }
    read_at_most(flate2::read::GzDecoder::new(&bytes[..]), limit.bytes)
        .map_err(io)?
        .ok_or_else(|| too_large("decompresses to"))
}

/// Everything `r` gives if that is at most `limit` bytes, else `None`.
fn read_at_most(r: impl Read, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut out = Vec::new();
    r.take(limit + 1).read_to_end(&mut out)?;
    Ok((out.len() as u64 <= limit).then_some(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("goma-input-{}-{tag}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn regular_files_within_the_limit_are_read_and_others_refused() {
        let d = temp("unit");
        let small = Limit { what: "a test file", bytes: 10 };
        fs::write(d.join("ok.txt"), "0123456789").unwrap();
        assert_eq!(read_limited(&d.join("ok.txt"), small).unwrap(), b"0123456789");
        fs::write(d.join("big.txt"), "0123456789x").unwrap();
        let e = read_limited(&d.join("big.txt"), small).unwrap_err().to_string();
        assert!(e.contains("big.txt") && e.contains("the limit for a test file"), "{e}");
        let e = read_limited(&d, small).unwrap_err().to_string();
        assert!(e.contains("not a regular file (a folder)"), "{e}");
        let e = read_limited(&d.join("missing.txt"), small).unwrap_err().to_string();
        assert!(e.contains("missing.txt: cannot read"), "{e}");
        // 1000 bytes of text in a .gz of a few dozen: the decompressed size is what counts.
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        std::io::Write::write_all(&mut gz, &[b'0'; 1000]).unwrap();
        fs::write(d.join("big.json.gz"), gz.finish().unwrap()).unwrap();
        let e = read_limited(&d.join("big.json.gz"), Limit { what: "a test file", bytes: 999 }).unwrap_err();
        assert!(e.to_string().contains("decompresses to more than 999 bytes, the limit for a test file"), "{e}");
        assert_eq!(read_limited(&d.join("big.json.gz"), Limit { what: "t", bytes: 1000 }).unwrap(), [b'0'; 1000]);
        let _ = fs::remove_dir_all(&d);
    }
}
