"""Python client of sam_env_server: `SamEnv`, a Gymnasium-style environment over gRPC.

    from sam_client import SamEnv

Importing sam_client is cheap; the generated sam.v1 modules are found (or, in a source
checkout, generated) on first use of SamEnv, pb or pb_grpc — see sam_client._proto.
"""
__version__ = "0.1.0"

__all__ = ["SamEnv", "pb", "pb_grpc", "observation_to_numpy", "info_to_dict", "make_channel",
           "StubsNotFound", "spaces"]

from . import spaces  # noqa: E402
from ._proto import StubsNotFound  # noqa: E402


def __getattr__(name):
    if name in ("SamEnv", "pb", "pb_grpc", "observation_to_numpy", "info_to_dict", "make_channel", "env"):
        import importlib
        env = importlib.import_module(__name__ + ".env")  # not `from . import env`: that asks __getattr__ again
        return env if name == "env" else getattr(env, name)
    raise AttributeError(f"module 'sam_client' has no attribute {name!r}")
