//! Output files that never destroy what they do not own.
//!
//! - A **regular file** (or a new one) is replaced atomically: the text goes to a temporary
//!   file created securely beside it (a random name, opened with `O_EXCL`: a link planted
//!   under a guessable name is never followed), made durable, then renamed over it. The old
//!   file's permissions (and, where the process may, its owner) are kept; a new file gets
//!   the permissions `File::create` would give it.
//! - A **symbolic link** is followed (to the end of a chain): its target is replaced, the
//!   link stays.
//! - A **device, FIFO or socket** (`/dev/null`, `/dev/stdout`, a named pipe) is written
//!   straight into, never replaced.
//! - Every temporary file alive is listed, so that a program's signal handler can remove
//!   them ([`remove_temporaries`]) before it exits.

use std::collections::BTreeSet;
use std::fs::{File, Metadata};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::error::{Error, Result};

/// The temporary files alive in this process, created and retired under this lock (so a
/// signal handler that takes it sees each one either not yet made or listed).
static TEMPORARIES: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());

fn temporaries() -> MutexGuard<'static, BTreeSet<PathBuf>> {
    TEMPORARIES.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Removes every temporary file of this process' staged outputs that is not committed yet:
/// what a handler of SIGINT, SIGTERM or SIGHUP calls before the process exits. The outputs'
/// destinations are left as they were.
///
/// ```
/// use alphashade_core::io::output::{remove_temporaries, stage_file};
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let staged = stage_file(&dir.path().join("out.txt"), &[], |w| w.write_all(b"hi")).unwrap();
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1); // the temporary file
/// remove_temporaries(); // as a signal handler would
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
/// drop(staged);
/// ```
pub fn remove_temporaries() {
    let mut list = temporaries();
    for path in std::mem::take(&mut *list) {
        let _ = std::fs::remove_file(path);
    }
}

/// Which file a path names, links followed: an existing file by its device and inode (the
/// same file under any spelling, through any link), a file yet to be made by the path its
/// links lead to (its directory resolved). What [`stage_file`] and the command line compare
/// paths by.
///
/// ```
/// use alphashade_core::io::output::FileIdentity;
/// let dir = tempfile::tempdir().unwrap();
/// let a = dir.path().join("a.txt");
/// std::fs::write(&a, "x").unwrap();
/// let spelled = dir.path().join(".").join("a.txt");
/// assert_eq!(FileIdentity::of(&a).unwrap(), FileIdentity::of(&spelled).unwrap());
/// let new = dir.path().join("new.txt");
/// assert_ne!(FileIdentity::of(&a).unwrap(), FileIdentity::of(&new).unwrap());
/// assert!(!FileIdentity::of(&a).unwrap().is_special());
/// ```
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FileIdentity {
    /// An existing file: its device and inode, and whether it is a device, FIFO or socket.
    Existing {
        /// The device it is on.
        device: u64,
        /// Its inode.
        inode: u64,
        /// A character or block device, a FIFO or a socket: written straight into.
        special: bool,
    },
    /// A file yet to be made (or, where files have no inodes, any file), by its path: links
    /// and the directory resolved.
    Path(PathBuf),
}

impl FileIdentity {
    /// The identity of `path`.
    pub fn of(path: &Path) -> Result<FileIdentity> {
        match std::fs::metadata(path) {
            Ok(m) => Ok(existing(path, &m)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                let target = follow_links(path)?;
                let name = target
                    .file_name()
                    .ok_or_else(|| Error::Usage(format!("{}: not a file name", path.display())))?;
                let dir = parent_of(&target);
                let dir = dir.canonicalize().unwrap_or(dir);
                Ok(FileIdentity::Path(dir.join(name)))
            }
            Err(e) => Err(Error::io(path, e)),
        }
    }

    /// A device, FIFO or socket: written straight into, so several outputs may share one
    /// (`/dev/null`).
    pub fn is_special(&self) -> bool {
        matches!(self, FileIdentity::Existing { special: true, .. })
    }
}

#[cfg(unix)]
fn existing(_: &Path, m: &Metadata) -> FileIdentity {
    use std::os::unix::fs::MetadataExt;
    FileIdentity::Existing {
        device: m.dev(),
        inode: m.ino(),
        special: !m.is_file() && !m.is_dir(),
    }
}

#[cfg(not(unix))]
fn existing(target: &Path, m: &Metadata) -> FileIdentity {
    match target.canonicalize() {
        Ok(p) if m.is_file() || m.is_dir() => FileIdentity::Path(p),
        _ => FileIdentity::Existing {
            device: 0,
            inode: 0,
            special: true,
        },
    }
}

