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

/// The only crates that may depend on candle: the field, and the bench (its hot-path
/// measurements time a training step). The planner stack builds without the network.
const CANDLE: &[&str] = &["pomnetf-field", "pomnetf-bench"];

/// The only crates that may draw progress bars (indicatif): the programs. Libraries report to a
/// `pomnetf_geometry::progress::Progress` observer.
const INDICATIF: &[&str] = &["pomnetf-bench", "pomnetf"];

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
                    assert!(CANDLE.contains(&name.as_str()), "{name} may not depend on candle");
                }
                if dep == "indicatif" {
                    assert!(
                        INDICATIF.contains(&name.as_str()),
                        "{name} may not draw progress bars: take a Progress observer"
                    );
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

/// The production source files of each crate (no tests), as (crate, path relative to `src/`).
fn production_files() -> Vec<(String, PathBuf, PathBuf)> {
    let root = project_root();
    let mut res = Vec::new();
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    crates.push(root.join("xtask"));
    crates.sort();
    for dir in crates {
        let name = dir.file_name().unwrap().to_string_lossy().to_string();
        let src = dir.join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        files.sort();
        for path in files {
            let rel = path.strip_prefix(&src).unwrap().to_path_buf();
            if rel.components().any(|c| c.as_os_str() == "tests" || c.as_os_str() == "tests.rs") {
                continue;
            }
            res.push((name.clone(), rel, path));
        }
    }
    res
}

/// The module path of a file relative to `src/` (`omanip/mod.rs` is `omanip`, `lib.rs` is ``).
fn module_of(rel: &Path) -> String {
    let mut parts: Vec<String> = rel
        .with_extension("")
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into())
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib" | "main")) {
        parts.pop();
    }
    parts.join("::")
}

/// The modules a file imports from its own crate: `crate::a::b` and `super::a` paths, resolved to
/// the longest prefix that is a module of the crate (its own descendants and ancestors left out).
fn imported_modules(text: &str, me: &str, modules: &[String]) -> Vec<String> {
    let code: String = text
        .split("#[cfg(test)]")
        .next()
        .unwrap_or_default()
        .lines()
        .map(|l| l.split("//").next().unwrap_or_default())
        .collect::<Vec<_>>()
        .join("\n");
    let parent: Vec<&str> = me.split("::").filter(|s| !s.is_empty()).collect();
    let parent = &parent[..parent.len().saturating_sub(1)];
    let mut res = Vec::new();
    for (base, start) in [("crate::", 0), ("super::", 1)] {
        for (at, _) in code.match_indices(base) {
            let before = code[..at].chars().last();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let rest = &code[at + base.len()..];
            let path: Vec<String> = rest
                .split("::")
                .map(|seg| {
                    seg.chars()
                        .take_while(|c| c.is_ascii_lowercase() || *c == '_' || c.is_ascii_digit())
                        .collect::<String>()
                })
                .take_while(|seg| !seg.is_empty())
                .collect();
            let mut full: Vec<String> = if start == 1 {
                parent.iter().map(|s| s.to_string()).collect()
            } else {
                Vec::new()
            };
            full.extend(path);
            let target = (1..=full.len())
                .rev()
                .map(|k| full[..k].join("::"))
                .find(|cand| modules.contains(cand));
            if let Some(t) = target
                && t != me
                && !t.starts_with(&format!("{me}::"))
                && !(me.starts_with(&format!("{t}::")))
                && !res.contains(&t)
            {
                res.push(t);
            }
        }
    }
    res
}

#[test]
fn no_import_cycle_between_the_files_of_a_crate() {
    let files = production_files();
    let mut crates: Vec<&str> = files.iter().map(|(c, _, _)| c.as_str()).collect();
    crates.dedup();
    let mut cycles = Vec::new();
    for krate in crates {
        let mine: Vec<_> = files.iter().filter(|(c, _, _)| c == krate).collect();
        let modules: Vec<String> = mine.iter().map(|(_, rel, _)| module_of(rel)).collect();
        let edges: Vec<Vec<usize>> = mine
            .iter()
            .zip(&modules)
            .map(|((_, _, path), me)| {
                let text = std::fs::read_to_string(path).unwrap();
                imported_modules(&text, me, &modules)
                    .iter()
                    .filter_map(|t| modules.iter().position(|m| m == t))
                    .collect()
            })
            .collect();
        // A cycle exists when some module reaches itself.
        for start in 0..modules.len() {
            let mut stack = edges[start].clone();
            let mut seen = vec![false; modules.len()];
            while let Some(v) = stack.pop() {
                if v == start {
                    cycles.push(format!(
                        "{krate}: `{}` imports itself through others",
                        modules[start]
                    ));
                    break;
                }
                if !std::mem::replace(&mut seen[v], true) {
                    stack.extend(&edges[v]);
                }
            }
        }
    }
    assert!(
        cycles.is_empty(),
        "import cycles between files (docs/ARCHITECTURE.md):\n{}",
        cycles.join("\n")
    );
}

/// Production files over 500 lines, each one algorithm (STYLE.md: one concept per file).
const LONG_FILES: &[(&str, &str)] = &[(
    "crates/pomnetf-plan/src/rmp/mod.rs",
    "the RMP smoother (Sec. III-E): one integration loop",
)];

#[test]
fn files_over_500_lines_are_one_algorithm_each() {
    let root = project_root();
    let mut unlisted = Vec::new();
    for (_, _, path) in production_files() {
        let lines = std::fs::read_to_string(&path).unwrap().lines().count();
        let rel = path.strip_prefix(&root).unwrap().to_string_lossy().to_string();
        if lines > 500 {
            match LONG_FILES.iter().find(|(p, _)| *p == rel) {
                Some((_, why)) => eprintln!("note: {rel}: {lines} lines ({why})"),
                None => unlisted.push(format!("{rel}: {lines} lines")),
            }
        }
    }
    assert!(
        unlisted.is_empty(),
        "split these by concept, or list them in LONG_FILES with the one algorithm they hold:\n{}",
        unlisted.join("\n")
    );
}

/// Domain types that hold checked invariants: read from files through the format layouts and
/// checked, never deserialized directly (docs/ARCHITECTURE.md).
const NO_SERDE: &[(&str, &str)] = &[
    ("crates/pomnetf-geometry/src/scene.rs", "pub struct Scene"),
    ("crates/pomnetf-geometry/src/object.rs", "pub struct Object"),
    ("crates/pomnetf-kinematics/src/robot.rs", "pub struct Robot"),
];

#[test]
fn domain_types_with_invariants_derive_no_serde() {
    let root = project_root();
    for (file, item) in NO_SERDE {
        let text = std::fs::read_to_string(root.join(file)).unwrap();
        let at = text.find(item).unwrap_or_else(|| panic!("{file}: `{item}` not found"));
        let attrs: Vec<&str> = text[..at]
            .lines()
            .rev()
            .take_while(|l| l.starts_with("#[") || l.starts_with("///"))
            .collect();
        assert!(
            !attrs
                .iter()
                .any(|l| l.starts_with("#[")
                    && (l.contains("Serialize") || l.contains("Deserialize"))),
            "{file}: `{item}` derives serde; read it through its format layout and check it"
        );
    }
}
