//! Build script: records the git revision the binary was built from as
//! `ANTICIPATOR_REVISION` (the report's metadata header). A build outside a
//! repository (a tarball, a registry download) records nothing and the
//! report says "unknown".

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

/// Watches `path` if it exists: a path that does not would make cargo run
/// this script, and rebuild the crate, on every build.
fn watch(path: String) {
    if std::path::Path::new(&path).exists() {
        println!("cargo:rerun-if-changed={path}");
    }
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        // A new commit or checkout changes HEAD or the ref it names.
        watch(format!("{dir}/HEAD"));
        if let (Some(r), Some(common)) = (
            git(&["symbolic-ref", "-q", "HEAD"]),
            git(&["rev-parse", "--git-common-dir"]),
        ) {
            watch(format!("{common}/{r}"));
            watch(format!("{common}/packed-refs"));
        }
    }
    if let Some(rev) = git(&["rev-parse", "--short=12", "HEAD"]) {
        println!("cargo:rustc-env=ANTICIPATOR_REVISION={rev}");
    }
}
