//! Reading the text files players edit and share (levels, materials): at most a given size,
//! so a huge or endless file is refused without being read whole; and writing any file by temp
//! file and rename, so a crash never leaves half of one. Imports nothing of the project.

use std::io::Read;
use std::path::Path;

/// Reads a text file of at most `max` bytes (one byte more is read, so a larger file, or an
/// endless one such as `/dev/zero`, is refused there).
pub fn read_bounded(path: &Path, max: u64) -> std::io::Result<String> {
    let mut text = String::new();
    std::fs::File::open(path)?.take(max + 1).read_to_string(&mut text)?;
    if text.len() as u64 > max {
        let why = format!("larger than the {max} bytes it may be");
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, why));
    }
    Ok(text)
}

/// Writes `bytes` to `path` through `path.tmp`, synced, then renamed into place (creating the
/// folder if need be).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let mut file = std::fs::File::create(&tmp)?;
    file.write_all(bytes)?;
    file.sync_all()?;
    drop(file);
    std::fs::rename(&tmp, path)
}
