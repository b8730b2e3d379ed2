use super::*;
use crate::AlwaysReachable;

fn small(seed: u64) -> Dataset {
    let scene = Scene::builtin("tabletop").unwrap();
    let objects =
        vec![Object::builtin("004_sugar_box").unwrap(), Object::builtin("025_mug").unwrap()];
    let cfg = DatasetConfig { tuples_per_object: 700, seed, sampler: PairSamplerConfig::default() };
    generate(&scene, &objects, &AlwaysReachable, &cfg, &crate::progress::Silent)
}

#[test]
fn generation_is_deterministic_and_consistent() {
    let a = small(1);
    assert_eq!(a.len(), 1400);
    assert_eq!(a, small(1));
    assert_ne!(a.starts, small(2).starts);
    assert_eq!(a.object_index.iter().filter(|&&o| o == 1).count(), 700);
    let scene = Scene::builtin("tabletop").unwrap();
    let sugar = Object::builtin("004_sugar_box").unwrap();
    for i in (0..700).step_by(37) {
        let want = crate::speed::speed(&scene, &sugar, &AlwaysReachable, &a.starts[i]);
        assert_eq!(a.at_start[i], want);
    }
    assert!(a.header.valid_start_fraction > 0.0 && a.header.valid_start_fraction < 1.0);
    for s in a.at_start.iter().chain(&a.at_goal) {
        assert!(
            s.speed >= scene.speed.min_speed() - 1e-12 && s.speed <= scene.speed.s_const + 1e-12
        );
    }
}

#[test]
fn write_read_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sub/data.safetensors");
    let a = small(4);
    write(&path, &a).unwrap();
    let b = read(&path).unwrap();
    assert_eq!(a, b);
    // Overwriting leaves no temporary files behind.
    write(&path, &a).unwrap();
    assert_eq!(std::fs::read_dir(path.parent().unwrap()).unwrap().count(), 1);
}

#[test]
fn foreign_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("junk.safetensors");
    std::fs::write(&path, b"not a dataset").unwrap();
    let err = read(&path).unwrap_err().to_string();
    assert!(err.contains("junk.safetensors") && err.contains("safetensors"), "{err}");
    let empty = safetensors::serialize(Vec::<(&str, TensorView<'_>)>::new(), None).unwrap();
    std::fs::write(&path, empty).unwrap();
    let err = read(&path).unwrap_err().to_string();
    assert!(err.contains("not a pomnetf dataset"), "{err}");
}

#[cfg(feature = "parallel")]
#[test]
fn same_bytes_whatever_the_thread_count() {
    let pool = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let one = pool(1).install(|| small(9));
    let three = pool(3).install(|| small(9));
    assert_eq!(one, three);
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.safetensors"), dir.path().join("b.safetensors"));
    write(&a, &one).unwrap();
    write(&b, &three).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

/// IK_r = 1 where y >= 0, 0 elsewhere: half the table out of reach.
struct LeftHalf;

impl crate::Reachability for LeftHalf {
    fn reachability_batch(&self, poses: &[Pose], out: &mut [Real]) {
        for (p, r) in poses.iter().zip(out) {
            *r = if p.y >= 0.0 { 1.0 } else { 0.0 };
        }
    }

    fn identity(&self) -> String {
        "left-half".into()
    }
}

#[test]
fn datasets_record_and_apply_their_reachability() {
    let scene = Scene::builtin("tabletop").unwrap();
    let objects = vec![Object::builtin("004_sugar_box").unwrap()];
    let cfg =
        DatasetConfig { tuples_per_object: 600, seed: 5, sampler: PairSamplerConfig::default() };
    let always = generate(&scene, &objects, &AlwaysReachable, &cfg, &crate::progress::Silent);
    let half = generate(&scene, &objects, &LeftHalf, &cfg, &crate::progress::Silent);
    assert_eq!(always.header.reachability, crate::ALWAYS_REACHABLE);
    assert_eq!(half.header.reachability, "left-half");
    assert_eq!(always.starts, half.starts, "the same pairs, other speeds");
    for (p, s) in half.starts.iter().zip(&half.at_start) {
        if p.y < 0.0 {
            assert_eq!(s.reach, 0.0);
            assert!(!s.is_valid() && s.speed <= scene.speed.min_speed() + 1e-12);
        }
    }
    assert!(half.header.valid_start_fraction < always.header.valid_start_fraction);
    // A file written before reachability was recorded reads as `always`.
    let mut json = serde_json::to_value(&always.header).unwrap();
    json.as_object_mut().unwrap().remove("reachability");
    let old: DatasetHeader = serde_json::from_value(json).unwrap();
    assert_eq!(old.reachability, crate::ALWAYS_REACHABLE);
}

#[test]
fn the_config_checks_its_sampler_under_its_name() {
    let cfg =
        DatasetConfig { tuples_per_object: 10, seed: 1, sampler: PairSamplerConfig::default() };
    assert_eq!(cfg.check(), Ok(()));
    let bad = DatasetConfig {
        sampler: PairSamplerConfig { near_fraction: 1.5, ..PairSamplerConfig::default() },
        ..cfg.clone()
    };
    let err = bad.check().map_err(|e| e.within("data")).unwrap_err();
    assert_eq!(err.path(), "data.sampler.near_fraction");
    let none = DatasetConfig { tuples_per_object: 0, ..cfg };
    assert_eq!(none.check().unwrap_err().path(), "tuples_per_object");
}
