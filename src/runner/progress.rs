//! Progress of a sweep: a bar on a terminal, one plain line per run otherwise (CI, nohup).

use crate::store::StoredRun;

/// What the progress shows of a finished run.
pub struct Done {
    id: String,
    outcome: String,
    failed: bool,
    wall_seconds: f64,
}

impl Done {
    pub fn of(r: &StoredRun) -> Self {
        let res = r.results();
        Done {
            id: r.id.clone(),
            failed: res.failed(),
            outcome: res.outcome,
            wall_seconds: res.wall_seconds,
        }
    }
}
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

pub struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
    total: usize,
    done: AtomicUsize,
    failures: AtomicUsize,
    start: Instant,
}

impl Progress {
    pub fn new(total: usize, reused: usize, quiet: bool) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (!quiet && terminal).then(|| {
            let bar = ProgressBar::new(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} runs  {elapsed_precise} elapsed, ETA {eta}  {msg}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar.set_position(reused as u64);
            bar.set_message("failures: 0");
            bar
        });
        if !quiet && !terminal && reused > 0 {
            eprintln!(
                "{reused} of {total} runs already stored; computing the other {}",
                total - reused
            );
        }
        Progress {
            bar,
            plain: !quiet && !terminal,
            total,
            done: AtomicUsize::new(reused),
            failures: AtomicUsize::new(0),
            start: Instant::now(),
        }
    }

    pub fn finished(&self, r: &Done) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        let outcome = &r.outcome;
        let failed = r.failed;
        let failures = self
            .failures
            .fetch_add(usize::from(failed), Ordering::Relaxed)
            + usize::from(failed);
        if let Some(bar) = &self.bar {
            bar.set_position(done as u64);
            bar.set_message(format!("failures: {failures}"));
        } else if self.plain {
            let wall = r.wall_seconds;
            eprintln!(
                "[{done}/{}] {} {outcome} in {wall:.2} s ({:.0} s elapsed, {failures} failures)",
                self.total,
                r.id,
                self.start.elapsed().as_secs_f64()
            );
        }
    }

    pub fn close(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }
}
