//! End-to-end tests of the `pomnetf` program: JSON on stdout, clear errors and non-zero exits.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

mod grasps;
mod kinematics;
mod placements;
mod plan;
mod plan_case;
mod plan_render;

/// Runs the program in a scratch folder, so that its default caches (`target/pomnetf/cache`,
/// relative to the working directory) never land in the source tree.
fn pomnetf(args: &[&str]) -> Output {
    let cwd = std::env::temp_dir().join(format!("pomnetf-cli-{}", std::process::id()));
    std::fs::create_dir_all(&cwd).expect("a scratch folder");
    Command::new(env!("CARGO_BIN_EXE_pomnetf"))
        .current_dir(&cwd)
        .args(args)
        .output()
        .expect("the binary runs")
}

#[track_caller]
fn ok_json(args: &[&str]) -> Value {
    let out = pomnetf(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "pomnetf {args:?} failed: {stderr}");
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// Runs a command that must fail; returns its stderr after checking it holds every `want`.
#[track_caller]
fn check_error(args: &[&str], want: &[&str]) -> String {
    let out = pomnetf(args);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "pomnetf {args:?} should fail");
    // 1 for our errors, 2 for clap's usage errors; a panic would be 101.
    assert!(matches!(out.status.code(), Some(1 | 2)), "a clean failure, not a panic: {stderr}");
    assert!(out.stdout.is_empty(), "nothing on stdout on failure");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for w in want {
        assert!(stderr.contains(w), "stderr should contain `{w}`: {stderr}");
    }
    stderr
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

/// A unit workspace with one 0.2 m box in its middle.
fn one_box() -> String {
    let block = pomnetf_testkit::box_obstacle("block", [0.2; 3], [0.5; 3], "");
    pomnetf_testkit::scene_toml("one_box", [0.0; 3], [1.0; 3], &block)
}

#[test]
fn speed_reports_distance_and_speed_per_pose() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(dir.path(), "scene.toml", &one_box());
    let poses = write(
        dir.path(),
        "poses.json",
        "[[0.5, 0.5, 0.5, 0, 0, 0], [0.9, 0.5, 0.5, 0, 0, 0], [0.5, 0.5, 0.72, 0, 0, 0]]",
    );
    let out =
        ok_json(&["speed", "--scene", &scene, "--object", "004_sugar_box", "--poses", &poses]);
    let results = out["results"].as_array().unwrap();
    assert_eq!(results.len(), 3);
    assert_eq!(results[0]["valid"], false);
    assert!(results[0]["distance"].as_f64().unwrap() < 0.0);
    // The sugar box's half depth along x is about 0.024: 0.9 - 0.6 - 0.024 = 0.276.
    let d1 = results[1]["distance"].as_f64().unwrap();
    assert!((d1 - 0.276).abs() < 0.005, "{d1}");
    assert_eq!(results[1]["speed"].as_f64().unwrap(), 1.0);
    let s2 = results[2]["speed"].as_f64().unwrap();
    assert!(s2 > 0.1 && s2 < 1.0, "near the block the speed is between the bounds: {s2}");
}

#[test]
fn nan_in_a_pose_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let poses =
        write(dir.path(), "poses.json", r#"[[0.5, 0, 0.1, 0, 0, 0], [0.5, 0, 0.1, "NaN", 0, 0]]"#);
    check_error(
        &["speed", "--scene", "tabletop", "--object", "004_sugar_box", "--poses", &poses],
        &["poses.json", "pose 1", "roll", "NaN"],
    );
    let literal = write(dir.path(), "literal.json", "[[0.5, 0, 0.1, NaN, 0, 0]]");
    check_error(
        &["speed", "--scene", "tabletop", "--object", "004_sugar_box", "--poses", &literal],
        &["literal.json", "not valid JSON"],
    );
    let short = write(dir.path(), "short.json", "[[0.5, 0, 0.1]]");
    check_error(
        &["speed", "--scene", "tabletop", "--object", "004_sugar_box", "--poses", &short],
        &["short.json", "pose 0"],
    );
}

#[test]
fn broken_scenes_name_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let unknown = write(dir.path(), "unknown.toml", &one_box().replace("d_min", "dmin"));
    check_error(&["scene", "show", "--scene", &unknown], &["unknown.toml", "dmin"]);
    let negative = write(
        dir.path(),
        "negative.toml",
        &one_box().replace("size = [0.2, 0.2, 0.2]", "size = [0.2, -0.3, 0.2]"),
    );
    check_error(
        &["scene", "show", "--scene", &negative],
        &["negative.toml", "obstacles[0].size[1]", "-0.3"],
    );
    let mesh = write(
        dir.path(),
        "mesh.toml",
        &one_box().replace(
            "kind = \"box\"\nsize = [0.2, 0.2, 0.2]",
            "kind = \"mesh\"\npath = \"missing.stl\"",
        ),
    );
    check_error(
        &["scene", "show", "--scene", &mesh],
        &["mesh.toml", "obstacles[0].path", "missing.stl"],
    );
    check_error(&["scene", "show", "--scene", "kitchen"], &["unknown scene `kitchen`", "tabletop"]);
}

