//! How a page names a file it read: relative to the working directory, or
//! to the shipped chips directory (`chips/ti-tms320c25.ron`) when the
//! binary found its chip files there from elsewhere; never the absolute
//! path of the machine's checkout (a path the user gave stays theirs).

use std::path::Path;

/// `path` as a page shows it ([`shown_in`] from the working directory).
pub fn shown(path: &Path) -> String {
    // Without a working directory (removed under the process) nothing is
    // relative to it.
    let cwd = std::env::current_dir().ok();
    shown_in(path, cwd.as_deref(), &crate::harness::shipped_chip_dir())
}

/// `path` as seen from `cwd`: a relative path as given; an absolute one
/// under `cwd` (if there is one) relative to it; one under `chips` (the shipped chip
/// directory, where the binary looks when `cwd` has none) as
/// `chips/NAME`. Any other absolute path is one the user named on the
/// command line (a chip file in a folder of theirs) and is shown as they
/// gave it: a chain of `..` up from the working directory reads worse.
pub fn shown_in(path: &Path, cwd: Option<&Path>, chips: &Path) -> String {
    if path.is_relative() {
        return path.display().to_string();
    }
    if let Some(r) = cwd.and_then(|c| path.strip_prefix(c).ok()) {
        return r.display().to_string();
    }
    if let Ok(r) = path.strip_prefix(chips) {
        return Path::new("chips").join(r).display().to_string();
    }
    path.display().to_string()
}

/// `value` with every `"chip_file"` string [`shown`]: a page's JSON names
/// the chip files as its text does.
pub fn shown_chip_files(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(m) => {
            for (k, v) in m.iter_mut() {
                match v {
                    serde_json::Value::String(p) if k == "chip_file" => {
                        *p = shown(Path::new(p.as_str()));
                    }
                    v => shown_chip_files(v),
                }
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(shown_chip_files),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_page_names_no_absolute_path() {
        let chips = Path::new("/build/anticipator/chips");
        let at = |p: &str, cwd: &str| shown_in(Path::new(p), Some(Path::new(cwd)), chips);
        // Run from /tmp, the files found in the checkout's chips/.
        assert_eq!(
            at("/build/anticipator/chips/ti-tms320c25.ron", "/tmp"),
            "chips/ti-tms320c25.ron"
        );
        // Under the working directory, relative to it; relative as given.
        assert_eq!(at("/home/u/cell/my.ron", "/home/u"), "cell/my.ron");
        assert_eq!(at("chips/x.ron", "/tmp"), "chips/x.ron");
        // Elsewhere: as the user named it.
        assert_eq!(at("/home/u/a/b.ron", "/home/u/c"), "/home/u/a/b.ron");
        // No working directory: an absolute path outside the chips stays
        // whole (it had been cut against "/" into "home/u/a/b.ron").
        assert_eq!(
            shown_in(Path::new("/home/u/a/b.ron"), None, chips),
            "/home/u/a/b.ron"
        );
        assert_eq!(
            shown_in(Path::new("/home/u/a/b.ron"), Some(Path::new("/")), chips),
            "home/u/a/b.ron"
        );
        // Broken case: the path as given is absolute.
        assert!(!at("/build/anticipator/chips/x.ron", "/tmp").starts_with('/'));
        assert_ne!(
            at("/build/anticipator/chips/x.ron", "/tmp"),
            "/build/anticipator/chips/x.ron"
        );
    }
}
