"""Python client of sam_env_server: `SamEnv`, a Gymnasium-style environment over gRPC, and
`SamVectorEnv`, many instances over many servers with Gymnasium's vector API.

    from sam_client import SamEnv, SamVectorEnv

Importing sam_client is cheap; the generated sam.v1 modules are found (or, in a source
checkout, generated) on first use of SamEnv, SamVectorEnv, pb or pb_grpc — see sam_client._proto.
"""
__version__ = "0.1.0"

__all__ = ["SamEnv", "SamVectorEnv", "SamServerLost", "pb", "pb_grpc", "observation_to_numpy", "info_to_dict",
           "make_channel", "StubsNotFound", "spaces"]

from . import spaces  # noqa: E402
from ._proto import StubsNotFound  # noqa: E402


_LAZY = {"env": "env", "SamEnv": "env", "pb": "env", "pb_grpc": "env", "observation_to_numpy": "env",
         "info_to_dict": "env", "make_channel": "env",
         "vector_env": "vector_env", "SamVectorEnv": "vector_env", "SamServerLost": "vector_env"}


def __getattr__(name):
    if name in _LAZY:
        import importlib
        module = importlib.import_module(f"{__name__}.{_LAZY[name]}")  # not `from . import env`: that asks __getattr__ again
        return module if name == _LAZY[name] else getattr(module, name)
    raise AttributeError(f"module 'sam_client' has no attribute {name!r}")
