"""A property-based fuzz of the Python API (Debian's python3-hypothesis): every public function and
env method, called with well-typed arguments of extreme values and with arbitrary ones, gives a
valid result (no NaN or inf in any output) or raises a dppo.Error; a crash fails the run, a hang
the watchdog. The generated calls are counted: at least 10,000 per run."""
import faulthandler
import math

import hypothesis.extra.numpy as hnp
import numpy as np
import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import dppo
from dppo.rsl_rl import VecEnv

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")  # numpy's overflowing casts
CALLS = {"n": 0}
FUZZ = settings(max_examples=700, deadline=None, database=None, derandomize=True,
                suppress_health_check=list(HealthCheck))

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
numbers = st.one_of(floats, st.integers(-2**70, 2**70), st.sampled_from([0, 1, -1, 0.5, 1e300]))


def arrays(max_dims=3, dtypes=(np.float32, np.float64, np.int64, np.bool_)):
    shapes = hnp.array_shapes(min_dims=0, max_dims=max_dims, min_side=0, max_side=4)
    return st.sampled_from(dtypes).flatmap(lambda dtype: hnp.arrays(dtype, shapes))


tensors = arrays().map(torch.from_numpy)
anything = st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=6),
                     st.lists(floats, max_size=4), tensors, arrays(), st.just(object()))
metrics = st.one_of(st.sampled_from(list(dppo.RiskMetric.__members__.values())), anything)


def float_tensors(shape):
    """Mostly well-shaped float64 tensors of any values (the shape perturbed now and then)."""
    good = hnp.arrays(np.float64, shape, elements=floats).map(torch.from_numpy)
    return st.one_of(good, good, good, tensors)


def masks(shape):
    return st.one_of(hnp.arrays(np.float64, shape, elements=st.sampled_from([0.0, 1.0]))
                     .map(torch.from_numpy), float_tensors(shape))


def finite(value):
    """No NaN or inf anywhere in a result (tensors, arrays, numbers, tuples, dicts)."""
    if isinstance(value, torch.Tensor):
        return value.numel() == 0 or not value.is_floating_point() or bool(torch.isfinite(value).all())
    if isinstance(value, np.ndarray):
        return value.size == 0 or value.dtype.kind not in "fc" or bool(np.isfinite(value).all())
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, (tuple, list)):
        return all(finite(v) for v in value)
    if isinstance(value, dict):
        return all(finite(v) for v in value.values())
    return True


def call(function, *args, **kwargs):
    """One generated call: a valid result or a dppo.Error, within the watchdog's 60 s."""
    CALLS["n"] += 1
    faulthandler.dump_traceback_later(60, exit=True)
    try:
        result = function(*args, **kwargs)
    except dppo.Error:
        return None
    finally:
        faulthandler.cancel_dump_traceback_later()
    assert finite(result), f"{function.__name__}{args}: a non-finite output {result}"
    return result


@FUZZ
@given(metrics, st.one_of(float_tensors(hnp.array_shapes(max_dims=2, max_side=5)), anything),
       st.one_of(st.integers(-3, 300), st.integers(-2**40, 2**40), anything))
def test_distortion_weights(metric, beta, n):
    call(dppo.distortion_weights, metric, beta, n)


@FUZZ
@given(metrics, st.integers(0, 4), st.integers(0, 5), st.data())
def test_distorted_value(metric, rows, n, data):
    quantiles = data.draw(st.one_of(float_tensors((rows, n)), anything))
    beta = data.draw(st.one_of(float_tensors((rows,)), anything))
    call(dppo.distorted_value, metric, quantiles, beta)


@FUZZ
@given(metrics, st.one_of(numbers, anything), st.one_of(numbers, anything))
def test_distort_and_the_ranges(metric, beta, tau):
    call(dppo.distort, metric, beta, tau)
    for function in (dppo.valid_range, dppo.training_range, dppo.neutral_beta,
                     dppo.sign_convention):
        call(function, metric)
    call(dppo.metric, tau)


@FUZZ
@given(st.integers(0, 4), st.integers(0, 5), st.integers(0, 5), st.data())
def test_value_losses(rows, n, m, data):
    pred = data.draw(st.one_of(float_tensors((rows, n)), anything))
    target = data.draw(st.one_of(float_tensors((rows, m)), anything))
    call(dppo.energy_distance, pred, target)
    call(dppo.quantile_l1_loss, pred, target)
    call(dppo.quantile_huber_loss, pred, target, data.draw(st.one_of(numbers, anything)))