/// The directory a path is in (`.` for a bare name).
fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The path a chain of symbolic links ends at, read link by link: for a path that names
/// nothing yet (the missing target of a dangling link).
fn follow_links(path: &Path) -> Result<PathBuf> {
    let mut current = path.to_path_buf();
    // As the kernel: a chain longer than 40 is a loop.
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&current).map_err(|e| Error::io(path, e))?;
                current = if to.is_absolute() {
                    to
                } else {
                    parent_of(&current).join(to)
                };
            }
            Ok(_) => return Ok(current),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(current),
            Err(e) => return Err(Error::io(path, e)),
        }
    }
    Err(Error::Usage(format!(
        "{}: too many levels of symbolic links",
        path.display()
    )))
}

/// Writes `path` as [`stage_file`] and [`StagedFile::commit`] do: a reader never sees a
/// half-written file and a failure leaves the destination as it was. Refuses to write over
/// any of `inputs` (compared by [`FileIdentity`]) or onto a directory.
///
/// ```
/// use alphashade_core::io::output::write_file_atomically;
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("out.txt");
/// write_file_atomically(&path, &[], |w| w.write_all(b"hello")).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello");
/// let refused = write_file_atomically(&path, &[path.clone()], |w| w.write_all(b"bye"));
/// assert!(refused.unwrap_err().to_string().contains("refusing to overwrite the input"));
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello");
/// ```
pub fn write_file_atomically(
    path: &Path,
    inputs: &[PathBuf],
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    stage_file(path, inputs, write)?.commit()
}

/// The first half of [`write_file_atomically`]: the checks, and the whole text written —
/// to a temporary file beside the destination, which is left as it was until
/// [`StagedFile::commit`] (or straight into a device or FIFO). A batch hands its staged
/// outputs to a thread of its own to commit.
///
/// ```
/// use alphashade_core::io::output::stage_file;
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("out.txt");
/// let staged = stage_file(&path, &[], |w| w.write_all(b"hello")).unwrap();
/// assert!(!path.exists()); // not in place yet
/// assert_eq!(staged.path(), path.as_path());
/// staged.commit().unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello");
/// drop(stage_file(&path, &[], |w| w.write_all(b"bye")).unwrap()); // never committed
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello");
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1); // no temporary file left
/// ```
pub fn stage_file(
    path: &Path,
    inputs: &[PathBuf],
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<StagedFile> {
    // What the path ends at, links (the kernel's own, as /proc/self/fd/1) followed.
    let old = match std::fs::metadata(path) {
        Ok(m) => Some(m),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(Error::io(path, e)),
    };
    if old.as_ref().is_some_and(Metadata::is_dir) {
        return Err(Error::Usage(format!("{}: is a directory", path.display())));
    }
    // The file a regular file's path names (renamed over); a missing one's, at the end of
    // its links.
    let target = match &old {
        Some(m) if m.is_file() => path.canonicalize().map_err(|e| Error::io(path, e))?,
        Some(_) => path.to_path_buf(),
        None => follow_links(path)?,
    };
    let identity = FileIdentity::of(path)?;
    for input in inputs {
        if FileIdentity::of(input).is_ok_and(|i| i == identity) && !identity.is_special() {
            return Err(Error::Usage(format!(
                "{}: refusing to overwrite the input file",
                path.display()
            )));
        }
    }
    let written = |file: &mut File| -> Result<()> {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, file);
        write(&mut w)
            .and_then(|()| w.flush())
            .map_err(|e| Error::io(path, e))
    };
    match old {
        Some(m) if !m.is_file() => {
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .open(&target)
                .map_err(|e| Error::io(path, e))?;
            written(&mut file)?;
            Ok(StagedFile {
                path: path.to_path_buf(),
                target,
                staging: Staging::Direct,
            })
        }
        old => {
            let mut temporary =
                create_temporary(&target, old.as_ref()).map_err(|e| Error::io(path, e))?;
            // From here on the temporary file is removed on every failure (by the drop).
            let mut staged = StagedFile {
                path: path.to_path_buf(),
                target,
                staging: Staging::Temporary(None),
            };
            let result = written(temporary.as_file_mut());
            staged.staging = Staging::Temporary(Some(temporary));
            result?;
            Ok(staged)
        }
    }
}

/// A temporary file beside `target`, listed in [`TEMPORARIES`], with `old`'s permissions
/// and owner (those of a new file when there is none).
fn create_temporary(
    target: &Path,
    old: Option<&Metadata>,
) -> std::io::Result<tempfile::NamedTempFile> {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // Masked by the umask, as `File::create` is; an old file's mode is set exactly below.
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut list = temporaries();
    let temporary = builder.tempfile_in(parent_of(target))?;
    list.insert(temporary.path().to_path_buf());
    drop(list);
    if let Some(old) = old {
        temporary.as_file().set_permissions(old.permissions())?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            // Only a privileged process may give a file away: elsewhere the old owner is
            // the process' own already, or the change is refused and the file is ours.
            let _ =
                std::os::unix::fs::fchown(temporary.as_file(), Some(old.uid()), Some(old.gid()));
        }
    }
    Ok(temporary)
}

