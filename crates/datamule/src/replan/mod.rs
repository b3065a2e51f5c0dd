//! Replanning from where the team is (issue 25): a plan, a replan time `T` and what happened (a
//! robot lost, a robot late, sensor nodes added or removed) in; a plan that keeps every robot's
//! executed prefix up to `T` and continues each surviving robot from its pose at `T` out.
//!
//! How, in three steps:
//! 1. `state`: each robot's pose at `T` (at `T - late` on its timetable for a late robot), the
//!    downloads it has completed, the one under way and the bytes it carries.
//! 2. The continuation is a plan of its own, made by [`crate::plan()`] on a scenario at time `T`:
//!    the nodes still to read at their positions at `T`, and per surviving robot a start circle
//!    through its pose: the circle it is on (start or visit circle, with the bytes still to
//!    read there), or else a minimum-radius circle tangent to its heading (left, then right,
//!    the first that validation accepts). What a robot carries is uploaded with the rest.
//! 3. `splice`: prefix and continuation joined (the continuation's times moved by `T`), the
//!    lost robots and their data recorded, the metrics measured anew.
//!
//! Robots whose upload has begun by `T` keep their plans. The plan's scenario is the original
//! one with the added nodes (their `initial_angle` is at mission time 0, like every node's)
//! and without the removed ones.
//!
//! ```
//! use datamule::replan::{Events, replan};
//! let scenario = datamule::Scenario::from_ron_str(datamule::PAPER_SCENARIO)?;
//! let plan = datamule::plan(&scenario, &datamule::PlanOptions::new(3).seed(scenario.seed()))?;
//! let events = Events::at(60.0).lose(1);
//! let replanned = replan(&plan, &events, datamule::Preset::Paper)?;
//! let info = replanned.replan.as_ref().expect("a replanned plan says so");
//! assert_eq!((replanned.agents.len(), info.lost.len(), info.lost[0].agent), (2, 1, 1));
//! // Robot 2 read its first nodes before it was lost: their data is reported, not claimed.
//! assert!(info.lost[0].lost_data.iter().any(|lost| lost.complete));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod events;
mod splice;
pub(crate) mod state;
mod status;

use std::collections::BTreeSet;

use datamule_format::{
    CircleSpec, PlanFile, Preset, RotationSpec, ScenarioFile, SegmentRecord, SensorSpec, StartSpec,
};
use datamule_geometry::normalize_angle;
use datamule_timing::NodeMotion;
use glam::DVec2;

use crate::plan::PlanOptions;
use crate::scenario::Scenario;
pub use error::ReplanError;
pub use events::Events;
use state::{AgentState, Doing, Replanned, StartKind, agent_state};

/// Replans `plan` at `events.at` with `preset` (see the module docs).
///
/// # Errors
/// [`ReplanError`], naming the robot, node or time at fault.
pub fn replan(plan: &PlanFile, events: &Events, preset: Preset) -> Result<PlanFile, ReplanError> {
    if let Some(done) = &plan.replan {
        return Err(ReplanError::AlreadyReplanned { at: done.at });
    }
    if plan.timing.is_some() {
        return Err(ReplanError::WithTimeBuffers);
    }
    let at = events.at;
    let full_time = plan.metrics.full_time;
    if !(at.is_finite() && at > 0.0 && at < full_time) {
        return Err(ReplanError::AtOutsideMission { at, full_time });
    }
    let k = plan.agents.len();
    let late = lateness(events, k)?;
    let original = Scenario::from_file_model(plan.scenario.clone())?;
    // A robot with no clear turning circle at `at` keeps to its plan a little longer: the
    // survivors resume together at the first of these times at which every one has a circle.
    // The continuation keeps its own robots apart, not those that keep their plans: a joined
    // plan whose robots come too close is tried again a step later too, and the first one
    // kept if no later one does better.
    let required = plan.scenario.robot.min_separation;
    let too_close = |joined: &PlanFile| {
        joined
            .metrics
            .min_separation
            .is_some_and(|closest| closest < required)
    };
    let mut resume = at;
    let mut first_close = None;
    loop {
        let more = resume + RESUME_STEP <= at + RESUME_LIMIT && resume + RESUME_STEP < full_time;
        match replan_from(plan, &original, events, &late, preset, resume) {
            Err(ReplanError::NoTurningCircle { .. }) if more => {}
            Ok(joined) if too_close(&joined) && more => {
                first_close.get_or_insert(joined);
            }
            Ok(joined) if too_close(&joined) => return Ok(first_close.unwrap_or(joined)),
            Err(error) => return first_close.ok_or(error),
            result => return result,
        }
        resume += RESUME_STEP;
    }
}

