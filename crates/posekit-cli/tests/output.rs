//! `-o` and `--plot` keep what the output path is: a regular file is replaced atomically
//! with its mode kept, a symbolic link is followed, hard links stay linked, devices and
//! FIFOs are written in place (a full device is an I/O error), and a signal never leaves a
//! temporary file behind. Device nodes are private ones made with `mknod` in a temporary
//! folder, never the machine's own.
#![cfg(unix)]

mod common;

use common::{fails, ok, posekit, workspace_root};
use std::fs;
use std::io::{Read, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const QUAT_IN: &str = "0,0,0,1\n";
const ROTVEC_OUT: &str = "0,0,0\n";

fn convert_to(output: &Path) -> std::process::Output {
    posekit(
        &[
            "convert",
            "--from",
            "quat",
            "--to",
            "rotvec",
            "-o",
            output.to_str().unwrap(),
        ],
        QUAT_IN,
    )
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A private device node (`mknod PATH c MAJOR MINOR`); the tests run as root, as CI does.
fn device(dir: &Path, name: &str, major: u32, minor: u32) -> PathBuf {
    let path = dir.join(name);
    let status = Command::new("mknod")
        .arg(&path)
        .args(["c", &major.to_string(), &minor.to_string()])
        .status()
        .expect("mknod runs");
    assert!(
        status.success(),
        "mknod {} c {major} {minor} (needs root)",
        path.display()
    );
    path
}

fn fifo(dir: &Path, name: &str) -> PathBuf {
    let path = dir.join(name);
    let status = Command::new("mkfifo")
        .arg(&path)
        .status()
        .expect("mkfifo runs");
    assert!(status.success());
    path
}

#[test]
fn a_regular_file_keeps_its_mode_and_is_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    fs::write(&out, "old\n").unwrap();
    fs::set_permissions(&out, fs::Permissions::from_mode(0o600)).unwrap();
    let inode = fs::metadata(&out).unwrap().ino();
    assert_eq!(ok(&convert_to(&out)), "");
    assert_eq!(fs::read_to_string(&out).unwrap(), ROTVEC_OUT);
    let m = fs::metadata(&out).unwrap();
    assert_eq!(m.permissions().mode() & 0o7777, 0o600);
    assert_ne!(
        m.ino(),
        inode,
        "replaced by a rename, not rewritten in place"
    );
    assert_eq!(names_in(dir.path()), ["out.csv"]);
}

#[test]
fn a_symbolic_link_is_followed_and_stays_a_link() {
    let dir = tempfile::tempdir().unwrap();
    fs::create_dir(dir.path().join("real")).unwrap();
    let target = dir.path().join("real/target.csv");
    fs::write(&target, "old\n").unwrap();
    fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("real/target.csv", &link).unwrap();
    ok(&convert_to(&link));
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(fs::read_to_string(&target).unwrap(), ROTVEC_OUT);
    assert_eq!(
        fs::metadata(&target).unwrap().permissions().mode() & 0o777,
        0o640
    );
    assert_eq!(names_in(dir.path()), ["link.csv", "real"]);
    assert_eq!(names_in(&dir.path().join("real")), ["target.csv"]);

    // A dangling link creates its target.
    let dangling = dir.path().join("dangling.csv");
    std::os::unix::fs::symlink("real/new.csv", &dangling).unwrap();
    ok(&convert_to(&dangling));
    assert!(fs::symlink_metadata(&dangling)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        fs::read_to_string(dir.path().join("real/new.csv")).unwrap(),
        ROTVEC_OUT
    );
}

#[test]
fn hard_links_stay_one_file() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.csv");
    let b = dir.path().join("b.csv");
    fs::write(&a, "old old old old old\n").unwrap();
    fs::hard_link(&a, &b).unwrap();
    ok(&convert_to(&a));
    assert_eq!(fs::read_to_string(&a).unwrap(), ROTVEC_OUT);
    assert_eq!(
        fs::read_to_string(&b).unwrap(),
        ROTVEC_OUT,
        "truncated, not appended to"
    );
    assert_eq!(
        fs::metadata(&a).unwrap().ino(),
        fs::metadata(&b).unwrap().ino()
    );
    assert_eq!(names_in(dir.path()), ["a.csv", "b.csv"]);
}

