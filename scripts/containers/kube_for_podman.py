#!/usr/bin/python3
"""Rewrites docker/k8s manifests into what `podman kube play` (podman 4.3, one node) can run.

Podman plays Pods, Deployments, PersistentVolumeClaims and ConfigMaps, nothing else. This tool keeps
every field it can play and replaces the rest with the nearest single-node equivalent, printing one
line per change so that the check's log says exactly where the played manifests differ:

  * Deployment: `replicas` set to --replicas (podman makes pods <name>-pod-0 ... -pod-N-1); the
    required pod anti-affinity on kubernetes.io/hostname is removed (one node holds every replica).
  * Service: dropped; headless Services become a network alias. Every pod of a Deployment it selects
    joins the network with the Service's name as alias, and podman's DNS (aardvark-dns) then answers
    that name with the address of every such pod, as a headless Service's DNS does. The aliases are
    written to <out>/<file>.aliases ("network-alias NAME" per line) for `--network NET:alias=NAME`.
  * Job: its pod template becomes a Pod of the Job's name (restartPolicy kept, init containers kept).
  * Secret volumes: a hostPath directory <secret-dir>/<secretName> (podman 4.3 crashes on secret
    volumes); the caller writes the secret's files there with the Secret's mode.
  * Container ports without a hostPort are dropped: podman 4.3 publishes them on the host (two
    replicas would collide there); the pods are reached at their own address, as in Kubernetes.
  * terminationGracePeriodSeconds is kept; podman does not play it (the caller passes `-t`).
  * Probes of kind grpc are kept; podman ignores them (readiness is not played at all), so the
    caller polls the same grpc.health.v1 service itself.
  * Images `sam-server:latest` and `sam-learner:latest` become localhost/<name>:<--image-tag>.
  * --learner-flags: appended to the sam_learner command line of every container that runs it
    through `/bin/sh -c "exec sam_learner ..."` (the check's budget).

Usage: kube_for_podman.py --out DIR --replicas N --secret-dir DIR [--image-tag T]
                          [--learner-flags "..."] MANIFEST...
"""
import argparse
import copy
import pathlib
import sys

import yaml

PLAYABLE = {"Pod", "Deployment", "PersistentVolumeClaim", "ConfigMap"}
OUR_IMAGES = ("sam-server", "sam-learner")


class ManifestError(Exception):
    pass


def pod_specs(doc):
    """The pod specs of a playable document (a Pod's spec, a Deployment's template spec)."""
    if doc["kind"] == "Pod":
        return [doc["spec"]]
    if doc["kind"] == "Deployment":
        return [doc["spec"]["template"]["spec"]]
    return []


def rewrite_pod_spec(spec, where, args, changes):
    if "terminationGracePeriodSeconds" in spec:
        changes.append(f"{where}: terminationGracePeriodSeconds {spec['terminationGracePeriodSeconds']} kept but "
                       "not played by podman; the check stops pods with the same grace (-t)")
    affinity = spec.get("affinity", {})
    if affinity.pop("podAntiAffinity", None) is not None:
        changes.append(f"{where}: pod anti-affinity removed (one node holds every replica)")
    if "affinity" in spec and not affinity:
        del spec["affinity"]
    for volume in spec.get("volumes", []):
        secret = volume.get("secret")
        if secret is None:
            continue
        directory = pathlib.Path(args.secret_dir) / secret["secretName"]
        del volume["secret"]
        volume["hostPath"] = {"path": str(directory), "type": "Directory"}
        changes.append(f"{where}: secret volume '{volume['name']}' (Secret {secret['secretName']}) "
                       f"-> hostPath {directory}")
    for container in spec.get("initContainers", []) + spec.get("containers", []):
        name, tag = container["image"].rsplit(":", 1) if ":" in container["image"] else (container["image"], "")
        if name in OUR_IMAGES:
            container["image"] = f"localhost/{name}:{args.image_tag}"
            if tag != args.image_tag:
                changes.append(f"{where}/{container['name']}: image {name}:{tag} -> {container['image']}")
        unpublished = [p["containerPort"] for p in container.get("ports", []) if "hostPort" not in p]
        if unpublished:
            container["ports"] = [p for p in container["ports"] if "hostPort" in p]
            if not container["ports"]:
                del container["ports"]
            changes.append(f"{where}/{container['name']}: containerPort {unpublished} dropped (podman 4.3 publishes "
                           "a containerPort on the host, where replicas would collide); pods are reached at "
                           "their own address on the network, as in Kubernetes")
        for probe_kind in ("readinessProbe", "livenessProbe", "startupProbe"):
            if "grpc" in container.get(probe_kind, {}):
                changes.append(f"{where}/{container['name']}: {probe_kind} (grpc) kept but not run by podman; "
                               "the check polls grpc.health.v1 itself")
        command = container.get("command", [])
        script_args = container.get("args", [])
        if args.learner_flags and command[-2:] == ["/bin/sh", "-c"] and script_args \
                and script_args[-1].lstrip().startswith("exec sam_learner"):
            script_args[-1] = script_args[-1].rstrip() + " " + args.learner_flags
            changes.append(f"{where}/{container['name']}: sam_learner gets {args.learner_flags}")


