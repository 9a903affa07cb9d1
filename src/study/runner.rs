//! Runs a list of study runs on a rayon pool of `threads` workers and appends each finished
//! run's record as it comes in.
//!
//! Workers take run indices from a shared counter in the order given (so an interrupted study
//! has finished roughly a prefix of its runs) and send outcomes to the calling thread, which
//! alone writes the records file and the progress. Setting `stop` (Ctrl-C, SIGTERM) makes the
//! workers take no new run; runs in flight finish and are recorded.

use crate::error::{Error, Result};
use crate::mission::landscape::LandscapeSetup;
use crate::mission::{run_monitor, MonitorConfig, MonitorOutcome};
use crate::scenario::Scenario;
use crate::study::manifest::ModelCheck;
use crate::study::plan::{RunSpec, StudyPlan};
use crate::study::progress::Progress;
use crate::study::records::{RecordWriter, RunRecord};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

/// What an execution did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Execution {
    /// Runs finished and recorded now.
    pub finished: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// Stopped early by `stop`.
    pub interrupted: bool,
}

/// What every run of a study burns on: the scenario, and a landscape (`study --landscape`)
/// in place of its fields.
#[derive(Clone, Copy)]
pub struct StudyGround<'a> {
    pub scenario: &'a Scenario,
    pub landscape: Option<&'a Arc<LandscapeSetup>>,
}

/// The monitoring configuration of one run.
pub fn monitor_config(plan: &StudyPlan, ground: StudyGround, spec: &RunSpec) -> MonitorConfig {
    let scenario = ground.scenario;
    MonitorConfig {
        scenario: scenario.clone(),
        uavs: spec.uavs,
        historical: spec.historical,
        seed: spec.seed,
        minutes: plan.minutes,
        planner: spec.planner.planner,
        ensemble: match ground.landscape {
            Some(l) => spec.planner.ensemble().map(|e| e.on_landscape(None, l.local_ros_log_std)),
            None => spec.planner.ensemble(),
        },
        landscape: ground.landscape.cloned(),
    }
}

/// The model check of a study: run 0 of the grid, shortened to at most
/// [`MODEL_CHECK_MINUTES`](crate::study::manifest::MODEL_CHECK_MINUTES).
pub fn model_check(plan: &StudyPlan, ground: StudyGround) -> Result<ModelCheck> {
    let spec = plan.run(0);
    let mut cfg = monitor_config(plan, ground, &spec);
    cfg.minutes = plan.minutes.min(crate::study::manifest::MODEL_CHECK_MINUTES);
    let check = |cfg: &MonitorConfig, index: usize| {
        run_monitor(cfg).map_err(|e| match e {
            // an unreadable or invalid input stays an input error (exit 2), naming the input
            Error::Runtime(_) => {
                Error::Runtime(format!("model check run (run {index}, {} min) failed: {e}", cfg.minutes))
            }
            other => other,
        })
    };
    let o = check(&cfg, 0)?;
    // and the first run of the first arm with an ensemble, whose SWE run 0 may not have
    let first_ensemble = (0..plan.total_runs()).find(|&i| plan.run(i).planner.ensemble().is_some());
    let e_swe = match first_ensemble {
        None => None,
        Some(0) => o.swe.as_ref().map(|w| w.e_swe_m),
        Some(i) => {
            let mut c = monitor_config(plan, ground, &plan.run(i));
            c.minutes = cfg.minutes;
            check(&c, i)?.swe.map(|w| w.e_swe_m)
        }
    };
    Ok(ModelCheck::from_values(cfg.minutes, [o.e_sws_m, o.e_swh_m, o.e_mwu_m]).with_swe(e_swe))
}

/// Run `todo` (run indices of `plan`) with `threads` workers; append records to `writer`.
/// The first failing run stops the rest (in-flight runs are still recorded) and is returned as
/// an error naming its index and seed.
pub fn execute(
    plan: &StudyPlan,
    ground: StudyGround,
    todo: &[usize],
    threads: usize,
    writer: &mut RecordWriter,
    progress: &mut Progress,
    stop: &AtomicBool,
) -> Result<Execution> {
    let start = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .thread_name(|i| format!("firefront-study-{i}"))
        .build()
        .map_err(|e| Error::Runtime(format!("cannot start {threads} worker threads: {e}")))?;
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(RunSpec, Result<MonitorOutcome>)>();
    let mut finished = 0;
    let mut first_error: Option<Error> = None;
    std::thread::scope(|scope| {
        let (next, failed) = (&next, &failed);
        scope.spawn(move || {
            pool.broadcast(|_| loop {
                if stop.load(Ordering::SeqCst) || failed.load(Ordering::SeqCst) {
                    break;
                }
                let j = next.fetch_add(1, Ordering::SeqCst);
                let Some(&index) = todo.get(j) else { break };
                let spec = plan.run(index);
                let cfg = monitor_config(plan, ground, &spec);
                let out =
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_monitor(&cfg))).unwrap_or_else(|p| {
                        let msg = p
                            .downcast_ref::<&str>()
                            .map(|s| s.to_string())
                            .or_else(|| p.downcast_ref::<String>().cloned())
                            .unwrap_or_else(|| "panic".into());
                        Err(Error::Runtime(format!("panicked: {msg}")))
                    });
                if tx.send((spec, out)).is_err() {
                    break;
                }
            });
            drop(tx);
        });
        for (spec, out) in rx {
            let rec = out.and_then(|o| RunRecord::new(&spec, &o).map_err(Error::Runtime));
            let res = rec.and_then(|r| writer.append(&r));
            match res {
                Ok(()) => {
                    finished += 1;
                    progress.inc();
                }
                Err(e) => {
                    failed.store(true, Ordering::SeqCst);
                    if first_error.is_none() {
                        first_error = Some(match e {
                            Error::Runtime(m) => Error::Runtime(format!(
                                "run {} (seed {}, historical {}, {} UAVs, planner {}) failed: {m}",
                                spec.index,
                                spec.seed,
                                spec.historical.letter(),
                                spec.uavs,
                                spec.planner.name()
                            )),
                            other => other,
                        });
                    }
                }
            }
        }
    });
    progress.finish();
    if let Some(e) = first_error {
        return Err(e);
    }
    Ok(Execution { finished, wall_s: start.elapsed().as_secs_f64(), interrupted: finished < todo.len() })
}
