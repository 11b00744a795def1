"""Vectorised envs in Gymnasium's VectorEnv conventions (without depending on Gymnasium).

Auto-reset is Gymnasium's "same step" mode: where an episode ends, step() returns the first
observation of the next one, and info["final_obs"] / info["_final_obs"] hold the last observation
of the one that ended. Finished episodes are reported as RecordEpisodeStatistics does:
info["episode"] = {"r": returns, "l": lengths, <task metric>: values} with info["_episode"] the
mask of envs whose episode ended at this step.
"""
import numbers

import numpy as np

from . import _dppo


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


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Number):
        return repr(float(value)) if isinstance(value, float) else str(int(value))
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"set: cannot write {type(value).__name__} {value!r} as a config value")


class VectorEnv:
    """num_envs copies of one dppo task, stepped together in C++ (the GIL released)."""

    def __init__(self, task, num_envs, config=None, set=None, threads=1, evaluation=False,
                 beta=None, seed=None):
        overrides = [f"{k}={_toml_value(v)}" for k, v in (set or {}).items()]
        self._env = _dppo._VectorEnv(task, int(num_envs), None if config is None else str(config),
                                     overrides, int(threads), bool(evaluation), beta)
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
        self._seed = 0 if seed is None else int(seed)

    @property
    def config_toml(self):
        """The resolved config the envs run with, as TOML."""
        return self._env.config_toml

    @property
    def beta_range(self):
        """The beta range the task samples from in training."""
        return self._env.beta_range

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._seed = int(seed)
        obs = self._env.reset(self._seed)
        return obs, {}

    def step(self, actions):
        obs, reward, terminated, truncated, final_obs, finished = self._env.step(actions)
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
        return self._env.betas()

    def set_betas(self, betas):
        """Holds each env's beta from the next step on: a number for all, one per env, or None
        (drawn again with each command, as in training). Refuses betas outside the metric's
        valid range."""
        if betas is None or isinstance(betas, numbers.Number):
            betas = [betas] * self.num_envs
        self._env.fix_betas([None if b is None else float(b) for b in betas])

    def set_trained_steps(self, steps_per_env):
        """Tells the envs how many steps each has trained for, so that schedules driven by
        training time (locomotion's penalty curriculum) stand where a run left them, as `dppo
        eval` sets them from a checkpoint: policy.total_steps // its config's env.num_envs."""
        self._env.set_trained_steps(int(steps_per_env))

    def close(self):
        self._env = None


def make_env(task, num_envs=1, config=None, set=None, threads=1, evaluation=False, beta=None,
             seed=None):
    """num_envs copies of `task` (dppo.task_names()), configured as `dppo train` would be: from
    the defaults, then the TOML file `config`, then the `set` overrides {"key": value}.
    evaluation=True is the deterministic evaluation setup; beta fixes every env's beta."""
    return VectorEnv(task, num_envs, config, set, threads, evaluation, beta, seed)
