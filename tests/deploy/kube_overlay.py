#!/usr/bin/env python3
"""The test's overlay of deploy/kubernetes for `podman play kube` (podman 4.3, Debian 12).

Reads the manifests kustomization.yaml lists and writes the Deployments, as a real cluster gets
them, with only what play kube needs changed:

- names prefixed (PREFIX-broker, ...) so that a run's pods are its own, and the image the test built;
- the broker's name resolves through hostAliases (play kube accepts a Service but its name does not
  resolve): --broker-ip IP maps the host of the ConfigMap's services.broker to the broker pod's
  address, so the broker is played first (--only broker) and the rest after (--except broker);
- volumes from host folders: the ConfigMap's config.yaml, the two Secrets' keys and the two claims
  (podman 4.3 writes a Secret volume's data undecoded and ignores a ConfigMap's subPath, and a
  claim is a fresh empty volume), at the same mount paths;
- Namespace, Service, Secret, ConfigMap and PersistentVolumeClaim documents left out: the folders
  stand for them.

--config-out writes the config the pods read: configs/local.yaml (what the in-process run of the
test reads) with the ConfigMap's services block, the in-cluster endpoints and key paths.
"""
import argparse
import pathlib
import sys
from urllib.parse import urlparse

import yaml

LEFT_OUT = {"Namespace", "Service", "Secret", "ConfigMap", "PersistentVolumeClaim"}


def fail(message):
    sys.exit(f"kube_overlay: {message}")


def load_manifests(directory):
    kustomization = yaml.safe_load((directory / "kustomization.yaml").read_text())
    documents = []
    for name in kustomization["resources"]:
        for document in yaml.safe_load_all((directory / name).read_text()):
            if document:
                documents.append((name, document))
    return documents


def config_map_services(documents):
    for _, document in documents:
        if document["kind"] == "ConfigMap" and "config.yaml" in document.get("data", {}):
            services = yaml.safe_load(document["data"]["config.yaml"]).get("services")
            if not services:
                fail("the ConfigMap's config.yaml has no services block")
            return services
    fail("no ConfigMap with a config.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--manifests", type=pathlib.Path, required=True)
    parser.add_argument("--prefix", required=True)
    parser.add_argument("--image", required=True)
    parser.add_argument("--host-config", required=True, help="host file mounted as /etc/travel/config.yaml")
    parser.add_argument("--server-keys", required=True, help="host folder of server.key, server.pub, allowed")
    parser.add_argument("--worker-keys", required=True, help="host folder of worker.key, server.pub")
    parser.add_argument("--data", required=True, help="host data root (mounted read-only)")
    parser.add_argument("--reports", required=True, help="host folder for the evaluator's reports")
    parser.add_argument("--only", action="append", default=[], help="component(s) to write")
    parser.add_argument("--except", dest="skip", action="append", default=[], help="component(s) to leave out")
    parser.add_argument("--broker-ip", help="address of the broker pod, for the others' hostAliases")
    parser.add_argument("--local-config", type=pathlib.Path, help="configs/local.yaml, for --config-out")
    parser.add_argument("--config-out", type=pathlib.Path, help="write the pods' config here and exit")
    parser.add_argument("--out", type=pathlib.Path, help="the play kube file to write")
    args = parser.parse_args()

    documents = load_manifests(args.manifests)
    services = config_map_services(documents)

    if args.config_out:
        local_text = args.local_config.read_text()
        if "services" in (yaml.safe_load(local_text) or {}):
            fail(f"{args.local_config} has a services block of its own; the overlay would repeat it")
        args.config_out.write_text(local_text.rstrip("\n") + "\n\n# From deploy/kubernetes/configmap.yaml:\n" +
                                   yaml.safe_dump({"services": services}, sort_keys=False))
        return

    volumes = {
        ("configMap", "travel-config"): {"hostPath": {"path": args.host_config, "type": "File"}},
        ("secret", "travel-server-keys"): {"hostPath": {"path": args.server_keys, "type": "Directory"}},
        ("secret", "travel-worker-keys"): {"hostPath": {"path": args.worker_keys, "type": "Directory"}},
        ("persistentVolumeClaim", "travel-data"): {"hostPath": {"path": args.data, "type": "Directory"}},
        ("persistentVolumeClaim", "travel-reports"): {"hostPath": {"path": args.reports, "type": "Directory"}},
    }
    broker_host = urlparse(services["broker"]).hostname

    out = []
    for source, document in documents:
        if document["kind"] in LEFT_OUT:
            continue
        if document["kind"] != "Deployment":
            fail(f"{source}: kind {document['kind']} is not known to the overlay")
        component = document["metadata"]["labels"]["component"]
        if (args.only and component not in args.only) or component in args.skip:
            continue
        document["metadata"]["name"] = f"{args.prefix}-{component}"
        document["metadata"].pop("namespace", None)
        pod = document["spec"]["template"]["spec"]
        for container in pod["containers"]:
            container["image"] = args.image
            for mount in container.get("volumeMounts", []):
                mount.pop("subPath", None)  # the host path is the file itself
        for volume in pod.get("volumes", []):
            for kind in ("configMap", "secret", "persistentVolumeClaim"):
                if kind in volume:
                    name = volume[kind].get("name") or volume[kind].get("secretName") or volume[kind].get("claimName")
                    if (kind, name) not in volumes:
                        fail(f"{source}: volume {volume['name']}: no host folder for {kind} {name}")
                    del volume[kind]
                    volume.update(volumes[(kind, name)])
        if args.broker_ip and component != "broker":
            pod["hostAliases"] = [{"ip": args.broker_ip, "hostnames": [broker_host]}]
        out.append(document)
    if not out:
        fail("no Deployment selected")
    args.out.write_text(yaml.safe_dump_all(out, sort_keys=False))


if __name__ == "__main__":
    main()
