"""The paper's reported numbers (Kasaei & Kasaei, ICRA 2024), the one place they are written down.

Task 1 is the real-robot Table II (success rate, actions); piles, Task 2 and Task 3 are the
simulation results (success rate and, where reported, actions or pushes per episode).
"""

from __future__ import annotations

PAPER = {
    "task1": {"sac": (0.94, 2.66), "ddpg": (0.86, 3.75)},
    "piles": {
        "sac": {"full": (1.0, 2.9), "partial": (1.0, 3.1), "hidden": (0.8, 3.5)},
        "ddpg": {"full": (0.8, None), "partial": (0.8, None), "hidden": (0.6, None)},
    },
    "task2": {"sac": 0.95, "ddpg": 0.92},
    "task3": {"sac": (0.88, 1.8), "ddpg": (0.79, 2.7)},
}
