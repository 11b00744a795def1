"""rsl_rl's VecEnv contract on dppo's tasks (rsl_rl need not be installed to use or test it).

    from dppo.rsl_rl import VecEnv
    env = VecEnv("locomotion_rough", num_envs=4096, threads=2, seed=1)
    runner = rsl_rl.runners.OnPolicyRunner(env, train_cfg, log_dir, device="cpu")

The lines of rsl_rl differ in one place, what get_observations() and step() hand back as
observations (`observations=`):
- "tensor" (the default): a float32 tensor [num_envs, num_obs], get_observations() returning
  (obs, extras). rsl_rl 2.x and the authors' DPPO line ("algorithms", 2023-2024).
- "tensordict": a TensorDict {"policy": obs}, get_observations() returning it alone. rsl_rl >= 3
  (needs the tensordict package). dppo's critic sees the policy's observations, so there is no
  "critic" group (rsl_rl then feeds "policy" to the critic).
Everything else is one contract for all lines: step(actions) returns (obs, rewards, dones,
extras) with rewards and dones float32 [num_envs]; dones is 1 where an episode ended for any
reason, the time limit included (legged_gym's reset_buf), extras["time_outs"] is 1 where it
ended by the time limit (the learners bootstrap there); floats rather than bools because the
authors' line computes 1 - dones. extras["episode"] holds, on steps where episodes ended, the
mean over those episodes of each task metric as legged_gym names them (reward terms as rew_<term>,
per second of the episode length; terrain_level; ...); env.episode_info keeps the last step's
per-env values (dppo.VectorEnv's info["episode"]: "r", "l" and every metric). Observations and rewards are the plain
env's arrays seen as tensors (no copy); actions may be any CPU float32 tensor.
"""
import tomllib

import torch

from .envs import make_env
from .errors import ArgumentError, StateError

OBSERVATION_FORMATS = ("tensor", "tensordict")


class VecEnv:
    """num_envs copies of a dppo task behind rsl_rl's VecEnv attributes and methods."""

    def __init__(self, task, num_envs, config=None, set=None, threads=1, seed=0,
                 observations="tensor", evaluation=False, beta=None):
        if observations not in OBSERVATION_FORMATS:
            raise ArgumentError(f"observations: expected one of {', '.join(OBSERVATION_FORMATS)}, "
                             f"got {observations!r}")
        if observations == "tensordict":
            try:
                from tensordict import TensorDict
            except ImportError:
                raise ImportError("observations='tensordict' (rsl_rl >= 3) needs the tensordict "
                                  "package; 'tensor' serves rsl_rl 2.x and the authors' line") from None
            self._tensordict = TensorDict
        self.observations = observations
        self.env = make_env(task, num_envs, config=config, set=set, threads=threads,
                            evaluation=evaluation, beta=beta)
        native = self.env._env
        self.num_envs = self.env.num_envs
        self.num_obs = native.num_obs
        self.num_privileged_obs = native.num_obs  # the critic's input is the policy's
        self.num_actions = native.num_actions
        self.max_episode_length = native.max_episode_steps
        self.beta_column = self.env.beta_column
        self.device = "cpu"
        self.cfg = tomllib.loads(self.env.config_toml)
        self._episode_length = torch.zeros(self.num_envs, dtype=torch.long)
        self.reset(seed)

    @property
    def episode_length_buf(self):
        """Steps since each env's episode began (rsl_rl's episode_length_buf)."""
        return self._episode_length

    @episode_length_buf.setter
    def episode_length_buf(self, value):
        # rsl_rl's learn(init_at_random_ep_len=True) writes here; dppo's tasks keep their episode
        # clocks in C++ (locomotion staggers its commands and curriculum on its own)
        raise StateError("dppo.rsl_rl.VecEnv: episode lengths are the task's own; call "
                           "runner.learn(..., init_at_random_ep_len=False)")

    def reset(self, seed=None):
        """Resets every env (Gymnasium's seeding: no seed goes on to new episodes); returns what
        get_observations() returns."""
        obs, _ = self.env.reset(seed=seed)
        self._obs = torch.from_numpy(obs)
        self._episode_length.zero_()
        self.episode_info = None
        self.extras = {"observations": {}, "time_outs": torch.zeros(self.num_envs)}
        return self.get_observations()

    def get_observations(self):
        if self.observations == "tensordict":
            return self._wrap(self._obs)
        return self._obs, self.extras

    def get_privileged_observations(self):
        """The authors' line asks for it; dppo's critic sees the policy's observations."""
        return self._obs, self.extras

    def step(self, actions):
        obs, reward, terminated, truncated, info = self.env.step(actions)
        dones = torch.from_numpy(terminated | truncated).float()
        self._obs = torch.from_numpy(obs)
        self._episode_length += 1
        self._episode_length[dones.bool()] = 0
        self.extras = {"observations": {}, "time_outs": torch.from_numpy(truncated).float()}
        self.episode_info = info.get("episode")
        if "episode" in info:
            self.extras["episode"] = self._episode_means(info["episode"], info["_episode"])
        obs_out = self._wrap(self._obs) if self.observations == "tensordict" else self._obs
        return obs_out, torch.from_numpy(reward), dones, self.extras

    def set_betas(self, betas):
        """Holds beta (see dppo.VectorEnv.set_betas); the beta column is self.beta_column."""
        self.env.set_betas(betas)

    def close(self):
        self.env.close()

    def _wrap(self, obs):
        return self._tensordict({"policy": obs}, batch_size=[self.num_envs])

    def _episode_means(self, episode, ended):
        means = {}
        for name in self.env.episode_metrics:
            key = "rew_" + name[len("reward/"):] if name.startswith("reward/") else name
            means[key] = torch.tensor(float(episode[name][ended].mean()))
        return means
