#!/usr/bin/python3
"""CI test of the Python client against a real sam_env_server process on loopback.

    /usr/bin/python3 scripts/python/test_env_client.py --server-binary build/server/service/sam_env_server \
        [--stubs build/generated/python]

It tests the compatibility modules (sam_env_client, random_episode) with the stubs from
SAM_PYTHON_STUBS; tests/server/python_package_test.py tests the installed package.
"""
import argparse
import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ARGS = None


class PythonClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        from sam_client.server_process import ServerProcess
        cls.server = ServerProcess(ARGS.server_binary, "--threads", "2", "--token", "py-token")

    @classmethod
    def tearDownClass(cls):
        if cls.server.process.poll() is None:
            cls.server.stop()

    def make_env(self, **kwargs):
        from sam_env_client import SamEnv
        return SamEnv(self.server.address, token="py-token", **kwargs)

    def test_random_episode_example(self):
        from random_episode import run_episode
        steps, reward, cubes, terminated, truncated = run_episode(
            self.server.address, "SmallEmpty", seed=1, max_steps=30, token="py-token")
        self.assertGreater(steps, 0)
        self.assertLessEqual(steps, 30)
        self.assertIsInstance(reward, float)
        self.assertGreaterEqual(cubes, 0)

    def test_gymnasium_shapes_and_types(self):
        with self.make_env(env_name="SmallEmpty", seed=0) as env:
            self.assertEqual(env.observation_shape, (4, 96, 96))
            self.assertEqual(env.action_space_n, 96 * 96)
            self.assertEqual(env.action_kind, "ACTION_KIND_SPATIAL_MAP")
            obs, info = env.reset(seed=2)
            self.assertEqual(obs.shape, (4, 96, 96))
            self.assertEqual(obs.dtype, np.float32)
            self.assertEqual(info["steps"], 0)
            obs, reward, terminated, truncated, info = env.step(48 * 96 + 48)
            self.assertEqual(obs.shape, (4, 96, 96))
            self.assertIsInstance(reward, float)
            self.assertIsInstance(terminated, bool)
            self.assertIsInstance(truncated, bool)
            self.assertEqual(info["steps"], 1)
            for key in ("ministeps", "distance", "cubes", "cumulative_cubes", "cumulative_distance",
                        "cumulative_reward", "collision", "inactivity"):
                self.assertIn(key, info)

    def test_same_seed_same_observations(self):
        with self.make_env(env_name="SmallColumns", seed=4) as a, \
                self.make_env(env_name="SmallColumns", seed=4) as b:
            np.testing.assert_array_equal(a.reset(seed=9)[0], b.reset(seed=9)[0])
            for action in (10, 5000, 9000):
                np.testing.assert_array_equal(a.step(action)[0], b.step(action)[0])

    def test_truncation_by_inactivity_cutoff(self):
        with self.make_env(overrides=[("inactivity_cutoff", "2")], seed=0) as env:
            env.reset(seed=0)
            ends = [env.step(0)[2:4] for _ in range(2)]
            self.assertEqual(ends[-1], (False, True))  # truncated, not terminated

    def test_errors_carry_contract_codes(self):
        import grpc
        with self.make_env() as env:
            env.reset(seed=0)
            with self.assertRaises(grpc.RpcError) as bad_action:
                env.step(96 * 96)
            self.assertEqual(bad_action.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
            self.assertIn("9216", bad_action.exception.details())
            real_id, env.env_id = env.env_id, "env-bogus"
            with self.assertRaises(grpc.RpcError) as unknown:
                env.step(0)
            self.assertEqual(unknown.exception.code(), grpc.StatusCode.NOT_FOUND)
            self.assertIn("env-bogus", unknown.exception.details())
            env.env_id = real_id
        from sam_env_client import SamEnv
        with self.assertRaises(grpc.RpcError) as anonymous:
            SamEnv(self.server.address)
        self.assertEqual(anonymous.exception.code(), grpc.StatusCode.UNAUTHENTICATED)

    def test_zz_sigterm_exits_zero(self):
        # Last by name: stops the shared server.
        self.assertEqual(self.server.stop(), 0)


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--server-binary", required=True)
    parser.add_argument("--stubs", help="directory of the generated sam/v1 Python stubs (SAM_PYTHON_STUBS); "
                        "default: the sam_client package finds or generates its own")
    ARGS, rest = parser.parse_known_args()
    if ARGS.stubs:
        os.environ["SAM_PYTHON_STUBS"] = ARGS.stubs
    sys.path.insert(0, HERE)
    unittest.main(argv=[sys.argv[0], "-v", *rest])


if __name__ == "__main__":
    main()