/// How much later than the replan time the survivors may resume, seconds, and in what steps.
const RESUME_LIMIT: f64 = 10.0;
/// See [`RESUME_LIMIT`].
const RESUME_STEP: f64 = 0.5;

/// [`replan`] with the survivors resuming at `resume` (the lost robots stop at `events.at`).
fn replan_from(
    plan: &PlanFile,
    original: &Scenario,
    events: &Events,
    late: &[f64],
    preset: Preset,
    resume: f64,
) -> Result<PlanFile, ReplanError> {
    let lost: BTreeSet<usize> = events.lost.iter().copied().collect();
    let mut states: Vec<AgentState> = plan
        .agents
        .iter()
        .enumerate()
        .map(|(agent, agent_plan)| {
            let time = if lost.contains(&agent) {
                events.at
            } else {
                resume
            };
            agent_state(agent_plan, time - late[agent])
        })
        .collect();
    status::apply_status(plan, &mut states, &events.status)?;

    // The nodes read, or being read, by the survivors, and those the lost robots read.
    let mut taken = BTreeSet::new();
    for (agent, state) in states.iter().enumerate() {
        let visits = &plan.agents[agent].visits;
        taken.extend(state.read.iter().map(|&v| visits[v].node.clone()));
        if lost.contains(&agent) {
            continue;
        }
        if let Doing::Visit { visit, .. } = state.doing {
            taken.insert(visits[visit].node.clone());
        }
        if state.doing == Doing::Uploading {
            // It keeps its plan: its remaining nodes stay its own.
            taken.extend(visits.iter().map(|v| v.node.clone()));
        }
    }
    let model = changed_scenario(&plan.scenario, events, &taken)?;
    let scenario = Scenario::from_file_model(model.clone())?;
    let mut keeping: BTreeSet<usize> = (0..plan.agents.len())
        .filter(|&agent| !lost.contains(&agent) && states[agent].doing == Doing::Uploading)
        .collect();
    // Every replanned robot needs a node: with fewer nodes left than robots, the on-time
    // robots with the fewest nodes left keep their plans (and those nodes).
    loop {
        let unread = model
            .sensors
            .iter()
            .filter(|s| !taken.contains(&s.circle.id))
            .count();
        let candidates: Vec<usize> = (0..plan.agents.len())
            .filter(|agent| !lost.contains(agent) && !keeping.contains(agent))
            .collect();
        if unread >= candidates.len() {
            break;
        }
        let remaining = |agent: usize| {
            plan.agents[agent]
                .visits
                .iter()
                .filter(|v| !taken.contains(&v.node))
                .count()
        };
        let Some(&keeper) = candidates
            .iter()
            .filter(|&&agent| late[agent] == 0.0)
            .min_by_key(|&&agent| (remaining(agent), agent))
        else {
            return Err(ReplanError::NothingLeftForLate {
                robot: candidates[0] + 1,
            });
        };
        keeping.insert(keeper);
        taken.extend(plan.agents[keeper].visits.iter().map(|v| v.node.clone()));
    }
    let unread: Vec<&SensorSpec> = model
        .sensors
        .iter()
        .filter(|s| !taken.contains(&s.circle.id))
        .collect();
    let later = scenario_at(&model, &scenario, &unread, resume);

    // The survivors that are replanned, each with its start circle at `resume`.
    let mut replanned = Vec::new();
    for (agent, state) in states.iter().enumerate() {
        if lost.contains(&agent) || keeping.contains(&agent) {
            continue;
        }
        let (start, kind) = start_circle(plan, original, &later, agent, state, resume)?;
        replanned.push(Replanned {
            agent,
            state: state.clone(),
            start,
            kind,
        });
    }
    if replanned.is_empty() && !unread.is_empty() {
        return Err(ReplanError::NoRobotLeft {
            nodes: unread.len(),
            first: unread[0].circle.id.clone(),
        });
    }
    let continuation = if replanned.is_empty() {
        None
    } else {
        Some(plan_continuation(later, &replanned, plan, preset, resume)?)
    };
    Ok(splice::splice(
        plan,
        &scenario,
        &states,
        &replanned,
        continuation.as_ref(),
        events,
        resume,
    ))
}

