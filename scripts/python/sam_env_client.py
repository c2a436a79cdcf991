"""Python client for sam_env_server (gRPC service sam.v1.Environment).

Uses Debian's python3-grpcio, python3-protobuf and python3-numpy, plus the stubs that protoc
and grpc_python_plugin generate from proto/sam/v1/environment.proto: the CMake build writes
them to <build>/generated/python (target sam_proto_python); `generate_stubs.sh OUT_DIR` makes
them without CMake. Point SAM_PYTHON_STUBS (or sys.path) at that directory.

    env = SamEnv("127.0.0.1:50051", env_name="SmallEmpty", seed=0)
    obs, info = env.reset(seed=3)        # obs: float32 numpy array, shape (4, 96, 96)
    obs, reward, terminated, truncated, info = env.step(env.action_space_n - 1)
    env.close()

Gymnasium conventions: `terminated` is true when every cube is gone (the episode's natural
end), `truncated` when the inactivity cutoff ended it. Errors raise grpc.RpcError with the
contract's status codes (see docs/SERVER.md).
"""
from __future__ import annotations

import os
import sys
from typing import Any, Dict, Iterable, Optional, Tuple

import grpc
import numpy as np

_stubs = os.environ.get("SAM_PYTHON_STUBS")
if _stubs and _stubs not in sys.path:
    sys.path.insert(0, _stubs)

from sam.v1 import environment_pb2 as pb  # noqa: E402  (generated)
from sam.v1 import environment_pb2_grpc as pb_grpc  # noqa: E402  (generated)

_INFO_FIELDS = (
    "ministeps", "distance", "cubes", "cumulative_cubes", "cumulative_distance",
    "cumulative_reward", "collision", "inactivity", "cubes_out_of_play", "nonmovement",
    "physics_steps", "steps",
)


def observation_to_numpy(observation: "pb.Observation") -> np.ndarray:
    """The wire observation (float32 little-endian, C-H-W) as a (C, H, W) float32 array."""
    shape = (observation.channels, observation.height, observation.width)
    array = np.frombuffer(observation.data, dtype="<f4")
    if array.size != shape[0] * shape[1] * shape[2]:
        raise ValueError(f"observation has {array.size} floats; shape {shape} needs "
                         f"{shape[0] * shape[1] * shape[2]}")
    return array.reshape(shape)


def info_to_dict(info: "pb.StepInfo") -> Dict[str, Any]:
    return {name: getattr(info, name) for name in _INFO_FIELDS}


def make_channel(address: str, tls_root_certs: Optional[bytes] = None,
                 tls_server_name: Optional[str] = None) -> grpc.Channel:
    if tls_root_certs is None:
        return grpc.insecure_channel(address)
    options = [("grpc.ssl_target_name_override", tls_server_name)] if tls_server_name else []
    return grpc.secure_channel(address, grpc.ssl_channel_credentials(tls_root_certs), options)


class SamEnv:
    """One environment instance on a sam_env_server, Gymnasium style."""

    def __init__(self, address: str = "127.0.0.1:50051", env_name: str = "",
                 overrides: Optional[Iterable[Tuple[str, str]]] = None, seed: Optional[int] = None,
                 token: Optional[str] = None, timeout_s: float = 30.0,
                 tls_root_certs: Optional[bytes] = None, tls_server_name: Optional[str] = None):
        self._channel = make_channel(address, tls_root_certs, tls_server_name)
        self._stub = pb_grpc.EnvironmentStub(self._channel)
        self._metadata = [("authorization", f"Bearer {token}")] if token else []
        self._timeout_s = timeout_s
        request = pb.CreateEnvRequest()
        request.config.env_name = env_name
        for key, value in overrides or ():
            request.config.overrides.add(key=key, value=str(value))
        if seed is not None:
            request.seed = seed
        response = self._call(self._stub.CreateEnv, request)
        self.env_id: str = response.env_id
        self.observation_shape = tuple(response.spec.observation_shape)
        self.channel_names = list(response.spec.channel_names)
        self.action_space_n: int = response.spec.num_actions
        self.action_kind = pb.ActionKind.Name(response.spec.action_kind)
        self.config = response.config
        self._closed = False

    def _call(self, method, request):
        return method(request, timeout=self._timeout_s, metadata=self._metadata)

    def server_info(self) -> "pb.GetServerInfoResponse":
        return self._call(self._stub.GetServerInfo, pb.GetServerInfoRequest())

    def reset(self, seed: Optional[int] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        request = pb.ResetRequest(env_id=self.env_id)
        if seed is not None:
            request.seed = seed
        response = self._call(self._stub.Reset, request)
        return observation_to_numpy(response.observation), info_to_dict(response.info)

    def step(self, action: int) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        response = self._call(self._stub.Step, pb.StepRequest(env_id=self.env_id, action=int(action)))
        info = info_to_dict(response.info)
        terminated = response.done and not response.truncated
        return (observation_to_numpy(response.observation), response.reward, terminated,
                response.truncated, info)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        try:
            self._call(self._stub.CloseEnv, pb.CloseEnvRequest(env_id=self.env_id))
        finally:
            self._channel.close()

    def __enter__(self) -> "SamEnv":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
