#!/usr/bin/env python3
"""Checks deploy/ without a cluster or a container engine: by parsing only.

Kubernetes (deploy/kubernetes): every manifest parses, has a known kind, a name and the travel
namespace; kustomization.yaml lists exactly the manifest files; every Deployment's selector
matches its pod labels; every Service selects the pods of an existing Deployment and targets a
port that Deployment's container declares; every Secret, ConfigMap and PersistentVolumeClaim a
pod mounts exists (and so do the Secret / ConfigMap keys used); every volumeMount names a volume;
every container runs a real travel executable (from BIN_DIR) with flags that executable's
--help lists, and every file argument under /etc/travel is provided by a mounted volume.

systemd (deploy/systemd): every unit parses, its ExecStart runs a real travel executable with
known flags; `systemd-analyze verify` where available (with ExecStart pointed at BIN_DIR).

The configs embedded in the ConfigMap and deploy/systemd/config.yaml are checked by the real
config parser in tests/unit/deploy_configs_test.cpp.

Usage: check_deploy.py SOURCE_DIR BIN_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import yaml

KNOWN_KINDS = {"Namespace", "ConfigMap", "Secret", "PersistentVolumeClaim", "Deployment", "Service"}
errors = []


def error(where, what):
    errors.append(f"{where}: {what}")


_help_cache = {}


def flags_of(bin_dir, executable):
    """The --flags an executable's --help lists, or None when it is not a travel executable."""
    if executable in _help_cache:
        return _help_cache[executable]
    path = os.path.join(bin_dir, executable)
    flags = None
    if re.fullmatch(r"travel(-[a-z]+)?", executable) and os.access(path, os.X_OK):
        out = subprocess.run([path, "--help"], capture_output=True, text=True, timeout=30)
        flags = set(re.findall(r"(--[a-z][a-z0-9-]*)", out.stdout + out.stderr))
    _help_cache[executable] = flags
    return flags


def check_command(where, argv, bin_dir):
    if not argv:
        return error(where, "no command")
    executable = os.path.basename(argv[0])
    flags = flags_of(bin_dir, executable)
    if flags is None:
        return error(where, f"'{argv[0]}' is not a travel executable in {bin_dir}")
    for arg in argv[1:]:
        flag = arg.split("=", 1)[0]
        if flag.startswith("--") and flag not in flags:
            error(where, f"{executable} has no flag {flag} (see {executable} --help)")


def subset(selector, labels):
    return bool(selector) and all(labels.get(k) == v for k, v in selector.items())


def check_kubernetes(source_dir, bin_dir):
    base = os.path.join(source_dir, "deploy", "kubernetes")
    files = sorted(f for f in os.listdir(base) if f.endswith(".yaml") and f != "kustomization.yaml")
    docs = []
    for name in files:
        try:
            for doc in yaml.safe_load_all(open(os.path.join(base, name))):
                if doc is not None:
                    docs.append((name, doc))
        except yaml.YAMLError as e:
            error(name, f"does not parse: {e}")
    kustomization = yaml.safe_load(open(os.path.join(base, "kustomization.yaml")))
    listed = set(kustomization.get("resources", []))
    for missing in sorted(set(files) - listed):
        error("kustomization.yaml", f"does not list {missing}")
    for extra in sorted(listed - set(files)):
        error("kustomization.yaml", f"lists {extra}, which does not exist")

    by_kind = {}
    for name, doc in docs:
        kind = doc.get("kind")
        meta = doc.get("metadata") or {}
        where = f"{name}: {kind} {meta.get('name')}"
        if kind not in KNOWN_KINDS:
            error(where, f"unexpected kind {kind}")
            continue
        if not meta.get("name"):
            error(name, f"a {kind} without metadata.name")
        if kind != "Namespace" and meta.get("namespace") != "travel":
            error(where, "not in namespace travel")
        by_kind.setdefault(kind, {})[meta.get("name")] = (name, doc)
    if "travel" not in by_kind.get("Namespace", {}):
        error("deploy/kubernetes", "no Namespace travel")

    def data_keys(kind, obj_name):
        _, doc = by_kind[kind][obj_name]
        return set((doc.get("data") or {}).keys()) | set((doc.get("stringData") or {}).keys())

    for dep_name, (file, dep) in by_kind.get("Deployment", {}).items():
        where = f"{file}: Deployment {dep_name}"
        spec = dep.get("spec") or {}
        template = spec.get("template") or {}
        labels = (template.get("metadata") or {}).get("labels") or {}
        if not subset((spec.get("selector") or {}).get("matchLabels") or {}, labels):
            error(where, "spec.selector.matchLabels does not match the pod template's labels")
        if not isinstance(spec.get("replicas"), int) or spec["replicas"] < 1:
            error(where, "needs replicas: N (N >= 1)")
        pod = template.get("spec") or {}
        volumes = {}
        for volume in pod.get("volumes") or []:
            volumes[volume.get("name")] = volume
            if "secret" in volume:
                secret = volume["secret"].get("secretName")
                if secret not in by_kind.get("Secret", {}):
                    error(where, f"volume {volume['name']}: Secret {secret} does not exist")
            if "configMap" in volume:
                config_map = volume["configMap"].get("name")
                if config_map not in by_kind.get("ConfigMap", {}):
                    error(where, f"volume {volume['name']}: ConfigMap {config_map} does not exist")
            if "persistentVolumeClaim" in volume:
                claim = volume["persistentVolumeClaim"].get("claimName")
                if claim not in by_kind.get("PersistentVolumeClaim", {}):
                    error(where, f"volume {volume['name']}: PersistentVolumeClaim {claim} does not exist")
        containers = pod.get("containers") or []
        if not containers:
            error(where, "no containers")
        for container in containers:
            cwhere = f"{where} container {container.get('name')}"
            argv = list(container.get("command") or []) + [str(a) for a in container.get("args") or []]
            check_command(cwhere, argv, bin_dir)
            provided = {}  # mount path -> the files it provides (None: a directory of unknown files)
            for mount in container.get("volumeMounts") or []:
                volume = volumes.get(mount.get("name"))
                if volume is None:
                    error(cwhere, f"volumeMount {mount.get('name')} names no volume")
                    continue
                files = None
                if "secret" in volume and volume["secret"].get("secretName") in by_kind.get("Secret", {}):
                    files = data_keys("Secret", volume["secret"]["secretName"])
                if "configMap" in volume and volume["configMap"].get("name") in by_kind.get("ConfigMap", {}):
                    files = data_keys("ConfigMap", volume["configMap"]["name"])
                if "subPath" in mount:
                    if files is not None and mount["subPath"] not in files:
                        error(cwhere, f"subPath {mount['subPath']} is not a key of the volume {mount['name']}")
                    provided[mount["mountPath"]] = {""}
                else:
                    provided[mount["mountPath"]] = files
            for arg in argv[1:]:
                if not arg.startswith("/etc/travel/"):
                    continue
                ok = False
                for path, files in provided.items():
                    if arg == path and files == {""}:
                        ok = True
                    elif arg.startswith(path + "/") and (files is None or arg[len(path) + 1:] in files):
                        ok = True
                if not ok:
                    error(cwhere, f"{arg} is provided by no mounted volume")
            ports = {p.get("name") for p in container.get("ports") or []} | {
                p.get("containerPort") for p in container.get("ports") or []}
            dep.setdefault("_ports", set()).update(ports)

    for svc_name, (file, svc) in by_kind.get("Service", {}).items():
        where = f"{file}: Service {svc_name}"
        selector = (svc.get("spec") or {}).get("selector") or {}
        targets = [d for d in by_kind.get("Deployment", {}).values()
                   if subset(selector, ((d[1]["spec"]["template"].get("metadata") or {}).get("labels") or {}))]
        if not targets:
            error(where, f"selector {selector} matches no Deployment's pods")
            continue
        for port in (svc.get("spec") or {}).get("ports") or []:
            target = port.get("targetPort", port.get("port"))
            if not any(target in d[1].get("_ports", set()) for d in targets):
                error(where, f"targetPort {target} is no containerPort of the selected pods")
    return len(docs)