#[test]
fn devices_are_written_in_place_and_a_full_one_fails() {
    let dir = tempfile::tempdir().unwrap();
    let null = device(dir.path(), "null", 1, 3);
    ok(&convert_to(&null));
    assert!(fs::metadata(&null).unwrap().file_type().is_char_device());

    let full = device(dir.path(), "full", 1, 7);
    let err = fails(&convert_to(&full), 1);
    assert!(err.contains("No space left on device"), "{err}");
    assert!(fs::metadata(&full).unwrap().file_type().is_char_device());
    assert_eq!(names_in(dir.path()), ["full", "null"]);

    // The same for the optimized graph and the picture of `posekit pgo`.
    let graph = workspace_root().join("examples/parking-garage.g2o");
    let graph = graph.to_str().unwrap();
    let err = fails(
        &posekit(&["pgo", graph, "-o", full.to_str().unwrap()], ""),
        1,
    );
    assert!(err.contains("No space left on device"), "{err}");
    // The picture's format comes from its name.
    let full_png = device(dir.path(), "full.png", 1, 7);
    let null_png = device(dir.path(), "null.png", 1, 3);
    let out = dir.path().join("opt.g2o");
    let err = fails(
        &posekit(
            &[
                "pgo",
                graph,
                "-o",
                out.to_str().unwrap(),
                "--plot",
                full_png.to_str().unwrap(),
            ],
            "",
        ),
        1,
    );
    assert!(err.contains("No space left on device"), "{err}");
    ok(&posekit(
        &[
            "pgo",
            graph,
            "-o",
            null.to_str().unwrap(),
            "--plot",
            null_png.to_str().unwrap(),
        ],
        "",
    ));
    for node in [&null, &null_png, &full_png] {
        assert!(fs::metadata(node).unwrap().file_type().is_char_device());
    }
    assert_eq!(
        names_in(dir.path()),
        ["full", "full.png", "null", "null.png", "opt.g2o"]
    );
}

#[test]
fn a_fifo_is_written_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let pipe = fifo(dir.path(), "pipe");
    let (sender, received) = std::sync::mpsc::channel();
    {
        let pipe = pipe.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            fs::File::open(pipe)
                .unwrap()
                .read_to_string(&mut text)
                .unwrap();
            sender.send(text).unwrap();
        });
    }
    ok(&convert_to(&pipe));
    // Had the FIFO been replaced by a file, its reader would still be waiting.
    let text = received
        .recv_timeout(Duration::from_secs(20))
        .expect("the FIFO's reader got the output");
    assert_eq!(text, ROTVEC_OUT);
    assert!(fs::metadata(&pipe).unwrap().file_type().is_fifo());
    assert_eq!(names_in(dir.path()), ["pipe"]);
}

#[test]
fn standard_output_by_name_is_the_inherited_descriptor() {
    // Appending through the shell's `>>` keeps appending: the output goes to the inherited
    // descriptor, not to a file that replaces the one the shell opened. The name is a
    // private link to /proc/self/fd/1 (what /dev/stdout is), not the machine's /dev/stdout.
    let dir = tempfile::tempdir().unwrap();
    let stdout = dir.path().join("stdout");
    std::os::unix::fs::symlink("/proc/self/fd/1", &stdout).unwrap();
    let log = dir.path().join("log.csv");
    fs::write(&log, "first\n").unwrap();
    let file = fs::OpenOptions::new().append(true).open(&log).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_posekit"))
        .args([
            "convert",
            "--from",
            "quat",
            "--to",
            "rotvec",
            "-o",
            "/dev/stdout",
        ])
        .stdin(Stdio::piped())
        .stdout(file)
        .spawn()
        .and_then(|mut child| {
            child.stdin.take().unwrap().write_all(QUAT_IN.as_bytes())?;
            child.wait()
        })
        .unwrap();
    assert!(status.success());
    assert_eq!(
        fs::read_to_string(&log).unwrap(),
        format!("first\n{ROTVEC_OUT}")
    );
}

/// Starts `posekit convert` writing to `out` from a pipe that stays open, waits until its
/// temporary file exists, sends `signal` and returns how the process ended.
fn interrupted_while_writing(dir: &Path, out: &Path, signal: i32) -> std::process::ExitStatus {
    let mut child = Command::new(env!("CARGO_BIN_EXE_posekit"))
        .args(["convert", "--from", "quat", "--to", "rotvec", "-o"])
        .arg(out)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    input.write_all(QUAT_IN.repeat(1000).as_bytes()).unwrap();
    let start = Instant::now();
    while !names_in(dir).iter().any(|n| n.ends_with(".tmp")) {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "no temporary file appeared"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let status = Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let status = child.wait().unwrap();
    drop(input);
    status
}

#[test]
fn a_signal_mid_write_leaves_the_old_file_and_no_temporary() {
    for signal in [2, 15] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.csv");
        fs::write(&out, "old\n").unwrap();
        let status = interrupted_while_writing(dir.path(), &out, signal);
        assert_eq!(
            status.signal(),
            Some(signal),
            "ended by the signal: {status:?}"
        );
        assert_eq!(names_in(dir.path()), ["out.csv"], "signal {signal}");
        assert_eq!(fs::read_to_string(&out).unwrap(), "old\n");
    }
}

#[test]
fn a_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let err = fails(&convert_to(dir.path()), 1);
    assert!(err.contains("is a directory"), "{err}");
}
