"""The module's objects used from several threads: a call on a VectorEnv or World that another
thread is in waits for it (its state is never torn); separate objects and the immutable Model
run in parallel."""
import threading

import numpy as np
import pytest

camx = pytest.importorskip("camx")


def run_threads(n, body):
    errors = []

    def wrapped(k):
        try:
            body(k)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=wrapped, args=(k,)) for k in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors


def test_four_threads_stepping_one_vector_env_equal_the_same_steps_in_one_thread():
    steps = 25
    shared = camx.VectorEnv("car", 8, agents=16)
    shared.reset(seed=3)
    zeros = np.zeros((8, 16, shared.spec["action_dim"]), dtype=np.float32)
    run_threads(4, lambda k: [shared.step(zeros) for _ in range(steps)])
    alone = camx.VectorEnv("car", 8, agents=16)
    alone.reset(seed=3)
    for _ in range(4 * steps):
        obs, *_ = alone.step(zeros)
    # every step whole: the same states as 100 steps in order
    np.testing.assert_array_equal(shared.step(zeros)[0]["state"], alone.step(zeros)[0]["state"])


def test_readers_and_steppers_on_one_object_neither_crash_nor_tear_its_arrays():
    env = camx.VectorEnv("car", 4, agents=8)
    env.reset(seed=1)
    A = env.spec["action_dim"]
    rng = np.random.default_rng(0)

    def body(k):
        for _ in range(20):
            if k % 2 == 0:
                env.step(rng.uniform(-1, 1, (4, 8, A)).astype(np.float32))
            else:
                acts = env.policy_actions(method="greedy")
                assert acts.shape == (4, 8, A) and np.all(np.abs(acts) <= 1)
                obstacle, offset = env.obstacles()
                assert offset[-1] == len(obstacle)

    run_threads(4, body)


def test_a_world_read_while_it_steps():
    w = camx.World("car", seed=2, agents=6)
    A = w.spec["action_dim"]

    def body(k):
        for _ in range(30):
            if k == 0:
                w.step(np.zeros((6, A), dtype=np.float32))
            else:
                assert w.state.shape == (6, w.spec["state_dim"])
                g = w.graph()  # one call: one state's graph, whole
                assert g["edge_offset"][-1] == len(g["edge_type"]) == g["edge_attr"].shape[0]
                assert w.steps >= 0

    run_threads(3, body)


def test_separate_objects_and_one_model_run_in_parallel_with_their_serial_results():
    model = camx.load_model(camx.shipped_file("scenarios/models/car.safetensors"))
    results = {}

    def body(k):
        env = camx.VectorEnv("car", 2, agents=8)
        env.reset(seed=10 + k)
        out = []
        for _ in range(10):
            a = env.policy_actions(model)
            obs, *_ = env.step(a)
            out.append(obs["state"].copy())
        results[k] = np.stack(out)

    run_threads(3, body)
    for k in range(3):
        env = camx.VectorEnv("car", 2, agents=8)
        env.reset(seed=10 + k)
        serial = []
        for _ in range(10):
            obs, *_ = env.step(env.policy_actions(model))
            serial.append(obs["state"].copy())
        np.testing.assert_array_equal(results[k], np.stack(serial))
