//! Tidy checks over the repository: lints, dependency direction, no debugging leftovers.

use std::path::{Path, PathBuf};

use crate::project_root;

/// Internal dependencies each crate may have (SPEC.md §1, STYLE.md §2).
const ALLOWED: &[(&str, &[&str])] = &[
    ("pomnetf-testkit", &[]),
    ("pomnetf-geometry", &[]),
    ("pomnetf-oracle", &["pomnetf-geometry"]),
    ("pomnetf-kinematics", &["pomnetf-geometry"]),
    ("pomnetf-field", &["pomnetf-geometry"]),
    ("pomnetf-plan", &["pomnetf-geometry", "pomnetf-kinematics", "pomnetf-oracle"]),
    (
        "pomnetf-baselines",
        &["pomnetf-geometry", "pomnetf-kinematics", "pomnetf-plan", "pomnetf-oracle"],
    ),
    (
        "pomnetf-bench",
        &[
            "pomnetf-geometry",
            "pomnetf-kinematics",
            "pomnetf-field",
            "pomnetf-plan",
            "pomnetf-baselines",
            "pomnetf-oracle",
        ],
    ),
    (
        "pomnetf",
        &[
            "pomnetf-geometry",
            "pomnetf-kinematics",
            "pomnetf-field",
            "pomnetf-plan",
            "pomnetf-baselines",
            "pomnetf-bench",
            "pomnetf-oracle",
        ],
    ),
    ("xtask", &[]),
];

/// Crates for tests: under `[dev-dependencies]` only, but in the crates listed with them
/// (pomnetf-bench checks a run's stored plans with the oracle). Every crate may have the
/// test-support crate as a dev-dependency.
const TEST_ONLY: &[(&str, &[&str])] =
    &[("pomnetf-oracle", &["pomnetf-bench"]), ("pomnetf-testkit", &[])];

/// Crates that must never see candle (the planner stack builds without the network).
const NO_CANDLE: &[&str] =
    &["pomnetf-geometry", "pomnetf-kinematics", "pomnetf-plan", "pomnetf-baselines"];

fn manifests() -> Vec<PathBuf> {
    let root = project_root();
    let mut res = vec![root.join("xtask/Cargo.toml")];
    for entry in std::fs::read_dir(root.join("crates")).unwrap() {
        let path = entry.unwrap().path().join("Cargo.toml");
        if path.exists() {
            res.push(path);
        }
    }
    res
}

fn read_toml(path: &Path) -> toml::Table {
    let text = std::fs::read_to_string(path).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_crate_uses_workspace_lints_and_metadata() {
    for path in manifests() {
        let manifest = read_toml(&path);
        let lints =
            manifest.get("lints").and_then(|l| l.get("workspace")).and_then(|w| w.as_bool());
        assert_eq!(lints, Some(true), "{}: needs `[lints] workspace = true`", path.display());
        let package = manifest["package"].as_table().unwrap();
        for key in ["version", "edition", "publish"] {
            let inherited =
                package.get(key).and_then(|v| v.get("workspace")).and_then(|w| w.as_bool());
            assert_eq!(inherited, Some(true), "{}: `{key}.workspace = true`", path.display());
        }
        let name = package["name"].as_str().unwrap();
        let folder = path.parent().unwrap().file_name().unwrap().to_str().unwrap();
        assert_eq!(name, folder, "{}: folder name = crate name", path.display());
    }
}

#[test]
fn dependency_edges_follow_the_architecture() {
    for path in manifests() {
        let manifest = read_toml(&path);
        let name = manifest["package"]["name"].as_str().unwrap().to_string();
        let allowed = ALLOWED
            .iter()
            .find(|(crate_name, _)| *crate_name == name)
            .unwrap_or_else(|| panic!("{name} is not in the architecture table of tidy.rs"))
            .1;
        for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
            let Some(deps) = manifest.get(section).and_then(|d| d.as_table()) else { continue };
            for dep in deps.keys() {
                if dep == "pomnetf-testkit" {
                    assert_eq!(section, "dev-dependencies", "{name}: {dep} is for tests only");
                } else if dep.starts_with("pomnetf") {
                    assert!(
                        allowed.contains(&dep.as_str()),
                        "{name} may not depend on {dep} (see docs/ARCHITECTURE.md)"
                    );
                }
                if dep.starts_with("candle") {
                    assert!(!NO_CANDLE.contains(&name.as_str()), "{name} may not depend on candle");
                }
                if let Some((_, users)) = TEST_ONLY.iter().find(|(crate_name, _)| crate_name == dep)
                {
                    assert!(
                        section == "dev-dependencies" || users.contains(&name.as_str()),
                        "{name}: {dep} is for tests (a dev-dependency)"
                    );
                }
            }
        }
    }
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "target") {
                rust_files(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_debugging_leftovers() {
    let root = project_root();
    let mut files = Vec::new();
    rust_files(&root.join("crates"), &mut files);
    rust_files(&root.join("xtask/src"), &mut files);
    let needles = [concat!("db", "g!("), concat!("to", "do!("), concat!("unimpl", "emented!(")];
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        for (i, line) in text.lines().enumerate() {
            for needle in needles {
                assert!(!line.contains(needle), "{}:{}: `{needle}` left in", path.display(), i + 1);
            }
        }
    }
}
