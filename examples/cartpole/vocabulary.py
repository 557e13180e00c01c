"""CartPole-v1 leaves for ``[fitness] kind = "gym"``: one observation component, one threshold.

The observation is (cart position m, cart velocity m/s, pole angle rad, pole angular velocity
rad/s). Each condition tests one component against one threshold (``name_above_T``: component
> T; the grammar's ``inverter`` gives <= T): zero and +/- a typical magnitude of that component.
No condition combines components: the tree has to.
"""

THRESHOLDS = {  # component name: (index in the observation, thresholds)
    "cart_position": (0, (-1.0, 0.0, 1.0)),
    "cart_velocity": (1, (-0.5, 0.0, 0.5)),
    "pole_angle": (2, (-0.05, 0.0, 0.05)),
    "pole_velocity": (3, (-0.5, 0.0, 0.5)),
}


def above(index: int, threshold: float):
    """A condition: observation component ``index`` exceeds ``threshold``."""
    return lambda obs: obs[index] > threshold


def label(threshold: float) -> str:
    return f"{threshold:g}".replace("-", "minus_").replace(".", "_")


conditions = {f"{name}_above_{label(t)}": above(index, t)
              for name, (index, thresholds) in THRESHOLDS.items() for t in thresholds}
actions = {"push_left": 0, "push_right": 1}
