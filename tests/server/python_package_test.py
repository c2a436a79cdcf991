#!/usr/bin/python3
"""CI test of the installable Python client (scripts/python, package sam_client): a fresh
virtual environment (python3 -m venv --system-site-packages), `pip install --no-build-isolation
--no-deps scripts/python` (no network: Debian's setuptools and wheel), then, with the venv's
python, a real sam_env_server stepped through the installed package (SamEnv and SamVectorEnv).
And a plain venv (no wheel, as a foreign interpreter like pyenv's has) is told which
interpreter to build with.

    /usr/bin/python3 tests/server/python_package_test.py --server-binary build/server/service/sam_env_server
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGE_SOURCE = os.path.join(REPO, "scripts", "python")
TOKEN = "package-token"
ARGS = None


def clean_environment(**extra):
    env = {k: v for k, v in os.environ.items()
           if k not in ("SAM_PYTHON_STUBS", "SAM_PROTO_DIR", "SAM_CLIENT_CACHE", "SAM_TOKEN", "PYTHONPATH")}
    env.update(PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1", **extra)
    return env


def build_venv(workdir):
    venv = os.path.join(workdir, "venv")
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv], check=True)
    subprocess.run([os.path.join(venv, "bin", "pip"), "install", "--quiet", "--no-build-isolation", "--no-deps",
                    PACKAGE_SOURCE], check=True, env=clean_environment(), cwd=workdir)
    return venv


class InstalledPackageTest(unittest.TestCase):
    """Runs inside the venv (--inside-venv): everything imported comes from the installed package."""

    @classmethod
    def setUpClass(cls):
        # The server's default env is LargeColumns: the client must not override it.
        from sam_client.server_process import ServerProcess
        cls.server = ServerProcess(ARGS.server_binary, "--threads", "2", "--env", "LargeColumns", "--token", TOKEN,
                                   stderr=subprocess.DEVNULL)
        os.environ["SAM_TOKEN"] = TOKEN

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def test_imports_the_installed_package_and_its_built_in_stubs(self):
        import sam_client
        import sam_client.env
        self.assertTrue(sam_client.__file__.startswith(sys.prefix), sam_client.__file__)
        self.assertNotEqual(sys.prefix, sys.base_prefix)
        self.assertEqual(sam_client.env.STUBS_FROM, os.path.join(os.path.dirname(sam_client.__file__), "_generated"))
        self.assertEqual(sam_client.pb.StepRequest.__module__, "sam_client._generated.environment_pb2")

    def test_empty_env_name_is_the_servers_default(self):
        from sam_client import SamEnv
        with SamEnv(self.server.address) as env:
            self.assertEqual(env.server_info().default_env_name, "LargeColumns")
            self.assertEqual(env.env_name, "LargeColumns")
            self.assertEqual(env.config.env_name, "LargeColumns")
            self.assertEqual(env.config.num_cubes, 20)  # SmallEmpty has 10
            self.assertEqual(env.config.obstacle_config, "large_columns")
        with SamEnv(self.server.address, env_name="SmallEmpty") as env:
            self.assertEqual((env.env_name, env.config.num_cubes), ("SmallEmpty", 10))

    def test_spaces_from_the_spec(self):
        from sam_client import SamEnv
        with SamEnv(self.server.address, seed=0) as env:
            self.assertEqual(env.observation_space.shape, (4, 96, 96))
            self.assertEqual(env.observation_space.shape, tuple(env.env_spec.observation_shape))
            self.assertEqual(env.observation_space.dtype, np.float32)
            self.assertEqual(env.action_space.n, 96 * 96)
            self.assertEqual(env.action_space.n, env.env_spec.num_actions)
            self.assertTrue(env.action_space.contains(0) and env.action_space.contains(96 * 96 - 1))
            self.assertFalse(env.action_space.contains(96 * 96))
            env.action_space.seed(7)
            first = [int(env.action_space.sample()) for _ in range(5)]
            env.action_space.seed(7)
            self.assertEqual(first, [int(env.action_space.sample()) for _ in range(5)])
            self.assertTrue(env.observation_space.contains(env.observation_space.sample()))
            self.assertTrue(np.isfinite(env.observation_space.high).all())
            np.testing.assert_array_equal(env.observation_space.high[:2, 0, 0], [5 / 8, 1])

    def test_vector_env_through_the_installed_package(self):
        from sam_client import SamVectorEnv
        with SamVectorEnv([self.server.address], 2, seed=0) as envs:
            obs, _ = envs.reset(seed=0)
            self.assertEqual((obs.shape, envs.env_name), ((2, 4, 96, 96), "LargeColumns"))
            obs, rewards, terminated, truncated, infos = envs.step(envs.action_space.sample())
            self.assertEqual(infos["steps"].tolist(), [1, 1])

    def test_random_episode_through_the_env(self):
        from sam_client import SamEnv
        with SamEnv(self.server.address, overrides=[("inactivity_cutoff", "25")], seed=1) as env:
            obs, info = env.reset(seed=1)
            self.assertIsInstance(obs, np.ndarray)
            self.assertEqual((obs.shape, obs.dtype), ((4, 96, 96), np.float32))
            self.assertTrue(env.observation_space.contains(obs))
            self.assertEqual(info["steps"], 0)
            env.action_space.seed(1)
            terminated = truncated = False
            steps = 0
            while not (terminated or truncated) and steps < 60:
                obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
                steps += 1
                self.assertEqual((obs.shape, obs.dtype), ((4, 96, 96), np.float32))
                self.assertIs(type(reward), float)
                self.assertIs(type(terminated), bool)
                self.assertIs(type(truncated), bool)
                self.assertEqual(info["steps"], steps)
            self.assertTrue(terminated or truncated, "inactivity_cutoff 25 ends the episode")

    def test_reset_with_a_seed_repeats_the_observation(self):
        from sam_client import SamEnv
        with SamEnv(self.server.address, seed=3) as env:
            first, _ = env.reset(seed=11)
            env.step(48 * 96 + 48)
            again, _ = env.reset(seed=11)
            np.testing.assert_array_equal(first, again)
            other, _ = env.reset(seed=12)
            self.assertFalse(np.array_equal(first, other))

    def test_reset_rejects_unknown_options(self):
        from sam_client import SamEnv
        with SamEnv(self.server.address) as env:
            with self.assertRaises(ValueError):
                env.reset(options={"bogus": 1})

    def test_console_script(self):
        script = os.path.join(sys.prefix, "bin", "sam-random-episode")
        help_text = subprocess.run([script, "--help"], check=True, stdout=subprocess.PIPE, text=True).stdout
        self.assertIn("--token-file", help_text)
        token_file = os.path.join(ARGS.workdir, "token")
        with open(token_file, "w") as f:
            f.write(TOKEN + "\n")
        env = {k: v for k, v in os.environ.items() if k != "SAM_TOKEN"}
        out = subprocess.run([script, "--address", self.server.address, "--token-file", token_file,
                              "--max-steps", "3", "--seed", "2"],
                             check=True, stdout=subprocess.PIPE, text=True, env=env).stdout
        self.assertTrue(out.startswith("LargeColumns seed 2: 3 steps"), out)
        refused = subprocess.run([script, "--address", self.server.address, "--max-steps", "1"],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        self.assertNotEqual(refused.returncode, 0)
        self.assertIn("UNAUTHENTICATED", refused.stderr)


    @unittest.skipIf(shutil.which("openssl") is None, "needs openssl")
    def test_tls_with_a_root_certificate_file(self):
        from sam_client import SamEnv, SamVectorEnv
        from sam_client.server_process import ServerProcess
        cert, key = (os.path.join(ARGS.workdir, name) for name in ("cert.pem", "key.pem"))
        subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", cert,
                        "-days", "1", "-subj", "/CN=localhost", "-addext", "subjectAltName=DNS:localhost,IP:127.0.0.1"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with ServerProcess(ARGS.server_binary, "--threads", "1", "--tls-cert", cert, "--tls-key", key,
                           stderr=subprocess.DEVNULL) as server:
            with SamEnv(server.address, tls_root_certs=cert) as env:  # a path; PEM bytes work too
                self.assertEqual(env.reset(seed=0)[0].shape, (4, 96, 96))
            with open(cert, "rb") as f:
                pem = f.read()
            with SamVectorEnv([server.address, server.address], 2, tls_root_certs=pem,
                              tls_server_name="localhost") as envs:
                self.assertEqual(envs.reset(seed=0)[0].shape, (2, 4, 96, 96))

    def test_source_checkout_generates_its_stubs_on_first_use(self):
        # Not installed: `python3 -m sam_client.random_episode` from scripts/python generates the
        # stubs from ../../proto into $SAM_CLIENT_CACHE and defaults to the server's env.
        cache = os.path.join(ARGS.workdir, "source-cache")
        out = subprocess.run(["/usr/bin/python3", "-m", "sam_client.random_episode", "--address", self.server.address,
                              "--max-steps", "2"], cwd=PACKAGE_SOURCE, check=True, stdout=subprocess.PIPE, text=True,
                             env=clean_environment(SAM_CLIENT_CACHE=cache, SAM_TOKEN=TOKEN)).stdout
        self.assertTrue(out.startswith("LargeColumns seed 0: 2 steps"), out)
        generated = [name for name in os.listdir(cache) if name.startswith("stubs-")]
        self.assertEqual(len(generated), 1, generated)
        self.assertTrue(os.path.isfile(os.path.join(cache, generated[0], "environment_pb2_grpc.py")))


class SourceCheckoutWithoutStubsTest(unittest.TestCase):
    """The package's source copied where no proto and no build are: --help still works, and
    using it says how to get the stubs."""

    def test_help_works_and_the_error_says_what_to_do(self):
        lonely = os.path.join(ARGS.workdir, "lonely")
        shutil.copytree(os.path.join(PACKAGE_SOURCE, "sam_client"), os.path.join(lonely, "sam_client"),
                        ignore=shutil.ignore_patterns("__pycache__", "*_pb2*.py", "PROTO_SHA256"))
        env = clean_environment(SAM_CLIENT_CACHE=os.path.join(ARGS.workdir, "lonely-cache"))
        command = ["/usr/bin/python3", "-m", "sam_client.random_episode"]
        shown = subprocess.run(command + ["--help"], cwd=lonely, env=env, stdout=subprocess.PIPE, text=True)
        self.assertEqual(shown.returncode, 0)
        self.assertIn("--address", shown.stdout)
        failed = subprocess.run(command + ["--max-steps", "1"], cwd=lonely, env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertNotEqual(failed.returncode, 0)
        self.assertIn("pip install", failed.stderr)
        self.assertNotIn("Traceback", failed.stderr)


class NoWheelInterpreterTest(unittest.TestCase):
    """An interpreter without `wheel` (a plain venv, as pyenv's python3 gives): the build says
    which interpreter to use instead of setuptools' "invalid command 'bdist_wheel'"."""

    def test_the_build_names_the_interpreter_to_use(self):
        workdir = tempfile.mkdtemp(prefix="no_wheel_", dir=ARGS.workdir)
        try:
            venv = os.path.join(workdir, "venv")
            subprocess.run(["/usr/bin/python3", "-m", "venv", venv], check=True)  # pip and setuptools, no wheel
            python = os.path.join(venv, "bin", "python")
            can_build_wheels = ("import importlib.util as u; "
                                "exit(0 if u.find_spec('wheel') or u.find_spec('setuptools.command.bdist_wheel') else 1)")
            if subprocess.run([python, "-c", can_build_wheels]).returncode == 0:
                self.skipTest("a plain venv of /usr/bin/python3 builds wheels here")
            result = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--no-deps", PACKAGE_SOURCE],
                                    cwd=workdir, env=clean_environment(), stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, text=True)
            self.assertNotEqual(result.returncode, 0)
            self.assertIn(f"sam-client: {python} (setuptools", result.stdout)
            self.assertIn("/usr/bin/python3 -m venv --system-site-packages .venv", result.stdout)
            self.assertNotIn("invalid command 'bdist_wheel'", result.stdout)
        finally:
            shutil.rmtree(workdir, ignore_errors=True)


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--server-binary", required=True)
    parser.add_argument("--inside-venv", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--workdir", help=argparse.SUPPRESS)
    ARGS, rest = parser.parse_known_args()
    if ARGS.inside_venv:
        unittest.main(argv=[sys.argv[0], "-v", *rest])
        return
    workdir = tempfile.mkdtemp(prefix="sam_python_package_")
    try:
        venv = build_venv(workdir)
        # Run from the work folder so that nothing of the checkout is on sys.path.
        result = subprocess.run([os.path.join(venv, "bin", "python"), os.path.abspath(__file__),
                                 "--inside-venv", "--workdir", workdir,
                                 "--server-binary", os.path.abspath(ARGS.server_binary), *rest],
                                cwd=workdir, env=clean_environment())
        sys.exit(result.returncode)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    main()
