"""Build hook: generates the sam.v1 messages and gRPC stubs into the built package
(sam_client/_generated/) from the repository's proto/ (../../proto, or $SAM_PROTO_DIR).
Everything else is in pyproject.toml."""
import importlib.util
import shutil
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


def _codegen():
    spec = importlib.util.spec_from_file_location("_sam_codegen", HERE / "sam_client" / "_codegen.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# Commands that need a bdist_wheel: pip's metadata step (dist_info) and its wheels.
WHEEL_COMMANDS = ("dist_info", "bdist_wheel", "editable_wheel")


def _check_wheel_support():
    """Setuptools before 70.1 builds wheels only with the `wheel` package. An interpreter that
    lacks it (pyenv's, a plain venv) fails with "invalid command 'bdist_wheel'"; say what to use."""
    if not any(command in sys.argv for command in WHEEL_COMMANDS):
        return
    if importlib.util.find_spec("wheel") or importlib.util.find_spec("setuptools.command.bdist_wheel"):
        return
    import setuptools
    raise SystemExit(
        f"sam-client: {sys.executable} (setuptools {setuptools.__version__}) cannot build a wheel: it has no "
        "`wheel` package, and this setuptools needs it. Use Debian's interpreter, whose python3-wheel, "
        "python3-grpcio, python3-protobuf and python3-numpy the client builds and runs on: "
        "/usr/bin/python3 -m venv --system-site-packages .venv && "
        ".venv/bin/pip install --no-build-isolation ./scripts/python. "
        "Or, with this interpreter, install wheel, grpcio, protobuf and numpy into it first.")


class BuildPyWithStubs(build_py):
    def run(self):
        # pip builds in-tree: start from an empty build/lib/sam_client so that a module removed
        # from the source cannot linger in the wheel.
        shutil.rmtree(Path(self.build_lib) / "sam_client", ignore_errors=True)
        super().run()
        codegen = _codegen()
        proto_root = codegen.find_proto_root(HERE / "sam_client")
        if proto_root is None:
            raise SystemExit(f"sam-client: {codegen.PROTO_FILE} not found next to {HERE} (../../proto); "
                             "build from the repository checkout or set SAM_PROTO_DIR")
        out = Path(self.build_lib) / "sam_client" / "_generated"
        codegen.generate(proto_root, out)
        self.announce(f"generated sam.v1 stubs from {proto_root} into {out}", level=2)


_check_wheel_support()
setup(cmdclass={"build_py": BuildPyWithStubs})