@FUZZ
@given(st.integers(0, 4), st.integers(0, 4), st.integers(1, 3), st.data())
def test_rollout_targets(steps, envs, m, data):
    shape = (steps, envs)
    rewards, values, next_values = (data.draw(float_tensors(shape)) for _ in range(3))
    terminated, done = data.draw(masks(shape)), data.draw(masks(shape))
    gamma, lam = data.draw(st.one_of(numbers, anything)), data.draw(st.one_of(numbers, anything))
    call(dppo.generalized_advantages, rewards, values, next_values, terminated, done, gamma, lam)
    samples = data.draw(float_tensors((steps, envs, m)))
    next_samples = data.draw(float_tensors((steps, envs, m)))
    call(dppo.sr_lambda_targets, rewards, samples, next_samples, terminated, done, gamma, lam,
         seed=data.draw(st.one_of(st.integers(0, 2**64 - 1), anything)))
    last = data.draw(float_tensors((envs, m)))
    call(dppo.successor, samples, last, next_samples, data.draw(masks(shape)))


@pytest.fixture(scope="module")
def envs():
    made = {task: dppo.make_env(task, num_envs=3, threads=1) for task in
            ("risky_bridge", "pendulum", "locomotion_flat")}
    for env in made.values():
        env.reset(seed=1)
    yield made
    for env in made.values():
        env.close()


@FUZZ
@given(st.sampled_from(["risky_bridge", "pendulum", "locomotion_flat"]), st.data())
def test_env_methods(envs, task, data):
    env = envs[task]
    shape = (env.num_envs, env.single_action_space.shape[0])
    actions = data.draw(st.one_of(
        hnp.arrays(np.float32, shape, elements=st.floats(-1e6, 1e6, width=32)),
        hnp.arrays(np.float32, shape, elements=floats.map(np.float32)), arrays(),
        tensors, anything))
    call(env.step, actions)
    call(env.set_betas, data.draw(st.one_of(numbers, st.lists(numbers, max_size=4), anything)))
    call(env.set_trained_steps, data.draw(st.one_of(st.integers(-2**70, 2**70), anything)))
    if data.draw(st.booleans()):
        call(env.reset, seed=data.draw(st.one_of(st.integers(-5, 2**65), anything)))
    if env.beta_column is not None:
        call(lambda: env.betas)


@settings(FUZZ, max_examples=150)
@given(st.sampled_from(["risky_bridge", "pendulum", "locomotion_flat", "nope", ""]),
       st.one_of(st.integers(-3, 6), st.integers(2**20, 2**21), anything),
       st.one_of(st.dictionaries(st.sampled_from(["ppo.gamma", "seed", "risk.metric",
                                                  "env.num_envs", "x\ny", "risk.beta_range"]),
                                 anything, max_size=2), anything),
       st.one_of(st.integers(-1, 3), anything), st.one_of(numbers, anything),
       st.one_of(st.integers(-1, 10), anything))
def test_make_env(task, num_envs, overrides, threads, beta, seed):
    if task == "locomotion_flat" and not (isinstance(num_envs, int) and num_envs <= 6):
        num_envs = 2  # a large valid batch of robots is minutes of terrain and GBs, not a bug
    env = call(dppo.make_env, task, num_envs=num_envs, set=overrides, threads=threads, beta=beta,
               seed=seed)
    if env is not None:
        call(env.reset)
        env.close()
        with pytest.raises(dppo.StateError):
            env.reset()


@pytest.fixture(scope="module")
def policy(wang_checkpoint):
    return dppo.load(wang_checkpoint)


@FUZZ
@given(st.one_of(float_tensors((2, 3)), float_tensors((0, 3)), arrays(), anything))
def test_checkpoint_methods(policy, obs):
    for method in (policy.act, policy.critic, policy.risk_value):
        call(method, obs)


@settings(FUZZ, max_examples=100)
@given(st.one_of(st.text(max_size=8), anything), st.one_of(
    st.sampled_from(["torchscript", "onnx", "runtime"]), anything))
def test_loading_and_exporting(policy, tmp_path_factory, path, form):
    call(dppo.load, path)
    out = tmp_path_factory.mktemp("export") / "policy"
    call(policy.export, out, form)


@settings(FUZZ, max_examples=300)
@given(st.data())
def test_rsl_rl_adapter(data):
    env = test_rsl_rl_adapter.env
    call(env.step, data.draw(st.one_of(
        hnp.arrays(np.float32, (2, 2), elements=floats.map(np.float32)).map(torch.from_numpy),
        tensors, anything)))
    call(env.set_betas, data.draw(st.one_of(numbers, anything)))


test_rsl_rl_adapter.env = VecEnv("risky_bridge", num_envs=2)


def test_at_least_ten_thousand_calls_were_made():
    assert CALLS["n"] >= 10_000, CALLS["n"]
