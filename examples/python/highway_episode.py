#!/usr/bin/python3
"""An episode of the highway application from Python (issue 21): the robust planner drives the
ego through scenario D's traffic while lpvbox predicts a box for every other vehicle; the
picture shows the road from above, the true trajectories, and the boxes predicted at one
decision time, filled with a colour running with time (as the paper's Fig. 3).

    /usr/bin/python3 examples/python/highway_episode.py OUTPUT.png [SCENARIO [SEED [DECISION]]]

SCENARIO: a scenario file or a built-in name (default examples/scenarios/D.json), SEED its seed
(default 3), DECISION the decision whose predictions are drawn (default 4, at t = 4 s). Uses
matplotlib's Agg backend (no display needed).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
import numpy as np  # noqa: E402

from lpvbox import highway  # noqa: E402

DEFAULT_SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "D.json"


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    output = Path(argv[1])
    scenario = highway.as_scenario(argv[2] if len(argv) > 2 else DEFAULT_SCENARIO)
    seed = int(argv[3]) if len(argv) > 3 else 3
    decision = int(argv[4]) if len(argv) > 4 else 4

    episode = highway.simulate(scenario, planner="robust", seed=seed)
    truth = episode.truth                   # (steps, vehicles, 4)
    boxes = episode.predictions[decision]   # (others, K+1, 4, 2)
    t0 = episode.decision_times[decision]
    s0 = episode.decision_steps[decision]
    K = boxes.shape[1] - 1
    window = slice(s0, min(s0 + K + 1, len(episode.t)))

    fig, ax = plt.subplots(figsize=(12, 3.6))
    lanes = episode.lanes
    x_lo = truth[s0, 0, 0] - 20.0  # around the ego: 20 m behind, 160 m ahead
    x_hi = truth[s0, 0, 0] + 160.0
    for marking in range(lanes + 1):  # lane i is centred at y = 4 i
        ax.axhline(4.0 * marking - 2.0, color="0.6", lw=1.0,
                   ls="-" if marking in (0, lanes) else "--")
    colours = plt.cm.viridis(np.linspace(0.0, 1.0, K + 1))
    for i in range(boxes.shape[0]):
        for k in range(K, -1, -3):  # later boxes first, so the earlier ones stay visible
            (xl, xh), (yl, yh) = boxes[i, k, 0], boxes[i, k, 1]
            if not (np.isfinite([xl, xh, yl, yh]).all()):
                continue
            ax.add_patch(Rectangle((xl - 2.5, yl - 1.0), xh - xl + 5.0, yh - yl + 2.0,
                                   facecolor=colours[k], edgecolor="none", alpha=0.25))
    for v, role in enumerate(episode.roles):
        colour = {"ego": "tab:green", "target": "tab:blue"}.get(role, "tab:gray")
        ax.plot(truth[window, v, 0], truth[window, v, 1], color=colour, lw=1.2)
        x, y, _, psi = truth[s0, v]
        ax.add_patch(Rectangle((x - 2.5, y - 1.0), 5.0, 2.0, angle=np.degrees(psi),
                               rotation_point="center", facecolor=colour, edgecolor="black",
                               lw=0.6, zorder=3))
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(4.0 * lanes - 2.0, -2.0)  # lane 0 on top: y grows to the right of the road
    ax.set_aspect(2.0)  # y stretched twice
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    plan = episode.plans[decision]
    m = episode.metrics
    ax.set_title(f"scenario {episode.scenario}, seed {seed}: boxes predicted at t0 = {t0:g} s over "
                 f"{episode.horizon:g} s; the planner chose {plan['action']} "
                 f"(sequence {' '.join(plan['sequence'])}); episode: {m['collisions']} collisions, "
                 f"average speed {m['average_speed']:.1f} m/s", fontsize=9)
    fig.tight_layout()
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=120)
    print(f"wrote {output} ({episode.containment['checked']} boxes checked, "
          f"{episode.containment['outside']} outside)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
