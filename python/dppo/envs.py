"""Vectorised envs in Gymnasium's VectorEnv conventions (without depending on Gymnasium).

Auto-reset is Gymnasium's "same step" mode: where an episode ends, step() returns the first
observation of the next one, and info["final_obs"] / info["_final_obs"] hold the last observation
of the one that ended. Finished episodes are reported as RecordEpisodeStatistics does:
info["episode"] = {"r": returns, "l": lengths, <task metric>: values} with info["_episode"] the
mask of envs whose episode ended at this step.
"""
import math
import numbers
import re

import numpy as np

from . import _dppo
from .errors import ArgumentError, ArgumentTypeError, StateError, typed


class Box:
    """A box space: shape, bounds and dtype (Gymnasium's Box, minus sampling)."""

    def __init__(self, low, high, shape, dtype=np.float32):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all((x >= self.low) & (x <= self.high)))

    def __repr__(self):
        return f"Box({self.low.flat[0]}, {self.high.flat[0]}, {self.shape}, {self.dtype})"


_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*")
_MAX_ENVS = 1 << 20  # env.num_envs's range in dppo config


def _toml_key(key):
    if not isinstance(key, str) or not _KEY.fullmatch(key):
        raise ArgumentError(f"set: {key!r} is not a config key (dotted names, e.g. 'ppo.gamma')")
    return key


def _toml_value(value):
    # numpy's scalars too: np.float32(0.99) stays 0.99, np.int64(3) stays 3
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        # a numpy float as it prints (np.float32(0.99) is 0.99, not 0.9900000095)
        number = float(str(value)) if isinstance(value, np.floating) else float(value)
        if not math.isfinite(number):
            raise ArgumentError(f"set: {value!r} is not a finite number")
        return repr(number)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise ArgumentTypeError(f"set: cannot write {type(value).__name__} {value!r} as a config value")