/// Each robot's lateness (0 when on time), after checking the robot numbers.
fn lateness(events: &Events, k: usize) -> Result<Vec<f64>, ReplanError> {
    let mut late = vec![0.0; k];
    let mut named = BTreeSet::new();
    let robots = events
        .lost
        .iter()
        .copied()
        .chain(events.late.iter().map(|&(agent, _)| agent));
    for agent in robots {
        if agent >= k {
            return Err(ReplanError::NoSuchRobot {
                robot: agent + 1,
                k,
            });
        }
        if !named.insert(agent) {
            return Err(ReplanError::RobotTwice { robot: agent + 1 });
        }
    }
    for &(agent, seconds) in &events.late {
        if !(seconds.is_finite() && (0.0..=events.at).contains(&seconds)) {
            return Err(ReplanError::BadLateness {
                robot: agent + 1,
                seconds,
                at: events.at,
            });
        }
        late[agent] = seconds;
    }
    Ok(late)
}

/// The plan's scenario with the added nodes and without the removed ones (which must be unread).
fn changed_scenario(
    original: &ScenarioFile,
    events: &Events,
    taken: &BTreeSet<String>,
) -> Result<ScenarioFile, ReplanError> {
    let mut model = original.clone();
    for id in &events.removed {
        if !model.sensors.iter().any(|s| &s.circle.id == id) {
            return Err(ReplanError::BadRemoval {
                id: id.clone(),
                reason: "no such sensor node in the plan's scenario",
            });
        }
        if taken.contains(id) {
            return Err(ReplanError::BadRemoval {
                id: id.clone(),
                reason: "the node was read (or is being read) by the replan time",
            });
        }
    }
    model
        .sensors
        .retain(|s| !events.removed.contains(&s.circle.id));
    model.sensors.extend(events.added.iter().cloned());
    Ok(model)
}

