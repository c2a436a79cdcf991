#!/usr/bin/python3
"""Every shared library a shipped binary needs comes with its image's runtime set
(`scripts/setup.sh --runtime ROLE --list` and what those packages depend on), so an image build's ldd
check cannot fail for a library CI never saw. Reads the binaries' NEEDED entries (readelf), the package
of each (dpkg -S) and the set's dependency closure over the installed packages (dpkg-query).

  runtime_sets_test.py server=PATH... bridge=PATH... learner=PATH...
"""
import functools
import os
import pathlib
import subprocess
import sys
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BINARIES = {}  # role -> [binary paths], from the command line


def needed(binary):
    out = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True, check=True).stdout
    return [line.split("[", 1)[1].rstrip("]") for line in out.splitlines() if "(NEEDED)" in line]


@functools.lru_cache(maxsize=None)
def library_paths():
    """soname -> path, from the dynamic linker's cache (x86-64 entries)."""
    out = subprocess.run(["/sbin/ldconfig", "-p"], capture_output=True, text=True, check=True).stdout
    paths = {}
    for line in out.splitlines()[1:]:
        name, _, path = line.strip().partition(" => ")
        soname = name.split(" ", 1)[0]
        if "x86-64" in name or "64bit" in name:
            paths.setdefault(soname, path)
    return paths


def packages_of(paths):
    """path -> the Debian package that owns it (one dpkg -S for all; Debian 12 has merged /usr)."""
    candidates = {}
    for path in paths:
        for candidate in (path, os.path.realpath(path)):
            for spelling in (candidate, candidate.replace("/usr/lib/", "/lib/", 1)):
                candidates.setdefault(spelling, path)
    out = subprocess.run(["dpkg", "-S", *candidates], capture_output=True, text=True).stdout
    owners = {}
    for line in out.splitlines():
        package, _, owned = line.partition(": ")
        if owned in candidates:
            owners.setdefault(candidates[owned], package.split(":")[0])
    return owners


@functools.lru_cache(maxsize=None)
def installed_dependencies():
    """package -> the packages its Depends and Pre-Depends name (every alternative, virtual names
    resolved to their installed providers), over the installed packages: local, no apt lists needed."""
    out = subprocess.run(["dpkg-query", "-W", "-f", "${Package}\t${Depends}, ${Pre-Depends}\t${Provides}\n"],
                         capture_output=True, text=True, check=True).stdout
    named, providers = {}, {}
    for line in out.splitlines():
        package, depends, provides = line.split("\t")
        named[package] = [alternative.split("(")[0].split(":")[0].strip()
                          for clause in depends.split(",") for alternative in clause.split("|") if alternative.strip()]
        for virtual in provides.split(","):
            if virtual.strip():
                providers.setdefault(virtual.split("(")[0].strip(), []).append(package)
    return {package: sorted({p for name in names for p in ([name] if name in named else providers.get(name, []))})
            for package, names in named.items()}


@functools.lru_cache(maxsize=None)
def runtime_closure(role):
    listed = subprocess.run(["bash", str(ROOT / "scripts/setup.sh"), "--runtime", role, "--list"],
                            capture_output=True, text=True, check=True).stdout.split()
    dependencies = installed_dependencies()
    closure, todo = set(), list(listed)
    while todo:
        package = todo.pop()
        if package not in closure:
            closure.add(package)
            todo.extend(dependencies.get(package, []))
    return frozenset(closure)


class RuntimeSets(unittest.TestCase):
    def test_every_needed_library_is_in_the_role_set(self):
        self.assertEqual(sorted(BINARIES), ["bridge", "learner", "server"])
        for role, binaries in BINARIES.items():
            closure = runtime_closure(role)
            for binary in binaries:
                sonames = needed(binary)
                self.assertIn("libc.so.6", sonames, f"{binary}: readelf found no NEEDED entries")
                missing = [soname for soname in sonames if soname not in library_paths()]
                self.assertEqual(missing, [], f"{binary}: not in the dynamic linker's cache")
                owners = packages_of([library_paths()[soname] for soname in sonames])
                for soname in sonames:
                    package = owners.get(library_paths()[soname])
                    with self.subTest(role=role, binary=pathlib.Path(binary).name, library=soname):
                        self.assertIsNotNone(package, f"no Debian package owns {library_paths()[soname]}")
                        self.assertTrue(package in closure,
                                        f"{pathlib.Path(binary).name} needs {soname} from {package}, which "
                                        f"`setup.sh --runtime {role}` does not install: add it to that set")

    def test_a_library_outside_the_set_is_caught(self):
        # The server's set has no OpenCV: a server binary that needed it would fail the image build.
        opencv = library_paths()["libopencv_core.so.406"]
        self.assertEqual(packages_of([opencv])[opencv], "libopencv-core406")
        self.assertNotIn("libopencv-core406", runtime_closure("server"))
        self.assertIn("libopencv-core406", runtime_closure("bridge"))


if __name__ == "__main__":
    for argument in sys.argv[1:]:
        role, _, path = argument.partition("=")
        BINARIES.setdefault(role, []).append(path)
    unittest.main(argv=sys.argv[:1])