def _count(name, value, low, high):
    """An integer argument in [low, high]: a float or a bool is refused, not truncated."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ArgumentTypeError(f"{name}: expected an integer, got {type(value).__name__} {value!r}")
    if not low <= int(value) <= high:
        raise ArgumentError(f"{name}: expected {low} to {high}, got {int(value)}")
    return int(value)


def _number(name, value):
    """A real number argument (None passes through): a string or a complex is refused."""
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ArgumentTypeError(f"{name}: expected a number, got {type(value).__name__} {value!r}")
    return float(value)


class VectorEnv:
    """num_envs copies of one dppo task, stepped together in C++ (the GIL released)."""

    def __init__(self, task, num_envs, config=None, set=None, threads=1, evaluation=False,
                 beta=None, seed=None):
        if set is not None and not isinstance(set, dict):
            raise ArgumentTypeError(f"set: expected a dict of config keys, got {type(set).__name__}")
        if config is not None and not isinstance(config, (str, bytes)) and not hasattr(config, "__fspath__"):
            raise ArgumentTypeError(f"config: expected a path, got {type(config).__name__}")
        if not isinstance(task, str):
            raise ArgumentTypeError(f"task: expected a task name, got {type(task).__name__}")
        overrides = [f"{_toml_key(k)}={_toml_value(v)}" for k, v in (set or {}).items()]
        num_envs = _count("num_envs", num_envs, 1, _MAX_ENVS)
        threads = _count("threads", threads, 1, 256)
        self._env = typed(_dppo._VectorEnv)(task, num_envs,
                                            None if config is None else str(config), overrides,
                                            threads, bool(evaluation), _number("beta", beta))
        self.num_envs = self._env.num_envs
        self.task = task
        obs_bound, action_bound = self._env.obs_bound, self._env.action_bound
        self.single_observation_space = Box(-obs_bound, obs_bound, (self._env.num_obs,))
        self.single_action_space = Box(-action_bound, action_bound, (self._env.num_actions,))
        self.observation_space = Box(-obs_bound, obs_bound, (self.num_envs, self._env.num_obs))
        self.action_space = Box(-action_bound, action_bound,
                                (self.num_envs, self._env.num_actions))
        self.episode_metrics = list(self._env.episode_metrics)
        self.beta_column = self._env.beta_column if self._env.beta_column >= 0 else None
        self.metadata = {"autoreset_mode": "same_step"}
        self._seed = 0 if seed is None else _count("seed", seed, 0, 2**64 - 1)
        self._was_reset = False

    @property
    def config_toml(self):
        """The resolved config the envs run with, as TOML."""
        return self._live.config_toml

    @property
    def beta_range(self):
        """The beta range the task samples from in training."""
        return self._env.beta_range

    @property
    def _live(self):
        if self._env is None:
            raise StateError(f"{self.task}: the env is closed")
        return self._env

    def reset(self, seed=None, options=None):
        """Gymnasium's seeding: a seed starts the envs' episodes from it; without one, the next
        episodes follow on from the last reset's (a new seed each time, not a replay)."""
        if seed is not None:
            self._seed = _count("seed", seed, 0, 2**64 - 1)
        elif self._was_reset:
            self._seed = (self._seed + 1) % 2**64
        obs = self._live.reset(self._seed)
        self._was_reset = True
        return obs, {}

    def step(self, actions):
        """actions: float32 [num_envs, num_actions], a numpy array (another memory order is copied
        to C order) or a CPU torch tensor (read without a copy where contiguous)."""
        if hasattr(actions, "detach") and hasattr(actions, "numpy"):  # a torch tensor
            actions = actions.detach().cpu().numpy()
        if not self._was_reset:
            raise StateError(f"{self.task}: step() before reset()")
        obs, reward, terminated, truncated, final_obs, finished = typed(self._live.step)(actions)
        terminated, truncated = terminated.astype(bool), truncated.astype(bool)
        done = terminated | truncated
        info = {}
        if done.any():
            info["final_obs"], info["_final_obs"] = final_obs, done
            info["episode"], info["_episode"] = self._episode_info(finished), done
        return obs, reward, terminated, truncated, info

    def _episode_info(self, finished):
        envs = finished["env"]
        episode = {"r": np.zeros(self.num_envs), "l": np.zeros(self.num_envs, dtype=np.int64)}
        episode["r"][envs], episode["l"][envs] = finished["r"], finished["l"]
        for j, name in enumerate(self.episode_metrics):
            episode[name] = np.zeros(self.num_envs)
            episode[name][envs] = finished["metrics"][:, j]
        return episode

    @property
    def betas(self):
        """Each env's beta, as its observation holds it."""
        return self._live.betas()

    def set_betas(self, betas):
        """Holds each env's beta from the next step on: a number for all, one per env, or None
        (drawn again as the task draws it in training: the quadruped with each velocity command,
        risky_bridge at each episode's start). Refuses betas outside the metric's valid range."""
        if hasattr(betas, "tolist") and hasattr(betas, "ndim"):  # numpy or torch: numbers
            betas = betas.tolist()
        if betas is None or isinstance(betas, numbers.Number):
            betas = [betas] * self.num_envs
        if isinstance(betas, (str, bytes, dict)) or not hasattr(betas, "__iter__"):
            raise ArgumentTypeError(f"betas: expected a number, a sequence or None, got "
                                    f"{type(betas).__name__}")
        self._live.fix_betas([_number(f"betas[{i}]", b) for i, b in enumerate(betas)])

    def set_trained_steps(self, steps_per_env):
        """Tells the envs how many steps each has trained for, so that schedules driven by
        training time (locomotion's penalty curriculum) stand where a run left them, as `dppo
        eval` sets them from a checkpoint: policy.total_steps // its config's env.num_envs."""
        self._live.set_trained_steps(_count("steps_per_env", steps_per_env, 0, 2**62))

    def close(self):
        self._env = None


def make_env(task, num_envs=1, config=None, set=None, threads=1, evaluation=False, beta=None,
             seed=None):
    """num_envs copies of `task` (dppo.task_names()), configured as `dppo train` would be: from
    the defaults, then the TOML file `config`, then the `set` overrides {"key": value}.
    evaluation=True is the deterministic evaluation setup; beta fixes every env's beta."""
    return VectorEnv(task, num_envs, config, set, threads, evaluation, beta, seed)
