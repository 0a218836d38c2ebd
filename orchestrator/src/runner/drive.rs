//! One robot run on a demonstrator: the PPL loop, its records streamed to
//! disk call by call, the summary at the end.

use super::RunRequest;
use crate::demonstrator::WorldDemonstrator;
use crate::results::{Provenance, RunFiles, RunInfo, RunSummary};
use crate::shutdown::Shutdown;
use crate::transport::Agents;
use anyhow::Result;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::ppl::{self, RunResult, RunSpec};
use swarm_ppl_shared::teacher::Teacher;

/// Run `req` on `demo` and write its files, asking `teacher` or, when none
/// is given, the scenario's scripted expert (`[expert]`: ties, noise)
/// under its `expert.protocol`.
pub(super) fn drive<A: Agents>(
    mut demo: WorldDemonstrator<A>,
    req: &RunRequest<'_>,
    shutdown: &Shutdown,
    teacher: Option<&mut Teacher>,
) -> Result<RunSummary> {
    let scenario = &req.loaded.scenario;
    let spec = RunSpec {
        algorithm: req.algorithm,
        params: scenario.learning,
        queries: req.queries,
        seed: req.seed,
        expert: scenario.scripted_expert(),
        protocol: scenario.expert.protocol,
        counting: scenario.expert.counting,
        noise: scenario.expert.noise,
    };
    let mut scripted;
    let teacher = match teacher {
        Some(t) => t,
        None => {
            scripted = Teacher::scripted_noisy(spec.expert, spec.noise, spec.seed, spec.protocol);
            &mut scripted
        }
    };
    let init_calls = req.algorithm.is_ppl().then_some(2);
    let telemetry = crate::telemetry::RunTelemetry::start(
        &req.telemetry,
        &req.dir,
        demo.world(),
        req.queries,
        init_calls,
    )?;
    if let Some(t) = &telemetry {
        let mut hook = t.pose_hook();
        demo.set_step_hook(Box::new(move |step, world| hook.after_step(step, world)));
    }
    let mut info = RunInfo::new(
        req.seed,
        req.algorithm,
        req.queries,
        &scenario.name,
        &req.loaded.text,
        demo.world().robots(),
    )
    .with_provenance(
        serde_json::to_value(scenario)?,
        Provenance::here(req.transport.name(), &req.loaded.overrides),
    );
    info.telemetry = telemetry.as_ref().map(|t| t.run_json());
    info.protocol = spec.protocol;
    let mut files = RunFiles::create(&req.dir, &info)?;
    let started = std::time::Instant::now();
    let mut observer =
        |r: &ppl::CallRecord, shown: &ppl::Archived| -> swarm_ppl_shared::Result<()> {
            log_call(r);
            if let Some(t) = &telemetry {
                t.on_call(r);
            }
            if let Some(progress) = &req.progress {
                progress.call_done();
            }
            files.record(r, shown)?;
            if shutdown.is_requested() {
                return Err(swarm_ppl_shared::Error::interrupted(format!(
                    "interrupted after expert call {}; results so far are in {}",
                    r.call,
                    req.dir.display()
                )));
            }
            Ok(())
        };
    let result = ppl::run_with(&mut demo, &spec, teacher, &mut observer);
    if let (Some(t), Err(_)) = (&telemetry, &result) {
        t.ended(false);
    }
    let result = result?;
    let mut summary = summarize(req, &result, started.elapsed().as_secs_f64());
    summary.noise = teacher.noise_counts();
    summary.questions_per_call = Some(teacher.asked().to_vec());
    if let Some(why) = &result.stopped_early {
        tracing::warn!(
            calls = summary.expert_calls,
            queries = req.queries,
            "run stopped early, its calls so far are kept: {why}"
        );
    }
    let summary = files.finish(summary)?;
    if let Some(t) = &telemetry {
        t.ended(true);
    }
    tracing::info!(
        best = summary.final_best_return,
        wall_s = summary.wall_seconds,
        "run finished"
    );
    Ok(summary)
}

fn log_call(r: &ppl::CallRecord) {
    tracing::info!(
        call = r.call,
        true_return = r.true_return,
        best = r.best_so_far,
        alpha = r.alpha,
        objective = r.fit_objective,
        fit_ms = r.fit_seconds * 1e3,
        pairs = r.pairs,
        "expert call"
    );
    if r.fit_at_pass_limit {
        tracing::warn!(
            call = r.call,
            pairs = r.pairs,
            objective = r.fit_objective,
            "RankSVM refit ran out of passes before its gap certificate; \
             going on with its last iterate (counted in summary.json)"
        );
    }
}

/// The summary of a finished run that took `wall` seconds.
fn summarize(req: &RunRequest<'_>, result: &RunResult, wall: f64) -> RunSummary {
    let last = result.records.last();
    RunSummary {
        schema_version: crate::results::SCHEMA_VERSION,
        algorithm: req.algorithm.into(),
        scenario_name: Some(req.loaded.scenario.name.clone()),
        seed: req.seed,
        expert_calls: result.records.len(),
        expert_calls_to_goal: result
            .archive
            .iter()
            .find(|a| {
                matches!(
                    a.outcome,
                    Outcome::Reach {
                        arrival: Some(_),
                        ..
                    }
                )
            })
            .map(|a| a.call),
        final_best_return: last.map(|r| r.best_so_far),
        bvr_states: last.map_or(0, |r| r.bvr_states),
        robot_steps: last.map_or(0, |r| r.robot_steps),
        robot_steps_per_second: last.map_or(0.0, |r| r.robot_steps as f64) / wall.max(1e-9),
        wall_seconds: wall,
        rank_fits_at_pass_limit: result
            .records
            .iter()
            .filter(|r| r.fit_at_pass_limit)
            .count(),
        stopped_early: result.stopped_early.clone(),
        noise: None,               // the teacher's, filled by `drive`
        questions_per_call: None,  // the teacher's, filled by `drive`
        files: Default::default(), // filled by `RunFiles::finish`
    }
}
