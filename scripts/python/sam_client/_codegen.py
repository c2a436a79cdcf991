"""Generates the sam.v1 Python messages and gRPC stubs (standard library only).

Used twice: by setup.py at build time (the stubs go into the built package as
sam_client/_generated/), and by sam_client._proto at import time in a source checkout (the
stubs go into a cache folder keyed by the proto's hash). Both run protoc with
grpc_python_plugin (Debian: protobuf-compiler, protobuf-compiler-grpc), or grpcio-tools'
`python -m grpc_tools.protoc` where that is what is installed.

The generated code is the `sam.v1` package; here it lives inside sam_client, so two lines are
rewritten: the gRPC module imports its messages relatively, and the messages carry their real
module name.
"""
from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import List, Optional

PROTO_FILE = "sam/v1/environment.proto"  # relative to the import root (the repository's proto/)
PACKAGE = "sam_client._generated"
MODULES = ("environment_pb2.py", "environment_pb2_grpc.py")
HASH_FILE = "PROTO_SHA256"


class CodegenError(RuntimeError):
    pass


def find_proto_root(package_dir: Optional[Path] = None) -> Optional[Path]:
    """The repository's proto/ import root: $SAM_PROTO_DIR, else ../../proto from scripts/python."""
    candidates = []
    if os.environ.get("SAM_PROTO_DIR"):
        candidates.append(Path(os.environ["SAM_PROTO_DIR"]))
    here = Path(package_dir) if package_dir else Path(__file__).resolve().parent  # .../scripts/python/sam_client
    candidates.append(here.parent.parent.parent / "proto")
    for root in candidates:
        if (root / PROTO_FILE).is_file():
            return root.resolve()
    return None


def proto_sha256(proto_root: Path) -> str:
    return hashlib.sha256((proto_root / PROTO_FILE).read_bytes()).hexdigest()


def _protoc_command() -> List[str]:
    protoc = os.environ.get("PROTOC") or shutil.which("protoc")
    plugin = os.environ.get("SAM_GRPC_PYTHON_PLUGIN") or shutil.which("grpc_python_plugin")
    if protoc and plugin:
        return [protoc, f"--plugin=protoc-gen-grpc_python={plugin}"]
    try:
        import grpc_tools  # noqa: F401  (pip's grpcio-tools)
        return [sys.executable, "-m", "grpc_tools.protoc"]
    except ImportError:
        pass
    missing = " and ".join(name for name, path in (("protoc", protoc), ("grpc_python_plugin", plugin))
                           if not path)
    raise CodegenError(f"{missing} not found on PATH: install Debian's protobuf-compiler and "
                       "protobuf-compiler-grpc (or pip's grpcio-tools)")


def _fix_imports(messages: str, services: str):
    """The generated sam.v1 code, moved to sam_client._generated."""
    services, count = re.subn(r"^from sam\.v1 import environment_pb2 as ", "from . import environment_pb2 as ",
                              services, flags=re.M)
    if count != 1:
        raise CodegenError("unexpected grpc_python_plugin output: no `from sam.v1 import environment_pb2`")
    # protoc >= 3.20 names the module in the builder call (older: in a module= argument).
    messages = messages.replace("'sam.v1.environment_pb2'", f"'{PACKAGE}.environment_pb2'")
    return messages, services


def generate(proto_root: Path, out_dir: Path) -> Path:
    """Writes environment_pb2.py, environment_pb2_grpc.py and PROTO_SHA256 into out_dir."""
    proto_root = Path(proto_root)
    out_dir = Path(out_dir)
    with tempfile.TemporaryDirectory(prefix="sam_client_codegen_") as tmp:
        command = _protoc_command() + [f"-I{proto_root}", f"--python_out={tmp}", f"--grpc_python_out={tmp}",
                                       str(proto_root / PROTO_FILE)]
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if result.returncode != 0:
            raise CodegenError(f"{' '.join(command)} failed:\n{result.stdout}")
        generated = Path(tmp) / "sam" / "v1"
        messages, services = _fix_imports((generated / MODULES[0]).read_text(), (generated / MODULES[1]).read_text())
        out_dir.mkdir(parents=True, exist_ok=True)
        for name, text in ((MODULES[0], messages), (MODULES[1], services), (HASH_FILE, proto_sha256(proto_root))):
            (out_dir / name).write_text(text)
    return out_dir


def generate_cached(proto_root: Path, cache_root: Path) -> Path:
    """generate() into cache_root/<proto hash>/ once; concurrent callers race safely."""
    digest = proto_sha256(proto_root)[:16]
    final = Path(cache_root) / f"stubs-{digest}"
    if all((final / name).is_file() for name in MODULES):
        return final
    Path(cache_root).mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".stubs-{digest}-", dir=cache_root))
    try:
        generate(proto_root, staging)
        try:
            os.rename(staging, final)
        except OSError:
            if not all((final / name).is_file() for name in MODULES):
                raise
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return final


if __name__ == "__main__":  # python3 sam_client/_codegen.py OUT_DIR
    root = find_proto_root()
    if root is None:
        sys.exit(f"{PROTO_FILE} not found: run from the repository or set SAM_PROTO_DIR")
    print(generate(root, Path(sys.argv[1] if len(sys.argv) > 1 else ".")))
