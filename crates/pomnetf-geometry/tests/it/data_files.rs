//! Every file under `data/` parses: scenes, the object manifest, and whatever is added later
//! (the folder is globbed, not listed).

use std::path::{Path, PathBuf};

use pomnetf_geometry::object::{builtin_objects, objects_from_manifest_str};
use pomnetf_geometry::scene::BUILTIN_SCENES;
use pomnetf_geometry::{Object, Scene, Split};

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push(path);
        }
    }
}

#[test]
fn every_data_file_parses() {
    let mut files = Vec::new();
    files_under(&crate::repo_root().join("data"), &mut files);
    assert!(!files.is_empty());
    let mut n_scenes = 0;
    for path in &files {
        let folder = path.parent().unwrap().file_name().unwrap().to_str().unwrap();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        match (folder, ext) {
            ("scenes", "toml") => {
                let scene = Scene::from_toml_file(path).unwrap_or_else(|e| panic!("{e}"));
                assert!(!scene.obstacles().is_empty(), "{}: no obstacles", path.display());
                n_scenes += 1;
            }
            ("objects", "toml") => {
                let text = std::fs::read_to_string(path).unwrap();
                objects_from_manifest_str(&text, path).unwrap_or_else(|e| panic!("{e}"));
            }
            (_, "toml") => {
                // Any other TOML must at least be well-formed until its own loader exists.
                let text = std::fs::read_to_string(path).unwrap();
                toml::from_str::<toml::Table>(&text)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            }
            (_, "obj" | "stl") => {
                pomnetf_geometry::load::mesh(path).unwrap_or_else(|e| panic!("{e}"));
            }
            _ => {}
        }
    }
    assert_eq!(n_scenes, BUILTIN_SCENES.len());
}

#[test]
fn builtin_scenes_have_the_papers_sizes() {
    let tabletop = Scene::builtin("tabletop").unwrap();
    let extents = tabletop.workspace.extents();
    assert!((0..3).all(|i| (extents[i] - 0.5).abs() < 1e-9), "tabletop is a 0.5 m cube");
    let cabinet = Scene::builtin("cabinet").unwrap();
    let inner = |name: &str| {
        cabinet.obstacles().iter().find(|o| o.name == name).unwrap().world_from_obstacle
    };
    // Inner size from the panels: 0.55 deep (x), 1.0 wide (y), 0.6 high (z).
    let width = inner("left_side").translation.y - inner("right_side").translation.y - 0.02;
    let height = inner("top").translation.z - inner("bottom").translation.z - 0.02;
    assert!((width - 1.0).abs() < 1e-9 && (height - 0.6).abs() < 1e-9, "{width} x {height}");
    let tunnel = Scene::builtin("u_tunnel").unwrap();
    let back = tunnel.obstacles().iter().find(|o| o.name == "back_wall").unwrap();
    assert!((back.world_from_obstacle.translation.x - 0.02 - 1.0).abs() < 1e-9, "1 m deep");
    // Each built-in scene has free, in-workspace poses for a sugar box.
    use rand::SeedableRng;
    let sugar = Object::builtin("004_sugar_box").unwrap();
    for name in BUILTIN_SCENES {
        let scene = Scene::builtin(name).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let found = pomnetf_geometry::sample::valid_pose(
            &scene,
            &sugar,
            &pomnetf_geometry::AlwaysReachable,
            10_000,
            &mut rng,
        );
        assert!(found.is_some(), "{name}: no valid pose for a sugar box");
    }
}

#[test]
fn embedded_objects_are_45_seen_and_5_unseen() {
    let seen = builtin_objects(Some(Split::Seen)).unwrap();
    let unseen = builtin_objects(Some(Split::Unseen)).unwrap();
    assert_eq!((seen.len(), unseen.len()), (45, 5));
    for o in seen.iter().chain(&unseen) {
        assert_eq!(o.cloud().len(), 64, "{}", o.name);
        let e = o.extents();
        assert!(e.min() > 0.003 && e.max() < 0.5, "{}: extents {e:?}", o.name);
    }
}
