#!/usr/bin/python3
"""CI test of sam_client.SamVectorEnv, and of the observation bounds SamEnv and SamVectorEnv
share, against real sam_env_server processes on loopback (the stubs from SAM_PYTHON_STUBS).

    /usr/bin/python3 tests/server/python_vector_env_test.py --server-binary build/server/service/sam_env_server \
        --stubs build/generated/python
"""
import argparse
import os
import subprocess
import sys
import unittest

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOKEN = "vector-token"
ARGS = None


def start_server(*extra):
    from sam_client.server_process import ServerProcess
    return ServerProcess(ARGS.server_binary, "--threads", "2", "--token", TOKEN, *extra, stderr=subprocess.DEVNULL)


def envs_in_use(server):
    from sam_client import pb, pb_grpc
    import grpc
    with grpc.insecure_channel(server.address) as channel:
        info = pb_grpc.EnvironmentStub(channel).GetServerInfo(
            pb.GetServerInfoRequest(), timeout=10, metadata=[("authorization", f"Bearer {TOKEN}")])
    return info.envs_in_use


class VectorEnvOverTwoServersTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.servers = [start_server(), start_server()]
        cls.addresses = [server.address for server in cls.servers]

    @classmethod
    def tearDownClass(cls):
        for server in cls.servers:
            server.stop()

    def make(self, num_envs=8, **kwargs):
        from sam_client import SamVectorEnv
        return SamVectorEnv(self.addresses, num_envs, token=TOKEN, **kwargs)

    def test_steps_auto_resets_and_closes_8_instances_over_2_servers(self):
        from sam_client import SamEnv
        cutoff = 3  # every episode ends, truncated, at its third step
        envs = self.make(seed=20, overrides=[("inactivity_cutoff", cutoff)])
        self.assertEqual(envs.instance_addresses, self.addresses * 4)
        self.assertEqual([envs_in_use(server) for server in self.servers], [4, 4])
        self.assertEqual(envs.env_name, "SmallEmpty")
        obs, infos = envs.reset(seed=100)
        self.assertEqual((obs.shape, obs.dtype), ((8, 4, 96, 96), np.float32))
        np.testing.assert_array_equal(infos["steps"], np.zeros(8))
        self.assertTrue(infos["_steps"].all())
        envs.action_space.seed(5)
        actions = [envs.action_space.sample() for _ in range(cutoff + 2)]
        results = [envs.step(a) for a in actions]
        for step, (obs, rewards, terminated, truncated, infos) in enumerate(results[:cutoff], start=1):
            self.assertEqual((obs.shape, obs.dtype), ((8, 4, 96, 96), np.float32))
            self.assertEqual((rewards.shape, rewards.dtype), ((8,), np.float64))
            self.assertEqual((terminated.dtype, truncated.dtype), (bool, bool))
            np.testing.assert_array_equal(infos["steps"], np.full(8, step))
            self.assertTrue(envs.observation_space.contains(obs))
        final_obs, final_rewards, terminated, truncated, final_infos = results[cutoff - 1]
        ended = terminated | truncated  # all but an instance that delivered a cube on the way
        self.assertGreaterEqual(int(truncated.sum()), 6, (terminated, truncated))
        # The next step resets the instances that ended instead of stepping them; the others step on.
        reset_obs, rewards, terminated, truncated, infos = results[cutoff]
        np.testing.assert_array_equal(infos["steps"], np.where(ended, 0, cutoff + 1))
        np.testing.assert_array_equal(rewards[ended], np.zeros(int(ended.sum())))
        self.assertFalse(terminated[ended].any() or truncated[ended].any())
        np.testing.assert_array_equal(results[cutoff + 1][4]["steps"], np.where(ended, 1, cutoff + 2))

        # Instance i is instance seed 20 + i, episode seed 100 + i: a SamEnv on the same server
        # with the same seeds and actions sees the same final observation, info and reward.
        replayed = [next(i for i in range(0, 8, 2) if ended[i]), next(i for i in range(1, 8, 2) if ended[i])]
        for i in replayed:
            with SamEnv(envs.instance_addresses[i], seed=20 + i, token=TOKEN,
                        overrides=[("inactivity_cutoff", cutoff)]) as env:
                env.reset(seed=100 + i)
                for action in actions[:cutoff]:
                    single_obs, reward, single_terminated, single_truncated, info = env.step(int(action[i]))
                np.testing.assert_array_equal(single_obs, final_obs[i])
                self.assertEqual(reward, final_rewards[i])
                self.assertEqual(info["cumulative_distance"], final_infos["cumulative_distance"][i])
                self.assertTrue(single_terminated or single_truncated)
                # The auto-reset continued the instance's generator, as a Reset without a seed does.
                np.testing.assert_array_equal(env.reset()[0], reset_obs[i])
        envs.close()
        self.assertTrue(envs.closed)
        self.assertEqual([envs_in_use(server) for server in self.servers], [0, 0])
        envs.close()  # a second close does nothing

    def test_spaces_and_seeded_reset(self):
        with self.make(num_envs=4) as envs:
            self.assertEqual(envs.single_observation_space.shape, (4, 96, 96))
            self.assertEqual(envs.observation_space.shape, (4, 4, 96, 96))
            self.assertEqual(envs.single_action_space.n, 96 * 96)
            self.assertEqual(envs.action_space.shape, (4,))
            mode = envs.metadata["autoreset_mode"]  # gymnasium.vector.AutoresetMode.NEXT_STEP where installed
            self.assertEqual(getattr(mode, "value", mode), "NextStep")
            first, _ = envs.reset(seed=[7, 7, 8, None])
            np.testing.assert_array_equal(first[0], first[1])  # two servers, one seed, one episode
            self.assertFalse(np.array_equal(first[0], first[2]))
            again, _ = envs.reset(seed=7)  # instance i gets 7 + i
            np.testing.assert_array_equal(again[0], first[0])
            np.testing.assert_array_equal(again[1], first[2])

    def test_bad_calls_say_what_is_allowed(self):
        from sam_client import SamVectorEnv
        for bad in ([], "", ["127.0.0.1:1", " "]):
            with self.assertRaisesRegex(ValueError, "at least one server"):
                SamVectorEnv(bad, 2, token=TOKEN)
        with self.assertRaisesRegex(ValueError, "positive integer"):
            SamVectorEnv(self.addresses, 0, token=TOKEN)
        with self.make(num_envs=2) as envs:
            with self.assertRaisesRegex(RuntimeError, "reset"):
                envs.step(np.zeros(2, dtype=np.int64))
            envs.reset(seed=0)
            with self.assertRaisesRegex(ValueError, r"shape \(2,\)"):
                envs.step(np.zeros(3, dtype=np.int64))
            with self.assertRaisesRegex(ValueError, r"action 9216 of instance 1 is outside \[0, 9216\)"):
                envs.step([0, 96 * 96])
            with self.assertRaisesRegex(ValueError, "no options"):
                envs.reset(options={"bogus": 1})
            with self.assertRaisesRegex(ValueError, "one seed per instance"):
                envs.reset(seed=[1, 2, 3])
            self.assertEqual(envs.step([0, 1])[4]["steps"].tolist(), [1, 1])  # still usable
        with self.assertRaisesRegex(RuntimeError, "after close"):
            envs.reset()

    def test_a_refused_create_leaves_nothing_behind(self):
        import grpc
        from sam_client import SamVectorEnv
        with self.assertRaises(grpc.RpcError) as refused:
            SamVectorEnv(self.addresses, 4, token="wrong-token")
        self.assertEqual(refused.exception.code(), grpc.StatusCode.UNAUTHENTICATED)
        with start_server("--max-envs", "1") as small:
            with self.assertRaises(grpc.RpcError) as full:
                SamVectorEnv([self.addresses[0], small.address], 4, token=TOKEN)
            self.assertEqual(full.exception.code(), grpc.StatusCode.RESOURCE_EXHAUSTED)
            self.assertEqual((envs_in_use(self.servers[0]), envs_in_use(small)), (0, 0))

    def test_servers_of_different_rooms_are_refused(self):
        from sam_client import SamVectorEnv
        with start_server("--env", "LargeColumns") as other:
            with self.assertRaisesRegex(ValueError, f"{self.addresses[0]}: SmallEmpty.*{other.address}: LargeColumns"):
                SamVectorEnv([self.addresses[0], other.address], 2, token=TOKEN)
            self.assertEqual((envs_in_use(self.servers[0]), envs_in_use(other)), (0, 0))
            with SamVectorEnv([self.addresses[0], other.address], 2, env_name="SmallColumns", token=TOKEN) as envs:
                self.assertEqual(envs.env_name, "SmallColumns")

    def test_a_lost_server_is_named(self):
        from sam_client import SamServerLost, SamVectorEnv
        doomed = start_server()
        envs = SamVectorEnv([self.addresses[0], doomed.address], 4, token=TOKEN)
        envs.reset(seed=0)
        envs.step(np.zeros(4, dtype=np.int64))
        doomed.process.kill()
        doomed.stop()
        with self.assertRaises(SamServerLost) as lost:
            envs.step(np.zeros(4, dtype=np.int64))
        self.assertEqual((lost.exception.address, lost.exception.instances), (doomed.address, [1, 3]))
        self.assertIn(f"sam_env_server {doomed.address} was lost during Step of instances 1, 3", str(lost.exception))
        with self.assertRaisesRegex(RuntimeError, f"server {doomed.address} was lost earlier"):
            envs.reset()
        envs.close()  # closes the survivor's instances, skips the lost server's
        self.assertEqual(envs_in_use(self.servers[0]), 0)

    @unittest.skipIf(subprocess.run(["/usr/bin/python3", "-c", "import torch"], stderr=subprocess.DEVNULL).returncode,
                     "the example needs python3-torch")
    def test_the_pytorch_example_learns_over_both_servers(self):
        example = os.path.join(REPO, "scripts", "python", "examples", "torch_q_network.py")
        out = subprocess.run(["/usr/bin/python3", example, "--servers", ",".join(self.addresses), "--num-envs", "2",
                              "--steps", "4"], check=True, stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ, SAM_TOKEN=TOKEN), timeout=90).stdout
        self.assertTrue(out.startswith("4 steps of 2 instances: mean TD loss"), out)


