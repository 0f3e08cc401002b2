//! Compiling and running C programs against the library built by this `cargo test` run.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The directory holding `libfwmav_controller.{a,so}` built alongside this test, or
/// `FWMAV_LIB_DIR` when set (to test prebuilt libraries).
pub fn lib_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("FWMAV_LIB_DIR") {
        return dir.into();
    }
    let exe = std::env::current_exe().expect("test executable path");
    exe.ancestors()
        .skip(1)
        .take(2)
        .find(|d| d.join("libfwmav_controller.a").is_file())
        .unwrap_or_else(|| {
            panic!(
                "libfwmav_controller.a not found next to {}; build it with \
                 `cargo build -p controller-capi` or set FWMAV_LIB_DIR",
                exe.display()
            )
        })
        .to_path_buf()
}

pub fn run(cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e} (is a C compiler installed?)"));
    assert!(
        out.status.success(),
        "{cmd:?} failed ({}):\n{}{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// Compiles `source` with the flags firmware builds would use against the committed header
/// and links it with `link` (the library arguments); returns the executable.
pub fn compile(source: &Path, name: &str, link: &[String]) -> PathBuf {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let exe = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    run(Command::new(cc)
        .args([
            "-std=c11",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
        ])
        // Extra flags, such as scripts/sanitize's -fsanitize=address for a library built
        // with AddressSanitizer.
        .args(
            std::env::var("FWMAV_CFLAGS")
                .unwrap_or_default()
                .split_whitespace(),
        )
        .arg(source)
        .arg("-I")
        .arg(crate_dir.join("include"))
        .args(link)
        // What `rustc --print native-static-libs` lists for this target (glibc Linux).
        .args([
            "-lgcc_s",
            "-lutil",
            "-lrt",
            "-lpthread",
            "-lm",
            "-ldl",
            "-o",
        ])
        .arg(&exe));
    exe
}