def convert(docs, args):
    """Returns (documents to play, network aliases, changes)."""
    services = [d for d in docs if d["kind"] == "Service"]
    out, changes, aliases = [], [], []
    for doc in docs:
        kind, name = doc["kind"], doc["metadata"]["name"]
        if kind == "Service":
            continue
        if kind == "Job":
            template = copy.deepcopy(doc["spec"]["template"])
            pod = {"apiVersion": "v1", "kind": "Pod",
                   "metadata": {"name": name, "labels": template.get("metadata", {}).get("labels", {})},
                   "spec": template["spec"]}
            changes.append(f"Job {name}: played as Pod {name} (podman has no Job controller; "
                           f"restartPolicy {pod['spec'].get('restartPolicy', 'Always')})")
            doc = pod
        elif kind not in PLAYABLE:
            raise ManifestError(f"{name}: kind {kind} has no podman equivalent here; "
                                f"playable kinds are {sorted(PLAYABLE)} plus Service and Job")
        if doc["kind"] == "Deployment":
            replicas = doc["spec"].get("replicas", 1)
            doc["spec"]["replicas"] = args.replicas
            if replicas != args.replicas:
                changes.append(f"Deployment {name}: replicas {replicas} -> {args.replicas}")
        for spec in pod_specs(doc):
            rewrite_pod_spec(spec, f"{doc['kind']} {doc['metadata']['name']}", args, changes)
        out.append(doc)
    for service in services:
        name, spec = service["metadata"]["name"], service["spec"]
        if spec.get("clusterIP") != "None":
            raise ManifestError(f"Service {name}: only headless Services (clusterIP: None) map to a network "
                                f"alias; got clusterIP {spec.get('clusterIP')!r}")
        selector = spec.get("selector", {})
        selected = [d for d in out if d["kind"] == "Deployment"
                    and selector.items() <= d["spec"]["template"]["metadata"].get("labels", {}).items()]
        if not selected:
            raise ManifestError(f"Service {name}: its selector {selector} matches no Deployment in the same file")
        aliases.append(name)
        changes.append(f"Service {name} (headless): network alias '{name}' on the pods of "
                       f"{', '.join(d['metadata']['name'] for d in selected)}")
    # Volumes and config maps before the pods that mount them.
    out.sort(key=lambda d: d["kind"] not in ("PersistentVolumeClaim", "ConfigMap"))
    return out, aliases, changes


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("manifests", nargs="+")
    parser.add_argument("--out", required=True)
    parser.add_argument("--replicas", type=int, required=True)
    parser.add_argument("--secret-dir", required=True)
    parser.add_argument("--image-tag", default="latest")
    parser.add_argument("--learner-flags", default="")
    args = parser.parse_args()
    if args.replicas < 1:
        parser.error(f"--replicas must be at least 1; got {args.replicas}")
    out_dir = pathlib.Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        for manifest in args.manifests:
            docs = [d for d in yaml.safe_load_all(open(manifest)) if d]
            played, aliases, changes = convert(docs, args)
            target = out_dir / pathlib.Path(manifest).name
            target.write_text(yaml.safe_dump_all(played, sort_keys=False))
            pathlib.Path(f"{target}.aliases").write_text("".join(f"{a}\n" for a in aliases))
            for change in changes:
                print(f"{manifest}: {change}")
    except ManifestError as error:
        print(f"kube_for_podman: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