class ObservationBoundsTest(unittest.TestCase):
    """Each channel's range from the spec and the resolved config; every observation inside."""

    @classmethod
    def setUpClass(cls):
        cls.server = start_server()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def episode_extremes(self, overrides, steps=6):
        from sam_client import SamEnv
        with SamEnv(self.server.address, overrides=overrides, seed=2, token=TOKEN) as env:
            obs, _ = env.reset(seed=2)
            low, high = obs.min(axis=(1, 2)), obs.max(axis=(1, 2))
            self.assertTrue(env.observation_space.contains(obs))
            env.action_space.seed(2)
            for _ in range(steps):
                obs = env.step(env.action_space.sample())[0]
                self.assertTrue(env.observation_space.contains(obs))
                low, high = np.minimum(low, obs.min(axis=(1, 2))), np.maximum(high, obs.max(axis=(1, 2)))
            space = env.observation_space
            return (env.channel_names, space.low[:, 0, 0], space.high[:, 0, 0], low, high)

    def test_spatial_action_channels(self):
        names, low, high, seen_low, seen_high = self.episode_extremes([("shortest_path_channel_scale", 0.5)])
        self.assertEqual(names, ["overhead_map", "robot", "shortest_path_from_robot", "shortest_path_to_receptacle"])
        np.testing.assert_array_equal(low, [0, 0, 0, 0])
        # SmallEmpty's map is 184 x 232 pixels: no shortest path is longer than all of them.
        np.testing.assert_allclose(high, [5 / 8, 1, 0.5 * 184 * 232 / 96, 0.5 * 184 * 232 / 96], rtol=1e-6)
        self.assertEqual(seen_high[1], 1.0)  # the robot's disk

    def test_euclidean_and_position_channels(self):
        names, low, high, seen_low, seen_high = self.episode_extremes(
            [("use_distance_to_receptacle_channel", "true"), ("use_shortest_path_to_receptacle_channel", "false"),
             ("use_position_channel", "true"), ("position_channel_scale", 0.5)])
        self.assertEqual(names, ["overhead_map", "robot", "shortest_path_from_robot", "distance_to_receptacle",
                                 "position_x", "position_y"])
        np.testing.assert_allclose(high[3], 0.25 * np.hypot(184, 232) / 96 / np.sqrt(2), rtol=1e-6)
        # The position channels reach their bounds: the crop's left column and top row.
        np.testing.assert_array_equal(low[4:], [-0.25, -0.25])
        np.testing.assert_array_equal(high[4:], [0.25, 0.25])
        self.assertEqual((seen_low[4], seen_high[5]), (-0.25, 0.25))


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--server-binary", required=True)
    parser.add_argument("--stubs", help="directory of the generated sam/v1 Python stubs (SAM_PYTHON_STUBS)")
    ARGS, rest = parser.parse_known_args()
    if ARGS.stubs:
        os.environ["SAM_PYTHON_STUBS"] = ARGS.stubs
    os.environ.pop("SAM_TOKEN", None)
    sys.path.insert(0, os.path.join(REPO, "scripts", "python"))
    unittest.main(argv=[sys.argv[0], "-v", *rest])


if __name__ == "__main__":
    main()
