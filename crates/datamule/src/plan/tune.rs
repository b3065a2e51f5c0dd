//! The improved preset's last step per robot: delays for speed. A robot's arrival time fixes the
//! phase at each circle, hence the zone of the transfer there, and the upload at the end node
//! (everything the robot carries) is the largest transfer of all. One more waiting loop on a
//! late circle, or an S-jog on a late leg, shifts that phase; the one that makes the robot
//! finish earliest is kept, a few rounds, never before the robot's last top-priority read.

use datamule_aco_dynamic::{SubPath, SubPathProblem};
use datamule_geometry::{MAX_JOG_TURN, jog_extra};
use datamule_team::Delays;

use crate::Scenario;
use crate::plan::buffers::JogRoom;
use crate::plan::separation::delayed;
use crate::preset::{JOG_STEP, TUNE_CIRCLES, TUNE_ROUNDS};

/// Every sub-path (of `problems`, in order) made to finish as early as [`finish_sooner`]
/// finds, each after its last top-priority read; in parallel.
pub(crate) fn finish_all_sooner(
    scenario: &Scenario,
    problems: &[SubPathProblem],
    sub_paths: Vec<SubPath>,
    room: JogRoom<'_>,
) -> Vec<SubPath> {
    use rayon::prelude::*;
    sub_paths
        .into_par_iter()
        .zip(problems)
        .map(|(sub_path, problem)| {
            let free_from = after_top_priority(scenario, problem);
            finish_sooner(problem, sub_path, room, free_from)
        })
        .collect()
}

/// The first circle of `problem` (0 the start, `i` its `i`-th sensor) at or after its last
/// top-priority sensor: delays there read no top-priority node later.
fn after_top_priority(scenario: &Scenario, problem: &SubPathProblem) -> usize {
    let top = scenario.top_priority();
    problem
        .stops
        .iter()
        .rposition(|stop| {
            scenario
                .sensor_by_id(&stop.id)
                .is_some_and(|(_, sensor)| Some(sensor.priority) == top)
        })
        .map_or(0, |stop| stop + 1)
}

/// `sub_path` with the waiting loops and jogs (on circles and legs from `free_from` on) that
/// make it finish earliest, found greedily; `sub_path` itself when none helps.
pub(crate) fn finish_sooner(
    problem: &SubPathProblem,
    sub_path: SubPath,
    room: JogRoom<'_>,
    free_from: usize,
) -> SubPath {
    let circles = sub_path.legs.len();
    let longest = jog_extra(room.radius, MAX_JOG_TURN);
    let steps = (longest / JOG_STEP).floor() as usize;
    let mut delays = Delays::none(circles);
    let mut best: Option<SubPath> = None;
    for _ in 0..TUNE_ROUNDS {
        let finish = best.as_ref().unwrap_or(&sub_path).t_full;
        let late = (free_from..circles).rev().take(TUNE_CIRCLES);
        let waits = late.clone().map(|circle| {
            let mut trial = delays.clone();
            trial.waits[circle] += 1;
            trial
        });
        let jogs = late.flat_map(|leg| {
            let delays = &delays;
            (1..=steps).map(move |step| {
                let mut trial = delays.clone();
                trial.jogs[leg] = step as f64 * JOG_STEP;
                trial
            })
        });
        let mut round: Option<(Delays, SubPath)> = None;
        for trial in waits.chain(jogs) {
            let Ok(timed) = delayed(problem, &sub_path, &trial, room) else {
                continue;
            };
            let bar = round.as_ref().map_or(finish, |(_, s)| s.t_full);
            if timed.t_full < bar - 1e-9 {
                round = Some((trial, timed));
            }
        }
        match round {
            Some((trial, timed)) => {
                delays = trial;
                best = Some(timed);
            }
            None => break,
        }
    }
    best.unwrap_or(sub_path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::dynamic_params;
    use crate::problem::team_problem;
    use crate::{PAPER_SCENARIO, PlanOptions, Preset, plan};
    use datamule_aco_dynamic::plan_sub_path;
    use datamule_geometry::Path;

    #[test]
    fn delays_for_speed_only_ever_finish_sooner_and_keep_the_top_priority_reads() {
        // The paper preset's k = 3 routes on the embedded scenario, planned without delays:
        // one robot uploads in zone 2, where a delay reaches zone 1.
        let scenario = Scenario::from_ron_str(PAPER_SCENARIO).expect("valid");
        let k = 3;
        let planned = plan(&scenario, &PlanOptions::new(k).preset(Preset::Paper)).expect("plans");
        let team = team_problem(&scenario, k);
        let room = JogRoom::new(&scenario, team.hulls.index());
        let boundary = room.boundary;
        let mut helped = 0;
        for agent in &planned.agents {
            let mut route = vec![agent.agent];
            route.extend(
                agent
                    .sequence
                    .iter()
                    .map(|id| k + scenario.sensor_by_id(id).expect("known").0),
            );
            route.push(team.len() - 1);
            let problem = team.sub_path(&route);
            let params = dynamic_params(&scenario, Preset::Paper, 1, team.len());
            let sub_path = plan_sub_path(&problem, team.hulls, &params).expect("plans");
            let free_from = after_top_priority(&scenario, &problem);
            let sooner = finish_sooner(&problem, sub_path.clone(), room, free_from);
            assert!(sooner.t_full <= sub_path.t_full);
            for (before, after) in sub_path.visits.iter().zip(&sooner.visits).take(free_from) {
                assert_eq!(before.arrival_time, after.arrival_time, "{}", before.id);
            }
            let path = Path::new(sooner.segments.iter().map(|t| t.segment).collect());
            assert!(path.max_position_gap() < 1e-6 && path.max_heading_gap() < 1e-6);
            assert!(path.segments.iter().all(|s| team.hulls.index().is_clear(s)));
            let inside = |s: &datamule_geometry::Segment| {
                boundary.is_none_or(|field| field.excursion(s) <= 1e-9)
            };
            assert!(path.segments.iter().all(inside));
            if sooner.t_full < sub_path.t_full - 1.0 {
                helped += 1;
                assert!(sooner.end_visit.zone < sub_path.end_visit.zone);
            }
        }
        assert!(helped >= 1, "no robot finished sooner");
    }
}
