"""Build hook: generates the sam.v1 messages and gRPC stubs into the built package
(sam_client/_generated/) from the repository's proto/ (../../proto, or $SAM_PROTO_DIR).
Everything else is in pyproject.toml."""
import importlib.util
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent


def _codegen():
    spec = importlib.util.spec_from_file_location("_sam_codegen", HERE / "sam_client" / "_codegen.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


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


setup(cmdclass={"build_py": BuildPyWithStubs})
