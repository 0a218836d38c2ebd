//! A forced teardown (a second Ctrl-C) removes a domain's files only once
//! no thread of the run is inside iceoryx2 (issue 27): before, it removed
//! them twice 50 ms apart, and a thread in the middle of a call could
//! recreate one after the second removal (CI once saw a node's
//! `global_mgmt` segment left in `signals_cli`). Its own test binary: the
//! teardown is for a process about to exit, and refuses every later call.

use orchestrator::transport::process::domain::{enter, force_teardown, RunDomain};
use std::time::{Duration, Instant};

#[test]
fn the_teardown_waits_for_calls_in_progress_and_refuses_new_ones() {
    let dir = tempfile::tempdir().unwrap();
    let ipc = dir.path().join("ipc");
    let domain = RunDomain::create(&ipc).unwrap();
    let root = domain.root().to_path_buf();
    assert!(root.exists());
    // A run's thread in the middle of a call that writes into the domain
    // (as creating a node does) when the teardown begins.
    let (entered_tx, entered_rx) = std::sync::mpsc::channel();
    let late = root.join("written-late");
    let call = std::thread::spawn({
        let late = late.clone();
        move || {
            let in_use = enter().unwrap();
            entered_tx.send(()).unwrap();
            std::thread::sleep(Duration::from_millis(300));
            std::fs::write(&late, b"a file of the domain, written late").unwrap();
            drop(in_use);
        }
    });
    entered_rx.recv().unwrap();
    let t0 = Instant::now();
    force_teardown();
    let took = t0.elapsed();
    call.join().unwrap();
    // Before: removed while the call was in progress, so its file stayed.
    assert!(
        !root.exists(),
        "{} left: {:?}",
        root.display(),
        std::fs::read_dir(&root).map(|d| d.count())
    );
    assert!(!late.exists());
    assert!(took >= Duration::from_millis(250), "did not wait: {took:?}");
    assert!(took < Duration::from_secs(2), "{took:?}");
    // No call begins once the teardown began; nor a new domain.
    let e = enter().unwrap_err();
    assert_eq!(e.kind(), swarm_ppl_shared::ErrorKind::Interrupted);
    assert!(RunDomain::create(&ipc).is_err());
    drop(domain);
}
