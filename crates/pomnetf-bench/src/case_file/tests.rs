use pomnetf_kinematics::grasp::{GraspConfig, Gripper};

use super::*;
use crate::profile::Profile;

#[test]
fn cases_are_stored_reused_and_redrawn_when_their_inputs_change() {
    let dir = std::env::temp_dir().join(format!("pomnetf-cases-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let mut profile = Profile::resolve("smoke").unwrap();
    profile.cases.per_scene = 4;
    let settings = profile.cases.clone();
    let scene = Scene::builtin("tabletop").unwrap();
    let seen = vec![Object::builtin("061_foam_brick").unwrap()];
    let unseen = vec![Object::builtin("004_sugar_box").unwrap()];
    let reach = pomnetf_geometry::AlwaysReachable;
    let robot = Robot::panda();
    let grasps: Vec<Vec<Grasp>> = seen
        .iter()
        .chain(&unseen)
        .map(|o| {
            pomnetf_kinematics::grasp::sample_grasps_seeded(
                o,
                &Gripper::panda(),
                &GraspConfig::default(),
                0,
            )
        })
        .collect();
    let case_file = |settings: &CaseSettings| {
        case_file(settings, &dir, &scene, &robot, &seen, &unseen, &grasps, &reach).unwrap()
    };
    let a = case_file(&settings);
    assert_eq!(a.queries.len(), 4);
    // The arm holds the object at every end (checked with its own seed here).
    assert!(a.held_ends.starts_with("hold robot=panda"), "{}", a.held_ends);
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for q in &a.queries {
        let (o, g) = (seen.iter().chain(&unseen).nth(q.object).unwrap(), &grasps[q.object]);
        for p in [q.start, q.goal] {
            let held = hold_at(&scene, o, &robot, g, &p, &HoldConfig::default(), &mut rng);
            assert!(held.is_some(), "{p:?}");
        }
    }
    assert_eq!(a.queries.iter().filter(|q| !a.objects[q.object].seen).count(), 1);
    let path = dir.join("cases/tabletop.json");
    let written = std::fs::metadata(&path).unwrap().modified().unwrap();
    assert_eq!(case_file(&settings), a);
    assert_eq!(std::fs::metadata(&path).unwrap().modified().unwrap(), written, "reused");
    let mut other = settings.clone();
    other.seed += 1;
    let b = case_file(&other);
    assert_ne!(a.queries, b.queries, "another seed draws other cases");
    let mut unchecked = settings.clone();
    unchecked.held_ends = false;
    let c = case_file(&unchecked);
    assert_eq!(c.held_ends, "not checked");
    assert_eq!(case_file(&settings), a, "redrawn the same with the check back on");
    // A stored case whose end is not a stable rest (lifted 1 cm off the table) is refused,
    // naming the file and the end.
    let mut tampered = a.clone();
    tampered.queries[1].goal.z += 0.01;
    std::fs::write(&path, serde_json::to_string(&tampered).unwrap()).unwrap();
    let err = super::case_file(&settings, &dir, &scene, &robot, &seen, &unseen, &grasps, &reach)
        .unwrap_err()
        .to_string();
    assert!(err.contains("tabletop.json") && err.contains("queries[1].goal"), "{err}");
    assert!(err.contains("not a stable rest"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
