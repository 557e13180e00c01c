"""MountainCar-v0 leaves for ``[fitness] kind = "gym"``: one observation component, one threshold.

Observation: car position (-1.2 to 0.6, the flag at 0.5), velocity (-0.07 to 0.07). Each
condition tests one of them against one threshold, either way (``_above_T``: > T, ``_below_T``:
< T). The engine is too weak to drive up: a tree must rock the car to build momentum.
"""

# component name: (index in the observation, thresholds)
THRESHOLDS = {"position": (0, (-0.9, -0.5, -0.1)), "velocity": (1, (-0.02, 0.0, 0.02))}


def condition(index: int, threshold: float, sign: int):
    """A condition: ``sign * (obs[index] - threshold) > 0``."""
    return lambda obs: sign * (obs[index] - threshold) > 0


def label(threshold: float) -> str:
    return f"{threshold:g}".replace("-", "minus_").replace(".", "_")


conditions = {f"{name}_{side}_{label(t)}": condition(index, t, sign)
              for name, (index, thresholds) in THRESHOLDS.items() for t in thresholds
              for side, sign in (("above", 1), ("below", -1))}
actions = {"push_left": 0, "coast": 1, "push_right": 2}


def success(episode) -> bool:
    """Reached the flag: the env terminates there (it truncates at 200 steps otherwise)."""
    return episode.terminated
