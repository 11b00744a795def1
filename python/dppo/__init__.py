"""dppo from Python: the tasks as vectorised envs, the risk metrics, the value losses and
SR(lambda) / GAE targets (torch functions with autograd), and trained checkpoints.

    import dppo
    env = dppo.make_env("locomotion_rough", num_envs=4096, threads=2)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(actions)

The C++ library does the work (the same code as the `dppo` command); torch must be imported
first, which this package does: its tensors and dppo's are the same LibTorch's.
"""
import torch  # first: registers the tensor type the extension returns

from . import _dppo
from ._dppo import BetaRange, RiskMetric, task_names  # noqa: F401
from .envs import Box, VectorEnv, make_env  # noqa: F401
from .errors import (  # noqa: F401
    ArgumentError,
    ArgumentTypeError,
    ConfigError,
    Error,
    LibraryError,
    StateError,
    typed,
)

# the library's functions, their argument types checked as dppo errors
for _name in ("distort", "distorted_value", "distortion_weights", "energy_distance",
              "generalized_advantages", "neutral_beta", "quantile_huber_loss", "quantile_l1_loss",
              "sign_convention", "sr_lambda_targets", "successor", "training_range", "valid_range"):
    globals()[_name] = typed(getattr(_dppo, _name))


def _tensor(x):
    """numpy arrays and nested lists as torch tensors (no copy for an array); tensors as they are."""
    if isinstance(x, torch.Tensor):
        return x
    try:
        return torch.as_tensor(x)
    except (TypeError, ValueError, RuntimeError) as error:
        raise ArgumentTypeError(f"obs: expected a tensor or an array [B, num_obs], got "
                                f"{type(x).__name__} ({error})") from None


class Checkpoint(_dppo.Checkpoint):
    """A trained run's checkpoint (seal checked): its policy, critic, tensors and exports. act,
    critic and risk_value take observations [B, num_obs] as torch tensors or numpy arrays."""

    def __init__(self, path):
        typed(super().__init__)(str(path))

    def act(self, obs):
        return typed(super().act)(_tensor(obs))

    def critic(self, obs):
        return typed(super().critic)(_tensor(obs))

    def risk_value(self, obs):
        return typed(super().risk_value)(_tensor(obs))

    def export(self, path, format="torchscript", with_critic=False):
        return typed(super().export)(str(path), format, with_critic)


def load(path):
    """A dppo checkpoint (seal checked), as dppo.Checkpoint."""
    return Checkpoint(path)


def metric(name):
    """RiskMetric by name: neutral | wang | cvar | var."""
    try:
        return RiskMetric.__members__[name]
    except (KeyError, TypeError):
        raise ArgumentError(f"unknown risk metric {name!r}: expected one of "
                            f"{', '.join(RiskMetric.__members__)}") from None


__version__ = "0.1.0"
