//! The one worker pool of the runs a command makes side by side: a sweep's
//! (algorithm, run) pairs and the 2-D RiverSwim's runs.
//!
//! Workers take jobs in order from one queue, so a job's result never
//! depends on which thread made it or how many there are (each run depends
//! on its seed alone). The first error stops the pool: it requests the
//! given [`Shutdown`], so no new job starts and the runs under way finish
//! their current expert call and stop, and it is the error returned.

use crate::shutdown::Shutdown;
use anyhow::Result;
use std::sync::Mutex;

/// Run `work` on each of `jobs`, `workers` at a time (at least one, at
/// most one per job), until every job is done, `stop` is requested, or a
/// job fails. The results of the jobs made come back in job order.
pub fn run_jobs<J, T, F>(jobs: Vec<J>, workers: usize, stop: &Shutdown, work: F) -> Result<Vec<T>>
where
    J: Send,
    T: Send,
    F: Fn(J) -> Result<T> + Sync,
{
    let workers = workers.clamp(1, jobs.len().max(1));
    let queue = Mutex::new(jobs.into_iter().enumerate());
    let done: Mutex<Vec<(usize, T)>> = Mutex::new(Vec::new());
    let first_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                if stop.is_requested() {
                    return;
                }
                let Some((k, job)) = queue.lock().expect("job queue").next() else {
                    return;
                };
                match work(job) {
                    Ok(t) => done.lock().expect("results").push((k, t)),
                    Err(e) => {
                        first_error.lock().expect("error slot").get_or_insert(e);
                        stop.request();
                        return;
                    }
                }
            });
        }
    });
    if let Some(e) = first_error.into_inner().expect("error slot") {
        return Err(e);
    }
    let mut done = done.into_inner().expect("results");
    done.sort_by_key(|(k, _)| *k);
    Ok(done.into_iter().map(|(_, t)| t).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_job_order_whatever_the_workers() {
        for workers in [1, 2, 5, 40] {
            let got = run_jobs((0..20).collect(), workers, &Shutdown::new(), |k: u64| {
                Ok(k * k)
            })
            .unwrap();
            assert_eq!(got, (0..20).map(|k| k * k).collect::<Vec<_>>(), "{workers}");
        }
    }

    #[test]
    fn the_first_error_stops_the_pool() {
        let stop = Shutdown::new();
        let e = run_jobs((0..100).collect(), 1, &stop, |k: u32| {
            anyhow::ensure!(k != 3, "job {k} failed");
            Ok(k)
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "job 3 failed");
        assert!(stop.is_requested());
    }
}
