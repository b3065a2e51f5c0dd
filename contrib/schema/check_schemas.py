"""docs/scenario.schema.json, docs/plan.schema.json and docs/status.schema.json checked by a reader of their own:
python-jsonschema (Draft 2020-12), as a user's tool would read datamule's files.

    check_schemas.py SCENARIOS_DIR PLANS_DIR

Every JSON scenario in SCENARIOS_DIR is valid as written; every plan under PLANS_DIR is valid
against the plan schema and the scenario it carries against the scenario schema (so the RON
scenarios are checked through the model they were read into); and what the readers reject (an
unknown field, a string for a number) the schemas reject too.
"""

import copy
import json
import pathlib
import sys

from jsonschema import Draft202012Validator

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs"


def validator(name):
    schema = json.loads((DOCS / name).read_text())
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema)


def assert_valid(check, instance, what):
    errors = [f"{error.message} at {list(error.absolute_path)}" for error in check.iter_errors(instance)]
    if errors:
        sys.exit(f"{what}: {errors}")


def main(scenarios, plans, status):
    scenario_schema = validator("scenario.schema.json")
    plan_schema = validator("plan.schema.json")
    status_schema = validator("status.schema.json")
    scenario_files = sorted(pathlib.Path(scenarios).glob("*.json"))
    for path in scenario_files:
        assert_valid(scenario_schema, json.loads(path.read_text()), str(path))
    plan_files = sorted(pathlib.Path(plans).rglob("plan-k*.json"))
    stems = {path.parent.name for path in plan_files}
    if len(plan_files) < 5 or len(stems) < 6:
        sys.exit(f"too few plans checked: {len(plan_files)} plans of {sorted(stems)}")
    for path in plan_files:
        plan = json.loads(path.read_text())
        assert_valid(plan_schema, plan, str(path))
        assert_valid(scenario_schema, plan["scenario"], f"{path}: its scenario")

    # A replanned plan (version 2) and the status file it was replanned with.
    replanned = sorted(pathlib.Path(plans).rglob("plan-replanned.json"))
    if not replanned:
        sys.exit("no replanned plan to check")
    for path in replanned:
        plan = json.loads(path.read_text())
        assert_valid(plan_schema, plan, str(path))
        if plan["version"] != 2 or not plan["replan"]["lost"]:
            sys.exit(f"{path}: not a replanned plan with a lost robot")
    status_file = json.loads(pathlib.Path(status).read_text())
    assert_valid(status_schema, status_file, status)

    # What the readers reject, the schemas reject too.
    sample = json.loads(plan_files[0].read_text())
    rejected = [
        (scenario_schema, {**sample["scenario"], "colour": 3}, "an unknown scenario field"),
        (scenario_schema, {**sample["scenario"], "field": {**sample["scenario"]["field"], "width": "wide"}},
         "a string for the field width"),
        (plan_schema, {**sample, "k": "one"}, "a string for k"),
        (plan_schema, {**sample, "colour": 3}, "an unknown plan field"),
    ]
    bad_status = copy.deepcopy(status_file)
    bad_status["read"].append({"agent": 0, "node": "N1", "bytes": "all"})
    rejected.append((status_schema, bad_status, "a string for the bytes read"))
    rejected.append((status_schema, {**status_file, "robots": []}, "an unknown status field"))
    bad_visit = copy.deepcopy(sample)
    bad_visit["agents"][0]["visits"][0]["node"] = 7
    rejected.append((plan_schema, bad_visit, "a number for a node id"))
    for check, instance, what in rejected:
        if check.is_valid(instance):
            sys.exit(f"the schema accepts {what}")
    print(f"check_schemas.py: {len(scenario_files)} JSON scenarios, {len(plan_files)} plans "
          f"({len(stems)} scenarios), {len(replanned)} replanned plan(s) and a status file valid; "
          f"{len(rejected)} bad files rejected")


if __name__ == "__main__":
    main(*sys.argv[1:])