/// An output written but not yet in place (see [`stage_file`]): [`StagedFile::commit`]
/// makes it durable and renames it over its destination; dropped uncommitted, the temporary
/// file is removed and the destination left as it was.
#[derive(Debug)]
pub struct StagedFile {
    path: PathBuf,
    /// Where the links of `path` lead.
    target: PathBuf,
    staging: Staging,
}

#[derive(Debug)]
enum Staging {
    /// Written to a temporary file (`None` only while it is being written).
    Temporary(Option<tempfile::NamedTempFile>),
    /// Written straight into a device or FIFO.
    Direct,
}

impl StagedFile {
    /// Where the file goes, as asked.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the file to the disk (fsync) and renames it over its destination (a no-op
    /// for a device or FIFO, written already).
    pub fn commit(mut self) -> Result<()> {
        let Staging::Temporary(temporary) = &mut self.staging else {
            return Ok(());
        };
        let Some(temporary) = temporary.take() else {
            return Ok(());
        };
        let path = self.path.clone();
        temporary
            .as_file()
            .sync_all()
            .map_err(|e| Error::io(&path, e))?;
        let mut list = temporaries();
        let from = temporary.path().to_path_buf();
        let persisted = temporary.persist(&self.target);
        list.remove(&from);
        drop(list);
        match persisted {
            Ok(_) => Ok(()),
            Err(e) => {
                // The temporary file came back with the error: removed, as never committed.
                let _ = std::fs::remove_file(e.file.path());
                Err(Error::io(&path, e.error))
            }
        }
    }
}

impl Drop for StagedFile {
    fn drop(&mut self) {
        if let Staging::Temporary(temporary) = &mut self.staging {
            if let Some(temporary) = temporary.take() {
                let mut list = temporaries();
                list.remove(temporary.path());
                drop(temporary); // which removes its file
            }
        }
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::{symlink, PermissionsExt};

    fn write(path: &Path, text: &str) -> Result<()> {
        write_file_atomically(path, &[], |w| w.write_all(text.as_bytes()))
    }

    /// A link is followed and its target replaced, the link kept: also along a chain and to
    /// a target yet to be made.
    #[test]
    fn links_are_followed_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.json");
        std::fs::write(&target, "old").unwrap();
        let link = dir.path().join("link.json");
        let chain = dir.path().join("chain.json");
        symlink(&target, &link).unwrap();
        symlink("link.json", &chain).unwrap();
        write(&chain, "new").unwrap();
        assert!(std::fs::symlink_metadata(&chain)
            .unwrap()
            .file_type()
            .is_symlink());
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        let dangling = dir.path().join("dangling.json");
        symlink("made.json", &dangling).unwrap();
        write(&dangling, "made").unwrap();
        assert_eq!(
            std::fs::read_to_string(dir.path().join("made.json")).unwrap(),
            "made"
        );
        let looped = dir.path().join("loop");
        symlink("loop", &looped).unwrap();
        assert!(write(&looped, "x")
            .unwrap_err()
            .to_string()
            .contains("symbolic links"));
    }

    /// A device and a FIFO are written into, never replaced.
    #[test]
    fn special_files_are_written_into() {
        write(Path::new("/dev/null"), "nothing").unwrap();
        let m = std::fs::metadata("/dev/null").unwrap();
        assert!(!m.is_file(), "/dev/null is still a device");
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            return; // no mkfifo here
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
        };
        write(&fifo, "through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), "through the pipe");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    /// The old file's mode is kept; a new file gets the umask's.
    #[test]
    fn permissions_are_kept() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
        write(&path, "new").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        let fresh = dir.path().join("fresh.txt");
        write(&fresh, "x").unwrap();
        let plain = dir.path().join("plain.txt");
        std::fs::File::create(&plain).unwrap();
        let mode_of = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode_of(&fresh), mode_of(&plain));
    }

    /// A link planted under any name beside the output is never written through.
    #[test]
    fn planted_links_are_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        std::fs::write(&victim, "precious").unwrap();
        let pid = std::process::id();
        for name in [format!(".o.json.{pid}.tmp"), ".o.json.tmp".into()] {
            symlink(&victim, dir.path().join(name)).unwrap();
        }
        write(&dir.path().join("o.json"), "{}").unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    }

    /// A failing writer leaves the old file and no temporary file.
    #[test]
    fn a_failed_write_changes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        let failed = write_file_atomically(&path, &[], |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("disk on fire"))
        });
        assert!(failed.unwrap_err().to_string().contains("disk on fire"));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        assert!(temporaries().iter().all(|t| !t.starts_with(dir.path())));
    }
}
