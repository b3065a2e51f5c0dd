//! `plan` checks what it writes: every plan passes the independent verifier
//! (`datamule-verify`) before a file is written, so a planner bug becomes a clear error, never a
//! silent non-viable file.

use datamule::{PlanFile, Scenario};

use crate::error::CliError;

/// `plan`, checked by the verifier: `Ok(plan)` when [`datamule_verify::verify_plan`] finds it
/// viable, else [`CliError::PlannerBug`] naming every violation (exit code 1, like any plan
/// that is not viable; the message says it is the planner's fault).
///
/// `plan` runs it on every plan before writing anything; it is public so that a test can hand
/// it a plan with a planted fault.
///
/// # Errors
/// [`CliError::PlannerBug`] when the verifier rejects the plan.
///
/// # Examples
/// ```
/// use datamule::{PlanOptions, Scenario, plan};
/// use datamule_cli::self_check::verified_plan;
/// let scenario = Scenario::from_ron_str(
///     r#"(field: (width: 100.0, height: 100.0),
///         agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
///         end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
///         sensors: [(id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw)])"#,
/// )?;
/// let planned = plan(&scenario, &PlanOptions::new(1))?;
/// assert!(verified_plan(&scenario, planned, "example").is_ok());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn verified_plan(
    scenario: &Scenario,
    plan: PlanFile,
    origin: &str,
) -> Result<PlanFile, CliError> {
    let report = datamule_verify::verify_plan(scenario.model(), &plan);
    if report.is_viable() {
        Ok(plan)
    } else {
        Err(CliError::PlannerBug {
            origin: origin.to_string(),
            k: plan.k,
            violations: report.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use datamule::{PlanOptions, plan};

    fn scenario() -> Scenario {
        Scenario::from_ron_str(
            r#"(field: (width: 100.0, height: 100.0),
                agents: [(id: "S1", center: (10.0, 10.0), radius: 4.0, rotation: ccw)],
                end_nodes: [(id: "E1", center: (90.0, 10.0), radius: 4.0, rotation: ccw)],
                sensors: [
                    (id: "N1", center: (50.0, 50.0), radius: 5.0, rotation: cw),
                    (id: "N2", center: (30.0, 80.0), radius: 6.0, rotation: ccw),
                ])"#,
        )
        .expect("valid scenario")
    }

    #[test]
    fn a_plan_with_a_planted_fault_is_refused_naming_the_violation() {
        let scenario = scenario();
        let mut planted = plan(&scenario, &PlanOptions::new(1)).expect("plans");
        // The planted fault: the robot leaves N1 the moment it arrives, before its download.
        let visit = &mut planted.agents[0].visits[0];
        visit.leave = visit.arrival;
        let error = verified_plan(&scenario, planted, "planted.ron").expect_err("refused");
        let message = error.to_string();
        assert_eq!(error.exit_code(), crate::error::EXIT_INVALID);
        for part in ["planted.ron", "k = 1", "planner bug", "N1"] {
            assert!(message.contains(part), "`{part}` not in: {message}");
        }
    }

    #[test]
    fn the_planners_own_plan_passes() {
        let scenario = scenario();
        let planned = plan(&scenario, &PlanOptions::new(1)).expect("plans");
        let json = planned.to_json_string();
        let checked = verified_plan(&scenario, planned, "ok.ron").expect("viable");
        assert_eq!(
            checked.to_json_string(),
            json,
            "the plan is passed on unchanged"
        );
    }
}
