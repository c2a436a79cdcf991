#!/usr/bin/python3
"""scripts/containers/kube_for_podman.py on the project's own manifests (docker/k8s/) and on manifests
it must refuse."""
import pathlib
import subprocess
import sys
import tempfile
import unittest

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
TOOL = ROOT / "scripts/containers/kube_for_podman.py"
MANIFESTS = [ROOT / "docker/k8s/env-server.yaml", ROOT / "docker/k8s/learner-job.yaml"]
FLAGS = "--set network=small --set total_timesteps=200"


def render(out, manifests, replicas=2):
    return subprocess.run([sys.executable, str(TOOL), "--out", str(out), "--replicas", str(replicas),
                           "--secret-dir", str(out / "secrets"), "--image-tag", "check", "--learner-flags", FLAGS,
                           *map(str, manifests)], capture_output=True, text=True)


def containers(spec):
    return spec.get("initContainers", []) + spec["containers"]


class ProjectManifests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = pathlib.Path(cls.tmp.name)
        cls.result = render(cls.out, MANIFESTS)
        cls.servers = list(yaml.safe_load_all((cls.out / "env-server.yaml").read_text()))
        cls.learner = list(yaml.safe_load_all((cls.out / "learner-job.yaml").read_text()))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_succeeds_and_names_every_change(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for change in ("replicas 4 -> 2", "pod anti-affinity removed", "played as Pod sam-learner",
                       "network alias 'sam-env'", "secret volume 'sam-token'"):
            self.assertIn(change, self.result.stdout)

    def test_deployment_has_the_replicas_and_no_anti_affinity(self):
        (deployment,) = self.servers
        self.assertEqual(deployment["kind"], "Deployment")
        self.assertEqual(deployment["spec"]["replicas"], 2)
        self.assertNotIn("affinity", deployment["spec"]["template"]["spec"])

    def test_container_ports_are_not_published_on_the_host(self):
        (container,) = self.servers[0]["spec"]["template"]["spec"]["containers"]
        self.assertNotIn("ports", container)
        self.assertIn("containerPort [50051] dropped", self.result.stdout)

    def test_headless_service_becomes_the_alias_of_its_pods(self):
        self.assertNotIn("Service", [d["kind"] for d in self.servers])
        self.assertEqual((self.out / "env-server.yaml.aliases").read_text(), "sam-env\n")
        self.assertEqual((self.out / "learner-job.yaml.aliases").read_text(), "")

    def test_job_becomes_a_pod_after_its_volume(self):
        self.assertEqual([d["kind"] for d in self.learner], ["PersistentVolumeClaim", "Pod"])
        pod = self.learner[1]
        self.assertEqual(pod["metadata"]["name"], "sam-learner")
        self.assertEqual(pod["spec"]["restartPolicy"], "Never")
        self.assertEqual([c["name"] for c in pod["spec"]["initContainers"]], ["find-env-servers"])
        self.assertTrue(pod["spec"]["containers"][0]["args"][-1].endswith(FLAGS))

    def test_token_is_a_directory_at_the_path_the_servers_read(self):
        for spec in (self.servers[0]["spec"]["template"]["spec"], self.learner[1]["spec"]):
            (volume,) = [v for v in spec["volumes"] if v["name"] == "sam-token"]
            self.assertEqual(volume, {"name": "sam-token", "hostPath": {
                "path": str(self.out / "secrets/sam-token"), "type": "Directory"}})
            for container in spec["containers"]:
                mounts = [m["mountPath"] for m in container["volumeMounts"] if m["name"] == "sam-token"]
                command = " ".join(container.get("args", []))
                self.assertIn(f"--token-file {mounts[0]}/token", command)

    def test_our_images_get_the_tag(self):
        images = [c["image"] for c in containers(self.servers[0]["spec"]["template"]["spec"])]
        images += [c["image"] for c in containers(self.learner[1]["spec"])]
        self.assertEqual(sorted(set(images)), ["localhost/sam-learner:check", "localhost/sam-server:check"])


class RefusedManifests(unittest.TestCase):
    def refuse(self, documents, message):
        with tempfile.TemporaryDirectory() as tmp:
            path = pathlib.Path(tmp) / "manifest.yaml"
            path.write_text(yaml.safe_dump_all(documents))
            result = render(pathlib.Path(tmp) / "out", [path])
        self.assertEqual(result.returncode, 2, result.stdout)
        self.assertIn(message, result.stderr)

    def deployment(self):
        return {"apiVersion": "apps/v1", "kind": "Deployment", "metadata": {"name": "d"},
                "spec": {"replicas": 1, "selector": {"matchLabels": {"app": "d"}},
                         "template": {"metadata": {"labels": {"app": "d"}},
                                      "spec": {"containers": [{"name": "c", "image": "sam-server:latest"}]}}}}

    def test_a_service_with_a_cluster_ip(self):
        service = {"kind": "Service", "metadata": {"name": "s"}, "spec": {"selector": {"app": "d"}}}
        self.refuse([self.deployment(), service], "only headless Services")

    def test_a_service_that_selects_nothing(self):
        service = {"kind": "Service", "metadata": {"name": "s"}, "spec": {"clusterIP": "None", "selector": {"app": "x"}}}
        self.refuse([self.deployment(), service], "matches no Deployment")

    def test_a_kind_podman_cannot_play(self):
        self.refuse([{"kind": "StatefulSet", "metadata": {"name": "s"}, "spec": {}}], "kind StatefulSet")


if __name__ == "__main__":
    unittest.main()
