"""SamEnv: one environment instance on a sam_env_server (gRPC service sam.v1.Environment), as a
Gymnasium-style Env.

    from sam_client import SamEnv
    with SamEnv("127.0.0.1:50051", seed=0) as env:    # env_name="" = the server's --env
        obs, info = env.reset(seed=3)                  # float32 (C, H, W), e.g. (4, 96, 96)
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

`terminated` is true when every cube is gone (the episode's natural end), `truncated` when the
inactivity cutoff ended it. Errors raise grpc.RpcError with the contract's status codes (see
docs/SERVER.md). Where Gymnasium is installed SamEnv is a gymnasium.Env and its spaces are
gymnasium.spaces; otherwise sam_client.spaces' stand-ins.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

import grpc
import numpy as np

from . import _proto, spaces
from .observation_bounds import observation_bounds

pb, pb_grpc, STUBS_FROM = _proto.load()

DEFAULT_ADDRESS = "127.0.0.1:50051"

_INFO_FIELDS = (
    "ministeps", "distance", "cubes", "cumulative_cubes", "cumulative_distance",
    "cumulative_reward", "collision", "inactivity", "cubes_out_of_play", "nonmovement",
    "physics_steps", "steps",
)

if spaces.HAVE_GYMNASIUM:
    import gymnasium
    _EnvBase = gymnasium.Env
else:
    class StandInBase:
        """The part of gymnasium.Env and gymnasium.vector.VectorEnv that SamEnv and SamVectorEnv
        use where Gymnasium is not installed."""
        metadata: Dict[str, Any] = {"render_modes": []}
        render_mode = None
        spec = None
        _np_random: Optional[np.random.Generator] = None

        @property
        def np_random(self) -> np.random.Generator:
            if self._np_random is None:
                self._np_random = np.random.default_rng()
            return self._np_random

        def reset(self, *, seed: Optional[int] = None, options=None):
            if seed is not None:
                self._np_random = np.random.default_rng(seed)

        @property
        def unwrapped(self):
            return self

    _EnvBase = StandInBase


def observation_to_numpy(observation: "pb.Observation") -> np.ndarray:
    """The wire observation (float32 little-endian, C-H-W) as a (C, H, W) float32 array."""
    shape = (observation.channels, observation.height, observation.width)
    array = np.frombuffer(observation.data, dtype="<f4")
    if array.size != shape[0] * shape[1] * shape[2]:
        raise ValueError(f"observation has {array.size} floats; shape {shape} needs "
                         f"{shape[0] * shape[1] * shape[2]}")
    return array.reshape(shape).astype(np.float32, copy=False)


def info_to_dict(info: "pb.StepInfo") -> Dict[str, Any]:
    return {name: getattr(info, name) for name in _INFO_FIELDS}


def make_channel(address: str, tls_root_certs: Optional[bytes] = None,
                 tls_server_name: Optional[str] = None) -> grpc.Channel:
    if tls_root_certs is None:
        return grpc.insecure_channel(address)
    options = [("grpc.ssl_target_name_override", tls_server_name)] if tls_server_name else []
    return grpc.secure_channel(address, grpc.ssl_channel_credentials(tls_root_certs), options)


def read_token_file(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read().strip()


def read_root_certs(tls_root_certs: Union[bytes, str, os.PathLike, None]) -> Optional[bytes]:
    """PEM bytes as given, or read from a path; None (plaintext) stays None."""
    if isinstance(tls_root_certs, (str, os.PathLike)):
        with open(tls_root_certs, "rb") as f:
            return f.read()
    return tls_root_certs


def auth_metadata(token: Optional[str]) -> List[Tuple[str, str]]:
    """The call metadata for a bearer token (None: $SAM_TOKEN, when set)."""
    if token is None:
        token = os.environ.get("SAM_TOKEN") or None
    return [("authorization", f"Bearer {token}")] if token else []


def create_env_request(env_name: str = "", overrides: Optional[Iterable[Tuple[str, Any]]] = None,
                       seed: Optional[int] = None) -> "pb.CreateEnvRequest":
    request = pb.CreateEnvRequest()
    request.config.env_name = env_name
    for key, value in overrides or ():
        request.config.overrides.add(key=key, value=str(value))
    if seed is not None:
        request.seed = int(seed)
    return request


def observation_space(spec: "pb.EnvSpec", config: "pb.EnvConfig"):
    """A float32 Box of the spec's (C, H, W) with each channel's range (observation_bounds)."""
    low, high = observation_bounds(tuple(spec.observation_shape), list(spec.channel_names), config)
    return spaces.Box(low, high, shape=low.shape, dtype=np.float32)


class SamEnv(_EnvBase):
    """One environment instance on a sam_env_server.

    address: host:port of the server. env_name: a preset (SmallEmpty, SmallColumns,
    LargeColumns, LargeDivider); "" (the default) means the server's own --env, and
    `env.env_name` then says which one it is. overrides: (key, value) pairs applied after the
    preset. seed: the instance's seed (reset(seed=...) reseeds an episode). token: the server's
    bearer token, default $SAM_TOKEN. tls_root_certs: PEM bytes, or a path to a PEM file, for a
    TLS server; tls_server_name overrides the name checked in its certificate.
    """

    metadata: Dict[str, Any] = {"render_modes": []}

    def __init__(self, address: str = DEFAULT_ADDRESS, env_name: str = "",
                 overrides: Optional[Iterable[Tuple[str, Any]]] = None, seed: Optional[int] = None,
                 token: Optional[str] = None, timeout_s: float = 30.0,
                 tls_root_certs: Union[bytes, str, os.PathLike, None] = None,
                 tls_server_name: Optional[str] = None):
        self.address = address
        self._closed = True
        self._channel = make_channel(address, read_root_certs(tls_root_certs), tls_server_name)
        self._stub = pb_grpc.EnvironmentStub(self._channel)
        self._metadata = auth_metadata(token)
        self._timeout_s = timeout_s
        try:
            response = self._call(self._stub.CreateEnv, create_env_request(env_name, overrides, seed))
        except BaseException:
            self._channel.close()
            raise
        self._closed = False
        self.env_id: str = response.env_id
        self.env_spec = response.spec        # sam.v1.EnvSpec (`spec` is Gymnasium's EnvSpec slot)
        self.config = response.config        # the full resolved sam.v1.EnvConfig
        self.env_name: str = response.config.env_name  # the preset in use, the server's default included
        self.observation_shape = tuple(response.spec.observation_shape)
        self.channel_names = list(response.spec.channel_names)
        self.action_space_n: int = response.spec.num_actions
        self.action_kind = pb.ActionKind.Name(response.spec.action_kind)
        self.observation_space = observation_space(response.spec, response.config)
        self.action_space = spaces.Discrete(self.action_space_n)

    def _call(self, method, request):
        return method(request, timeout=self._timeout_s, metadata=self._metadata)

    def server_info(self) -> "pb.GetServerInfoResponse":
        return self._call(self._stub.GetServerInfo, pb.GetServerInfoRequest())

    def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[np.ndarray, Dict[str, Any]]:
        """A new episode: (observation, info). seed: the episode's seed (None: the instance's
        generator goes on). options: none are defined; unknown keys raise ValueError."""
        if options:
            raise ValueError(f"SamEnv.reset takes no options (got {sorted(options)})")
        super().reset(seed=seed)
        request = pb.ResetRequest(env_id=self.env_id)
        if seed is not None:
            request.seed = int(seed)
        response = self._call(self._stub.Reset, request)
        return observation_to_numpy(response.observation), info_to_dict(response.info)

    def step(self, action) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        """(observation, reward, terminated, truncated, info) after one action (an int in
        action_space; spatial actions are 96*i + j for pixel (i, j))."""
        response = self._call(self._stub.Step, pb.StepRequest(env_id=self.env_id, action=int(action)))
        terminated = bool(response.done and not response.truncated)
        return (observation_to_numpy(response.observation), float(response.reward), terminated,
                bool(response.truncated), info_to_dict(response.info))

    def render(self):
        return None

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

    def __exit__(self, *exc) -> bool:
        self.close()
        return False

    def __repr__(self) -> str:
        return f"<SamEnv {self.env_name} {self.env_id} on {self.address}>"
