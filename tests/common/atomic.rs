//! Killing a writer inside `write_atomic`'s window, deterministically
//! (`mod atomic;` with `#[path = "common/atomic.rs"]`).
//!
//! Debug builds of pnp-sketch have a test-only fault point
//! ([`PAUSE_BEFORE_RENAME_ENV`]): with the variable naming a marker file, the
//! first `write_atomic` of the process writes and syncs its temporary file,
//! writes the temporary file's path into the marker and sleeps forever, just
//! before the rename. [`pause_in_window`] starts a writer so armed and waits
//! for that moment; the caller checks the files, SIGKILLs the writer and
//! checks again.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub use pnp_sketch::format::PAUSE_BEFORE_RENAME_ENV;

/// Starts `cmd` with the fault point armed (marker `marker`, which must not
/// exist yet) and waits until it is paused between writing its temporary file
/// and renaming it over the target. Returns the child and the temporary
/// file's path.
///
/// Panics (killing the child) if the child exits first: it then wrote its
/// file, if at all, without `write_atomic`.
pub fn pause_in_window(mut cmd: Command, marker: &Path) -> (Child, PathBuf) {
    assert!(!marker.exists(), "{} exists already", marker.display());
    let mut child = cmd
        .env(PAUSE_BEFORE_RENAME_ENV, marker)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(marker)
            && text.ends_with(".tmp")
        {
            return (child, PathBuf::from(text));
        }
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            panic!(
                "the writer exited ({status}) without pausing at write_atomic's fault point: \
                 it did not write through write_atomic\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        if start.elapsed() > Duration::from_secs(300) {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("the writer did not reach write_atomic's fault point in 300 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// SIGKILLs `child` (`Child::kill` on Unix) and reaps it.
pub fn kill(mut child: Child) {
    child.kill().unwrap();
    child.wait().unwrap();
}

/// What is at `path`: its bytes, or `None` when there is no file.
pub fn contents(path: &Path) -> Option<Vec<u8>> {
    match std::fs::read(path) {
        Ok(b) => Some(b),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => panic!("{}: {e}", path.display()),
    }
}

/// Runs `cmd` as an armed writer of `target`, and checks the window: while
/// it is paused, and after it is killed there, `target` holds exactly
/// `old` (`None`: no file), and the temporary file beside it satisfies
/// `new_ok`. Returns the temporary file's bytes.
pub fn kill_in_window_keeps_old(
    cmd: Command,
    marker: &Path,
    target: &Path,
    old: Option<&[u8]>,
    what: &str,
) -> Vec<u8> {
    let (child, tmp) = pause_in_window(cmd, marker);
    let in_window = contents(target);
    let tmp_bytes = contents(&tmp);
    kill(child);
    assert_eq!(
        in_window.as_deref(),
        old,
        "{what}: {} changed before the rename",
        target.display()
    );
    assert_eq!(
        contents(target).as_deref(),
        old,
        "{what}: {} is not the old file after the kill",
        target.display()
    );
    assert_eq!(
        tmp.parent(),
        target.parent(),
        "{what}: the temporary file is not beside the target"
    );
    let tmp_bytes = tmp_bytes.unwrap_or_else(|| panic!("{what}: no temporary file"));
    assert!(!tmp_bytes.is_empty(), "{what}: empty temporary file");
    assert_ne!(
        Some(tmp_bytes.as_slice()),
        old,
        "{what}: nothing new written"
    );
    tmp_bytes
}
