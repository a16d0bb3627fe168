//! Work sharing for the figures' sweeps: every sweep runs its points on a few threads that each
//! take the next point not yet started, and puts the results back in the order of the points, so
//! what a figure writes does not depend on the number of threads or on which thread ran which
//! point (a run pinned to one core writes the same files as a run on many).

use std::sync::atomic::{AtomicUsize, Ordering};

/// Threads per sweep: the available cores, at most 8.
pub fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).min(8)
}

/// `f` of every item, computed on [`threads`] threads, in the order of `items`.
///
/// The items are started in decreasing `cost` (ties in the given order), so that the longest
/// ones do not come last and leave one thread alone at the end. The first error in item order
/// is returned, as a loop over the items in turn would.
pub fn map<T, R>(
    items: &[T],
    cost: impl Fn(&T) -> f64,
    f: impl Fn(&T) -> Result<R, String> + Sync,
) -> Result<Vec<R>, String>
where
    T: Sync,
    R: Send,
{
    let mut order: Vec<usize> = (0..items.len()).collect();
    let costs: Vec<f64> = items.iter().map(cost).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]));
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<Result<R, String>>> = (0..items.len()).map(|_| None).collect();
    let workers = threads().min(items.len()).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    while let Some(&i) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                        done.push((i, f(&items[i])));
                    }
                    done
                })
            })
            .collect();
        for h in handles {
            for (i, r) in h.join().map_err(|_| "a simulation thread panicked".to_string())? {
                slots[i] = Some(r);
            }
        }
        Ok::<(), String>(())
    })?;
    slots.into_iter().map(|r| r.ok_or_else(|| "a point was not simulated".to_string())?).collect()
}
