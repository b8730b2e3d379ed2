use super::*;

#[test]
fn the_table_plans_with_the_grasps_as_stored() {
    // A run that samples the grasps plans with the bits every later run and replay reads
    // (the sampler's own grasps differ from the file's in the last bits of some quaternions).
    let dir = tempfile::tempdir().unwrap();
    for name in ["061_foam_brick", "004_sugar_box"] {
        let object = Object::builtin(name).unwrap();
        let sampled = table_grasps(dir.path(), &object).unwrap();
        assert!(!sampled.is_empty());
        assert_eq!(sampled, stored_grasps(dir.path(), &object).unwrap(), "{name}");
        assert_eq!(sampled, table_grasps(dir.path(), &object).unwrap(), "{name}, reused");
    }
}