def parse_unit(path):
    sections, current = {}, None
    for raw in open(path):
        line = raw.strip()
        if not line or line.startswith(("#", ";")):
            continue
        if line.startswith("["):
            if not line.endswith("]"):
                error(path, f"bad section line {line!r}")
            current = line[1:-1]
            sections.setdefault(current, {})
            continue
        if "=" not in line or current is None:
            error(path, f"not KEY=VALUE in a section: {line!r}")
            continue
        key, value = line.split("=", 1)
        sections[current].setdefault(key.strip(), []).append(value.strip())
    return sections


def check_systemd(source_dir, bin_dir):
    base = os.path.join(source_dir, "deploy", "systemd")
    units = sorted(f for f in os.listdir(base) if f.endswith((".service", ".target")))
    for unit in units:
        sections = parse_unit(os.path.join(base, unit))
        if "Unit" not in sections or "Install" not in sections:
            error(unit, "needs [Unit] and [Install]")
        if unit.endswith(".service"):
            exec_start = sections.get("Service", {}).get("ExecStart", [])
            if len(exec_start) != 1:
                error(unit, "needs exactly one ExecStart")
                continue
            argv = exec_start[0].split()
            if not argv[0].startswith("/usr/local/bin/"):
                error(unit, f"ExecStart {argv[0]} is not under /usr/local/bin")
            check_command(unit, argv, bin_dir)
            if "@" in unit and "%i" not in open(os.path.join(base, unit)).read():
                error(unit, "a template unit that never uses its instance name %i")
    verified = "systemd-analyze not found: parse check only"
    analyze = shutil.which("systemd-analyze")
    if analyze:
        with tempfile.TemporaryDirectory() as tmp:
            names = []
            for unit in units:
                text = open(os.path.join(base, unit)).read().replace("/usr/local/bin/", bin_dir.rstrip("/") + "/")
                name = unit.replace("@.service", "@1.service")
                open(os.path.join(tmp, unit), "w").write(text)
                if name != unit:
                    shutil.copy(os.path.join(tmp, unit), os.path.join(tmp, name))
                names.append(os.path.join(tmp, name))
            out = subprocess.run([analyze, "verify", "--man=no", *names], capture_output=True, text=True, timeout=60,
                                 env={**os.environ, "SYSTEMD_UNIT_PATH": tmp + ":"})
            # Complaints about this machine (no user 'travel', no systemd as PID 1) are not the units'.
            problems = [l for l in (out.stdout + out.stderr).splitlines()
                        if l.strip() and not re.search(r"user|group|Failed to connect|System has not been booted|"
                                                       r"Failed to (prepare|create|set up)|Assertion|bus", l, re.I)]
            if problems:
                for line in problems:
                    error("systemd-analyze verify", line)
            verified = f"systemd-analyze verify: exit {out.returncode}, {len(problems)} problems"
    return len(units), verified


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    source_dir, bin_dir = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    manifests = check_kubernetes(source_dir, bin_dir)
    units, verified = check_systemd(source_dir, bin_dir)
    for e in errors:
        print("FAIL", e)
    print(f"{manifests} Kubernetes objects, {units} systemd units checked; {verified}; {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
