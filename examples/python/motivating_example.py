#!/usr/bin/python3
"""The paper's motivating example (Figs. 1-2 of Leurent et al., CDC 2019): the naive predictor
(eq. IP_direct) diverges, the novel one (eq. IP_main) stays bounded and tight.

    /usr/bin/python3 examples/python/motivating_example.py OUTPUT.png

dx/dt = -theta(t) x + d(t), theta in [0.5, 1.5], d in [-0.1, 0.1], x(0) in [1.0, 1.1];
explicit Euler, dt = 0.01 s, over 10 s. A few sampled trajectories (random theta(t), d(t)) are
drawn for reference. Uses matplotlib's Agg backend (no display needed).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import lpvbox  # noqa: E402

DT, HORIZON = 0.01, 10.0


def sampled_trajectories(t, count, seed=7):
    """Euler trajectories of dx/dt = -theta x + d with theta, d redrawn every 0.5 s."""
    rng = np.random.default_rng(seed)
    trajectories = np.empty((count, t.size))
    for i in range(count):
        x = rng.uniform(1.0, 1.1)
        for k in range(t.size):
            if k % 50 == 0:
                theta, d = rng.uniform(0.5, 1.5), rng.uniform(-0.1, 0.1)
            trajectories[i, k] = x
            x += DT * (-theta * x + d)
    return trajectories


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: motivating_example.py OUTPUT.png")
    output = Path(sys.argv[1])
    system = lpvbox.motivating_example()
    novel = lpvbox.predict(system, method="novel", integrator="euler", dt=DT, horizon=HORIZON)
    naive = lpvbox.predict(system, method="naive", integrator="euler", dt=DT, horizon=HORIZON)
    t = novel.t
    samples = sampled_trajectories(t, 12)

    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for axis in (left, right):
        for i, trajectory in enumerate(samples):
            axis.plot(t, trajectory, color="0.45", linewidth=0.6,
                      label="sampled trajectories" if i == 0 else None)
        axis.set_xlabel("t [s]")
        axis.set_ylabel("x")
        axis.grid(alpha=0.3)
    left.fill_between(t, naive.lower[:, 0], naive.upper[:, 0], color="tab:red", alpha=0.25,
                      label="naive, eq. IP_direct")
    left.fill_between(t, novel.lower[:, 0], novel.upper[:, 0], color="tab:blue", alpha=0.45,
                      label="novel, eq. IP_main")
    left.set_ylim(-3.0, 3.0)
    left.set_title("Naive against novel (euler, dt = 0.01 s)")
    left.legend(loc="upper right")
    right.plot(t, naive.upper[:, 0], color="tab:red", label="naive upper / lower")
    right.plot(t, naive.lower[:, 0], color="tab:red")
    right.plot(t, novel.upper[:, 0], color="tab:blue", label="novel upper / lower")
    right.plot(t, novel.lower[:, 0], color="tab:blue")
    right.set_yscale("symlog", linthresh=1.0)
    right.set_title("The naive predictor diverges (symlog scale)")
    right.legend(loc="upper left")
    figure.suptitle("Motivating example: dx/dt = -theta(t) x + d(t), theta in [0.5, 1.5], "
                    "d in [-0.1, 0.1], x(0) in [1.0, 1.1]")
    output.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(output, dpi=110)
    k = novel.index_at(1.0)
    print(f"wrote {output}; at t = 1 s: novel [{novel.lower[k, 0]:.6f}, {novel.upper[k, 0]:.6f}], "
          f"naive [{naive.lower[k, 0]:.6f}, {naive.upper[k, 0]:.6f}]")


if __name__ == "__main__":
    main()