#[test]
fn broken_objects_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let empty = write(dir.path(), "empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    let poses = write(dir.path(), "poses.json", "[[0.5, 0, 0.1, 0, 0, 0]]");
    check_error(
        &["speed", "--scene", "tabletop", "--object", &empty, "--poses", &poses],
        &["empty.obj", "no triangles"],
    );
    let missing = dir.path().join("nowhere.stl");
    check_error(
        &["speed", "--scene", "tabletop", "--object", missing.to_str().unwrap(), "--poses", &poses],
        &["nowhere.stl", "not found"],
    );
    check_error(
        &["speed", "--scene", "tabletop", "--object", "999_teapot", "--poses", &poses],
        &["unknown object `999_teapot`", "004_sugar_box"],
    );
}

#[test]
fn scene_show_lists_every_obstacle() {
    for name in ["tabletop", "u_tunnel", "cabinet"] {
        let out = ok_json(&["scene", "show", "--scene", name]);
        assert_eq!(out["name"], name);
        let obstacles = out["obstacles"].as_array().unwrap();
        assert!(!obstacles.is_empty());
        for o in obstacles {
            assert!(o["kind"].is_string() && o["pose"]["xyz"].is_array(), "{o}");
        }
        assert_eq!(out["workspace"]["min"].as_array().unwrap().len(), 3);
        assert!(out["speed"]["d_max"].as_f64().unwrap() > 0.0);
    }
    let tabletop = ok_json(&["scene", "show", "--scene", "tabletop"]);
    let block = tabletop["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["name"] == "center_block")
        .unwrap();
    assert_eq!(block["kind"], "box");
    assert_eq!(block["size"], serde_json::json!([0.2, 0.2, 0.3]));
}

#[test]
fn gen_data_writes_a_readable_dataset() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("data.safetensors");
    let out = ok_json(&[
        "gen-data",
        "--scene",
        "tabletop",
        "--objects",
        "004_sugar_box,025_mug",
        "--tuples",
        "300",
        "--seed",
        "3",
        "--out",
        out_path.to_str().unwrap(),
    ]);
    assert_eq!(out["tuples"], 600);
    let data = pomnetf_geometry::dataset::read(&out_path).unwrap();
    assert_eq!(data.len(), 600);
    assert_eq!(data.header.objects.len(), 2);
    assert_eq!(data.header.config.seed, 3);
    check_error(
        &[
            "gen-data",
            "--scene",
            "tabletop",
            "--objects",
            "seen",
            "--tuples",
            "0",
            "--out",
            out_path.to_str().unwrap(),
        ],
        &["--tuples"],
    );
}

#[test]
fn render_scene_writes_a_png_and_an_svg() {
    let dir = tempfile::tempdir().unwrap();
    let poses = write(
        dir.path(),
        "poses.json",
        "[[0.35, 0.15, 0.1, 0, 0, 0], [0.5, 0.15, 0.4, 0, 1.57, 0]]",
    );
    for ext in ["png", "svg"] {
        let out_path = dir.path().join(format!("scene.{ext}"));
        ok_json(&[
            "render",
            "scene",
            "--scene",
            "tabletop",
            "--object",
            "025_mug",
            "--poses",
            &poses,
            "--out",
            out_path.to_str().unwrap(),
        ]);
        let bytes = std::fs::read(&out_path).unwrap();
        if ext == "png" {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        } else {
            assert!(String::from_utf8_lossy(&bytes).contains("<svg"));
        }
    }
}

#[test]
fn mesh_collision_models() {
    // Needs ../shared (the YCB meshes and their convex pieces).
    let Some(mug) = pomnetf_testkit::shared("assets/ycb/025_mug.obj", "mesh_collision_models")
    else {
        return;
    };
    let ycb = mug.parent().unwrap().to_path_buf();
    let dir = tempfile::tempdir().unwrap();
    // Inside the mug's opening: the hull fills it, the convex pieces leave it free.
    let poses = write(dir.path(), "poses.json", "[[0.5, 0.0, 0.3, 0, 0, 0]]");
    let scene = write(
        dir.path(),
        "pin.toml",
        &one_box().replace(
            "size = [0.2, 0.2, 0.2]\nxyz = [0.5, 0.5, 0.5]",
            "size = [0.01, 0.01, 0.01]\nxyz = [0.5, 0.0, 0.33]",
        ),
    );
    let mug = ycb.join("025_mug.obj");
    let mug = mug.to_str().unwrap();
    let run = |collision: &str| {
        let out = ok_json(&[
            "speed",
            "--scene",
            &scene,
            "--object",
            mug,
            "--poses",
            &poses,
            "--collision",
            collision,
        ]);
        out["results"][0]["distance"].as_f64().unwrap()
    };
    let (hull, pieces) = (run("hull"), run("pieces"));
    assert!(hull < 0.0 && pieces > 0.0, "hull {hull}, pieces {pieces}");
    let lonely = write(
        dir.path(),
        "lonely.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n",
    );
    check_error(
        &[
            "speed",
            "--scene",
            &scene,
            "--object",
            &lonely,
            "--poses",
            &poses,
            "--collision",
            "pieces",
        ],
        &["lonely.obj", "convex"],
    );
}

