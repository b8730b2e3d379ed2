use super::*;

#[test]
fn in_parallel_gives_every_index_once_in_order_and_names_the_failing_one() {
    let square = |_: &(), i: usize| -> anyhow::Result<usize> { Ok(i * i) };
    let init = || Ok(());
    let one = in_parallel(50, 1, init, square).unwrap();
    assert_eq!(one, (0..50).map(|i| i * i).collect::<Vec<_>>());
    for threads in [2, 4, 100] {
        assert_eq!(in_parallel(50, threads, init, square).unwrap(), one, "{threads} threads");
    }
    assert!(in_parallel(0, 4, init, square).unwrap().is_empty());
    // Each thread builds its own state (a planner need not be shared).
    let built = std::sync::atomic::AtomicUsize::new(0);
    let count = || {
        built.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Ok(std::thread::current().id())
    };
    let own = |id: &std::thread::ThreadId, _| Ok(*id == std::thread::current().id());
    assert!(in_parallel(20, 3, count, own).unwrap().into_iter().all(|same| same));
    assert!(built.load(std::sync::atomic::Ordering::Relaxed) <= 3);
    let err = in_parallel(
        30,
        2,
        init,
        |_, i| {
            if i == 17 { anyhow::bail!("broken input") } else { Ok(i) }
        },
    )
    .unwrap_err();
    assert!(format!("{err:#}").contains("case 17: broken input"), "{err:#}");
}
