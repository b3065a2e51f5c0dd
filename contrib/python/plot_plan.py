"""Plans a scenario from Python and plots the plan with matplotlib (a PNG).

    python contrib/python/plot_plan.py                       # paper scenario, k = 3, seed 2
    python contrib/python/plot_plan.py scenarios/corridor.ron --k 2 --out corridor.png

Needs the datamule wheel and matplotlib (`contrib/python/ci.sh --example` installs both in a
fresh virtual environment and runs this script). The figure shows the field, the obstacles,
every node's data collection circle (start nodes S, end nodes E, sensor nodes N; top-priority
nodes filled), and each agent's path: straight pieces and arcs exactly as the plan records them.
"""

import argparse
import math

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402

import datamule  # noqa: E402


def segment_points(segment, step=0.05):
    """The points of one plan segment: a line's two ends, an arc sampled every `step` radians."""
    if segment["kind"] == "line":
        return [segment["from"], segment["to"]]
    cx, cy = segment["center"]
    r, a0, sweep = segment["radius"], segment["start_angle"], segment["sweep"]
    n = max(2, int(abs(sweep) / step) + 1)
    return [
        (cx + r * math.cos(a0 + sweep * i / (n - 1)), cy + r * math.sin(a0 + sweep * i / (n - 1)))
        for i in range(n)
    ]


def outline(vertices):
    """An obstacle's vertices in angular order around their centroid (the outline of a convex
    obstacle; the file lists vertices in any order)."""
    cx = sum(x for x, _ in vertices) / len(vertices)
    cy = sum(y for _, y in vertices) / len(vertices)
    return sorted(vertices, key=lambda p: math.atan2(p[1] - cy, p[0] - cx))


def plot(plan, out):
    scenario = plan["scenario"]
    fig, ax = plt.subplots(figsize=(8, 8))
    field = scenario["field"]
    ax.add_patch(Rectangle((0, 0), field["width"], field["height"], fill=False, color="0.4"))
    for obstacle in scenario["obstacles"]:
        ax.add_patch(Polygon(outline(obstacle["vertices"]), closed=True, color="0.55"))
    top = min((node.get("priority", 1) for node in scenario["sensors"]), default=1)
    for kind, colour in (("agents", "tab:green"), ("end_nodes", "tab:purple"), ("sensors", "k")):
        for node in scenario[kind]:
            filled = kind == "sensors" and node.get("priority", 1) == top
            ax.add_patch(
                Circle(node["center"], node["radius"], fill=filled, alpha=0.35 if filled else 1,
                       color="tab:pink" if filled else colour, lw=0.8)
            )
            ax.annotate(node["id"], node["center"], fontsize=6, ha="center", va="center")
    for agent in plan["agents"]:
        points = [p for segment in agent["segments"] for p in segment_points(segment)]
        xs, ys = zip(*points)
        ax.plot(xs, ys, lw=1.4, label=f"agent {agent['agent'] + 1}: {agent['t_full']:.0f} s")
    ax.set_xlim(0, field["width"])
    ax.set_ylim(0, field["height"])
    ax.set_aspect("equal")
    metrics = plan["metrics"]
    ax.set_title(
        f"k = {plan['k']}, {plan['preset']} preset, seed {plan['seed']}: "
        f"t_full {metrics['full_time']:.1f} s, top priority {metrics['priority_time']:.1f} s"
    )
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.05), ncol=len(plan["agents"]), fontsize=8)
    fig.savefig(out, dpi=120, bbox_inches="tight")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", help="scenario file (default: the paper scenario)")
    parser.add_argument("--k", type=int, default=3, help="agents (default 3)")
    parser.add_argument("--seed", type=int, default=2, help="seed (default 2)")
    parser.add_argument("--preset", default="paper", help="paper or improved (default paper)")
    parser.add_argument("--out", default="plan.png", help="PNG to write (default plan.png)")
    args = parser.parse_args()
    plan = datamule.plan(args.scenario, k=args.k, preset=args.preset, seed=args.seed)
    violations = datamule.verify(plan)
    if violations:
        raise SystemExit("the plan is not viable:\n" + "\n".join(violations))
    plot(plan, args.out)
    print(f"{args.out}: k = {args.k}, t_full = {plan['metrics']['full_time']:.1f} s, viable")


if __name__ == "__main__":
    main()