#[test]
fn train_then_query_a_field() {
    let dir = tempfile::tempdir().unwrap();
    let config = write(
        dir.path(),
        "train.toml",
        "[data]\ntuples_per_object = 200\nseed = 1\n\n[train]\nsteps = 20\nbatch_size = 64\ncheckpoint_every = 10\n\n[train.model]\nencoder_width = 16\ngenerator_width = 32\nfourier_rows = 8\n",
    );
    let out_dir = dir.path().join("field");
    let out = out_dir.to_str().unwrap();
    let args = [
        "train",
        "--scene",
        "tabletop",
        "--objects",
        "004_sugar_box",
        "--config",
        &config,
        "--out",
        out,
    ];
    let report = ok_json(&args);
    assert_eq!(report["steps"], 20);
    assert_eq!(report["dataset"]["reused"], false);
    for file in [
        "field.safetensors",
        "field.toml",
        "loss.csv",
        "loss.png",
        "report.json",
        "data.safetensors",
    ] {
        assert!(out_dir.join(file).exists(), "{file} is written");
    }
    // A second run with the same inputs reuses the dataset; --resume continues the steps.
    let again = ok_json(&[&args[..], &["--resume"]].concat());
    assert_eq!(again["dataset"]["reused"], true);
    let pairs = write(
        dir.path(),
        "pairs.json",
        "[[[0.3, 0.1, 0.1, 0, 0, 0], [0.7, -0.1, 0.2, 0, 0, 1.0]], [[0.7, -0.1, 0.2, 0, 0, 1.0], [0.3, 0.1, 0.1, 0, 0, 0]]]",
    );
    let query = ok_json(&[
        "field",
        "query",
        "--checkpoint",
        out,
        "--object",
        "004_sugar_box",
        "--pairs",
        &pairs,
    ]);
    let results = query["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    assert_eq!(results[0]["time"], results[1]["time"], "T is symmetric");
    assert!(results[0]["speed_start"].as_f64().unwrap() > 0.0);
    // Broken inputs.
    let bad = write(dir.path(), "bad.toml", "[train]\nstep = 20\n");
    check_error(
        &[
            "train",
            "--scene",
            "tabletop",
            "--objects",
            "004_sugar_box",
            "--config",
            &bad,
            "--out",
            out,
        ],
        &["bad.toml", "step"],
    );
    check_error(
        &[
            "field",
            "query",
            "--checkpoint",
            dir.path().to_str().unwrap(),
            "--object",
            "004_sugar_box",
            "--pairs",
            &pairs,
        ],
        &["field.toml"],
    );
}

/// Trains a tiny tabletop field for the sugar box in `dir/field`; returns the folder.
fn tiny_field(dir: &Path) -> String {
    let config = write(
        dir,
        "tiny.toml",
        "[data]\ntuples_per_object = 100\nseed = 1\n\n[train]\nsteps = 10\nbatch_size = 32\ncheckpoint_every = 10\n\n[train.model]\nencoder_width = 8\ngenerator_width = 16\nfourier_rows = 4\n",
    );
    let field = dir.join("field").to_str().unwrap().to_string();
    ok_json(&[
        "train",
        "--scene",
        "tabletop",
        "--objects",
        "004_sugar_box",
        "--config",
        &config,
        "--out",
        &field,
    ]);
    field
}

#[test]
fn render_field_draws_a_heat_map() {
    let dir = tempfile::tempdir().unwrap();
    let field = tiny_field(dir.path());
    let field = field.as_str();
    let png = dir.path().join("field.png");
    let png = png.to_str().unwrap();
    let args = [
        "render",
        "field",
        "--checkpoint",
        field,
        "--object",
        "004_sugar_box",
        "--goal",
        "0.65,0.15,0.1,0,0,0",
    ];
    ok_json(&[&args[..], &["--slice", "z=0.1", "--cells", "16", "--out", png]].concat());
    assert_eq!(&std::fs::read(png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    check_error(&[&args[..], &["--slice", "w=0.1", "--out", png]].concat(), &["w"]);
    check_error(
        &[&args[..], &["--slice", "z=0.1", "--scene", "cabinet", "--out", png]].concat(),
        &["trained on scene `tabletop`"],
    );
}

/// The program's allocator tuning finds mimalloc's purge-delay option where it expects it.
#[test]
fn mimalloc_retains_freed_memory() {
    assert!(pomnetf_field::alloc::retain_freed_memory());
}