/// The start circle of a replanned robot at `at`, as a scenario start node.
fn start_circle(
    plan: &PlanFile,
    original: &Scenario,
    later: &ScenarioFile,
    agent: usize,
    state: &AgentState,
    at: f64,
) -> Result<(StartSpec, StartKind), ReplanError> {
    let speed = original.robot().speed;
    let pose = state.pose;
    let angle_of = |center: [f64; 2]| {
        let offset = pose.position - DVec2::from_array(center);
        normalize_angle(offset.y.atan2(offset.x))
    };
    let start_id = plan.agents[agent].start.clone();
    let mut candidates = Vec::new();
    match state.doing {
        Doing::Start { remaining } => {
            let spec = &plan.scenario.agents[agent];
            let node = &original.starts()[agent];
            let node_angle = NodeMotion::new(node.circle, node.node_angle, speed)
                .and_then(|motion| motion.angle_at(at))
                .unwrap_or(node.node_angle);
            let circle = CircleSpec {
                angle: angle_of(spec.circle.center),
                ..spec.circle.clone()
            };
            candidates.push((
                StartSpec {
                    circle,
                    data: remaining,
                    initial_angle: (remaining > 0.0).then_some(node_angle),
                },
                StartKind::StartCircle,
            ));
        }
        Doing::Visit { visit, remaining } => {
            let id = &plan.agents[agent].visits[visit].node;
            if let Some((index, sensor)) = original.sensor_by_id(id) {
                let spec = &plan.scenario.sensors[index];
                let node_angle = sensor.motion.angle_at(at).unwrap_or(spec.circle.angle);
                let reading = remaining > 0.0;
                candidates.push((
                    StartSpec {
                        circle: CircleSpec {
                            id: if reading {
                                id.clone()
                            } else {
                                start_id.clone()
                            },
                            angle: angle_of(spec.circle.center),
                            ..spec.circle.clone()
                        },
                        data: remaining,
                        initial_angle: reading.then_some(node_angle),
                    },
                    StartKind::Visit { visit },
                ));
            }
        }
        Doing::Driving | Doing::Uploading => {}
    }
    // Minimum-radius circles tangent to the heading: left (counter-clockwise), then right.
    let r_min = original.r_min();
    let left = DVec2::from_angle(pose.heading).perp();
    // The arc the robot is on: a tangent circle that is that arc's own circle would continue a
    // stay it is leaving (a late robot's download under way is read again in full later).
    let on_arc = match plan.agents[agent].segments.get(state.segment) {
        Some(&SegmentRecord::Arc { center, radius, .. }) => {
            Some((DVec2::from_array(center), radius))
        }
        _ => None,
    };
    for (side, rotation) in [
        (1.0, RotationSpec::CounterClockwise),
        (-1.0, RotationSpec::Clockwise),
    ] {
        let center = (pose.position + side * r_min * left).to_array();
        let same_circle = on_arc.is_some_and(|(arc_center, radius)| {
            let scale = 1e-6 * radius.max(1.0);
            (arc_center - DVec2::from_array(center)).length() < scale
                && (radius - r_min).abs() < scale
        });
        if same_circle && matches!(state.doing, Doing::Driving) {
            continue;
        }
        candidates.push((
            StartSpec {
                circle: CircleSpec {
                    id: start_id.clone(),
                    center,
                    radius: r_min,
                    rotation,
                    angle: angle_of(center),
                },
                data: 0.0,
                initial_angle: None,
            },
            StartKind::Turn,
        ));
    }
    for (start, kind) in candidates {
        let mut alone = later.clone();
        alone.agents = vec![start.clone()];
        if Scenario::from_file_model(alone).is_ok() {
            return Ok((start, kind));
        }
    }
    Err(ReplanError::NoTurningCircle {
        robot: agent + 1,
        x: pose.position.x,
        y: pose.position.y,
        at,
    })
}

/// The scenario at time `at`: the unread nodes and the end nodes at their positions then (the
/// start nodes are the replanned robots', set by the caller).
fn scenario_at(
    model: &ScenarioFile,
    scenario: &Scenario,
    unread: &[&SensorSpec],
    at: f64,
) -> ScenarioFile {
    let mut later = model.clone();
    later.sensors = unread
        .iter()
        .map(|spec| {
            let mut moved = (*spec).clone();
            if let Some((_, sensor)) = scenario.sensor_by_id(&spec.circle.id) {
                moved.circle.angle = sensor.motion.angle_at(at).unwrap_or(spec.circle.angle);
            }
            moved
        })
        .collect();
    for (end, node) in later.end_nodes.iter_mut().zip(scenario.end_nodes()) {
        end.circle.angle = node.motion.angle_at(at).unwrap_or(end.circle.angle);
    }
    later
}

/// The continuation: `later` with the replanned robots on their start circles, planned with
/// `preset` from time 0 (= `at`).
fn plan_continuation(
    mut later: ScenarioFile,
    replanned: &[Replanned],
    plan: &PlanFile,
    preset: Preset,
    at: f64,
) -> Result<PlanFile, ReplanError> {
    later.agents = replanned.iter().map(|r| r.start.clone()).collect();
    let mut continuation = Scenario::from_file_model(later)?;
    for (index, robot) in replanned.iter().enumerate() {
        continuation.set_carried(index, robot.state.carried);
    }
    let options = PlanOptions::new(replanned.len())
        .seed(plan.seed)
        .preset(preset);
    crate::plan(&continuation, &options).map_err(|source| ReplanError::Plan {
        at,
        source: Box::new(source),
    })
}
