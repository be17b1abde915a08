//! Records the git revision for `--version` and `meta.json`.
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/refs");
    let rev = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty());
    let version = env!("CARGO_PKG_VERSION");
    match rev {
        Some(rev) => {
            println!("cargo:rustc-env=FROTH_GIT_REVISION={rev}");
            println!("cargo:rustc-env=FROTH_VERSION_STRING={version} ({rev})");
        }
        None => println!("cargo:rustc-env=FROTH_VERSION_STRING={version}"),
    }
}
