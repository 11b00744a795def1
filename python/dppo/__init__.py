"""dppo from Python: the tasks as vectorised envs, the risk metrics, the value losses and
SR(lambda) / GAE targets (torch functions with autograd), and trained checkpoints.

    import dppo
    env = dppo.make_env("locomotion_rough", num_envs=4096, threads=2)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(actions)

The C++ library does the work (the same code as the `dppo` command); torch must be imported
first, which this package does: its tensors and dppo's are the same LibTorch's.
"""
import torch  # noqa: F401  (registers the tensor type the extension returns)

from ._dppo import (  # noqa: F401
    BetaRange,
    Checkpoint,
    ConfigError,
    RiskMetric,
    distort,
    distorted_value,
    distortion_weights,
    energy_distance,
    generalized_advantages,
    neutral_beta,
    quantile_huber_loss,
    quantile_l1_loss,
    sign_convention,
    sr_lambda_targets,
    successor,
    task_names,
    training_range,
    valid_range,
)
from .envs import Box, VectorEnv, make_env  # noqa: F401


def load(path):
    """A dppo checkpoint (seal checked), as dppo.Checkpoint."""
    return Checkpoint(str(path))


def metric(name):
    """RiskMetric by name: neutral | wang | cvar | var."""
    try:
        return RiskMetric.__members__[name]
    except KeyError:
        raise ValueError(f"unknown risk metric '{name}': expected one of "
                         f"{', '.join(RiskMetric.__members__)}") from None


__version__ = "0.1.0"
