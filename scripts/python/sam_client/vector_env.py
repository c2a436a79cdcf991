"""SamVectorEnv: many environment instances on one or more sam_env_servers, stepped as one batch
with Gymnasium's vector API (gymnasium.vector.VectorEnv where Gymnasium is installed).

    from sam_client import SamVectorEnv
    with SamVectorEnv(["127.0.0.1:50051", "127.0.0.1:50052"], num_envs=8, seed=0) as envs:
        obs, infos = envs.reset(seed=0)                # float32 (8, 4, 96, 96)
        for _ in range(100):
            obs, rewards, terminated, truncated, infos = envs.step(envs.action_space.sample())

Instance i lives on addresses[i % len(addresses)]; each server gets one gRPC channel, and every
call of a batch is in flight at once (asynchronous unary calls), so the servers step the
instances in parallel (one worker per instance, docs/SERVER.md).

Auto-reset is Gymnasium's next-step mode (EnvPool's too): the step that ends an episode returns
that episode's final observation, reward, terminated/truncated and info; the next step() resets
that instance instead of stepping it (its action is ignored) and returns the new episode's first
observation, reward 0, terminated and truncated False and the reset's info (steps 0).

A server that stops answering (UNAVAILABLE, DEADLINE_EXCEEDED, CANCELLED) raises SamServerLost,
naming it and the instances it held; those instances are gone, so the vector env can only be
closed then (close() skips the lost server). Any other error of a call is the server's
grpc.RpcError (docs/SERVER.md's status codes). After a failed step(), reset() before stepping
again: the other instances of that batch did step.
"""
from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import grpc
import numpy as np

from . import spaces
from .env import (_INFO_FIELDS, auth_metadata, create_env_request, make_channel, observation_space,
                  observation_to_numpy, pb, pb_grpc, read_root_certs)

LOST_SERVER_CODES = (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.DEADLINE_EXCEEDED, grpc.StatusCode.CANCELLED)

if spaces.HAVE_GYMNASIUM:
    import gymnasium.vector
    _VectorEnvBase = gymnasium.vector.VectorEnv
    _NEXT_STEP = getattr(getattr(gymnasium.vector, "AutoresetMode", None), "NEXT_STEP", "NextStep")
else:
    from .env import StandInBase
    _NEXT_STEP = "NextStep"

    class _VectorEnvBase(StandInBase):
        closed = False

        def close(self, **kwargs) -> None:
            if self.closed:
                return
            self.close_extras(**kwargs)
            self.closed = True

        def close_extras(self, **kwargs) -> None:
            pass

        def __del__(self):
            if not getattr(self, "closed", True):
                self.close()


class SamServerLost(ConnectionError):
    """A server of a SamVectorEnv stopped answering; `address` names it, `instances` the indices
    of the instances it held that were in the failed batch, `code` the gRPC status."""

    def __init__(self, address: str, rpc: str, instances: Sequence[int], code: grpc.StatusCode, details: str):
        self.address, self.rpc, self.instances, self.code = address, rpc, list(instances), code
        super().__init__(
            f"sam_env_server {address} was lost during {rpc} of instance{'s' if len(instances) > 1 else ''} "
            f"{', '.join(map(str, instances))} ({code.name}: {details}); its instances are gone with it: "
            "close() this SamVectorEnv and make a new one on the servers that answer")


class _Server:
    def __init__(self, address: str, root_certs: Optional[bytes], server_name: Optional[str]):
        self.address = address
        self.channel = make_channel(address, root_certs, server_name)
        self.stub = pb_grpc.EnvironmentStub(self.channel)
        self.lost = False


def _parse_addresses(addresses: Union[str, Iterable[str]]) -> List[str]:
    listed = addresses.split(",") if isinstance(addresses, str) else list(addresses)
    listed = [a.strip() for a in listed]
    if not listed or any(not a for a in listed):
        raise ValueError(f"addresses must name at least one server, each HOST:PORT (a list, or one string "
                         f"separated by commas); got {addresses!r}")
    return listed


class SamVectorEnv(_VectorEnvBase):
    """num_envs instances over the servers at addresses (a list of HOST:PORT, or one string
    separated by commas), instance i on addresses[i % len(addresses)].

    env_name: a preset, "" = each server's --env (every instance must end up with the same spec and
    preset, else ValueError). overrides: (key, value) pairs after the preset, as for SamEnv. seed:
    instance i is created with seed + i (None: each server's default). token (default
    $SAM_TOKEN), timeout_s (per call), tls_root_certs (PEM bytes or a path) and tls_server_name
    as for SamEnv, the same for every server.
    """

    metadata: Dict[str, Any] = {"autoreset_mode": _NEXT_STEP, "render_modes": []}

    def __init__(self, addresses: Union[str, Iterable[str]], num_envs: int, env_name: str = "",
                 seed: Optional[int] = None, overrides: Optional[Iterable[Tuple[str, Any]]] = None,
                 token: Optional[str] = None, timeout_s: float = 30.0,
                 tls_root_certs: Union[bytes, str, os.PathLike, None] = None,
                 tls_server_name: Optional[str] = None):
        self.closed = True  # until every instance exists
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, not {num_envs!r}")
        listed = _parse_addresses(addresses)
        overrides = list(overrides or ())
        root_certs = read_root_certs(tls_root_certs)
        self.num_envs = int(num_envs)
        self._metadata = auth_metadata(token)
        self._timeout_s = timeout_s
        self._servers = [_Server(address, root_certs, tls_server_name) for address in listed]
        self._server_of = [self._servers[i % len(self._servers)] for i in range(self.num_envs)]
        self.instance_addresses: List[str] = [server.address for server in self._server_of]
        self.env_ids: List[Optional[str]] = [None] * self.num_envs

        requests = [create_env_request(env_name, overrides, None if seed is None else seed + i)
                    for i in range(self.num_envs)]
        try:
            created = self._gather("CreateEnv", [(server.stub.CreateEnv, request)
                                                 for server, request in zip(self._server_of, requests)],
                                   keep=lambda i, response: self.env_ids.__setitem__(i, response.env_id))
            self._check_same_kind(created)
        except BaseException:
            self._close_instances()
            raise
        first = created[0]
        self.env_spec = first.spec
        self.config = first.config
        self.env_name: str = first.config.env_name
        self.channel_names = list(first.spec.channel_names)
        self.action_kind = pb.ActionKind.Name(first.spec.action_kind)
        self.single_observation_space = observation_space(first.spec, first.config)
        self.single_action_space = spaces.Discrete(first.spec.num_actions)
        self.observation_space = spaces.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = spaces.batch_space(self.single_action_space, self.num_envs)
        self._observation_shape = tuple(first.spec.observation_shape)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._must_reset: Optional[str] = "step() before the first reset()"
        self.closed = False

    # --- the calls of one batch ------------------------------------------------------------

    def _gather(self, rpc: str, calls, keep=None) -> list:
        """Starts every (method, request) call at once and waits for all of them; then raises
        SamServerLost for a server that stopped answering, else the first other error.
        keep(i, response) runs for each call that succeeded, before anything is raised."""
        futures = [method.future(request, timeout=self._timeout_s, metadata=self._metadata)
                   for method, request in calls]
        responses, lost, failed = [None] * len(futures), {}, None
        for i, future in enumerate(futures):
            try:
                responses[i] = future.result()
            except grpc.RpcError as error:
                if error.code() in LOST_SERVER_CODES:
                    lost.setdefault(self._server_of[i].address, []).append((i, error))
                elif failed is None:
                    failed = error
                continue
            if keep is not None:
                keep(i, responses[i])
        for server in self._servers:
            if server.address in lost:
                server.lost = True
        if lost:
            address, errors = next(iter(lost.items()))
            first = errors[0][1]
            raise SamServerLost(address, rpc, [i for i, _ in errors], first.code(), first.details())
        if failed is not None:
            raise failed
        return responses

    def _check_same_kind(self, created) -> None:
        kinds = [(r.config.env_name, tuple(r.spec.observation_shape), tuple(r.spec.channel_names),
                  r.spec.num_actions, r.spec.action_kind) for r in created]
        if len(set(kinds)) > 1:
            per_server = {}
            for address, (env_name, shape, _, num_actions, _) in zip(self.instance_addresses, kinds):
                per_server.setdefault(address, f"{env_name} {list(shape)} with {num_actions} actions")
            raise ValueError("the instances of a SamVectorEnv must share one spec, but the servers gave "
                             + "; ".join(f"{a}: {k}" for a, k in per_server.items())
                             + " (name env_name, or start the servers with the same --env)")

    def _batch(self, responses, stepped: np.ndarray):
        observations = np.empty((self.num_envs, *self._observation_shape), dtype=np.float32)
        rewards = np.zeros(self.num_envs, dtype=np.float64)
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        for i, response in enumerate(responses):
            observation = observation_to_numpy(response.observation)
            if observation.shape != self._observation_shape:
                raise ValueError(f"instance {i} ({self.instance_addresses[i]}) sent an observation of shape "
                                 f"{observation.shape}; its spec says {self._observation_shape}")
            observations[i] = observation
            if stepped[i]:
                rewards[i] = response.reward
                truncated[i] = response.truncated
                terminated[i] = response.done and not response.truncated
        infos: Dict[str, Any] = {}
        every = np.ones(self.num_envs, dtype=bool)
        for name in _INFO_FIELDS:
            infos[name] = np.array([getattr(response.info, name) for response in responses])
            infos["_" + name] = every
        return observations, rewards, terminated, truncated, infos

    def _usable(self, what: str) -> None:
        if self.closed:
            raise RuntimeError(f"SamVectorEnv.{what}() after close()")
        lost = [server.address for server in self._servers if server.lost]
        if lost:
            raise RuntimeError(f"SamVectorEnv.{what}(): server {', '.join(lost)} was lost earlier, with its "
                               "instances; close() this SamVectorEnv and make a new one")

    # --- Gymnasium's vector API -------------------------------------------------------------

    def reset(self, *, seed: Union[int, Sequence[Optional[int]], None] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Resets every instance: (observations (num_envs, C, H, W), infos). seed: an int s
        seeds instance i's episode with s + i, a list gives one seed (or None) per instance,
        None lets each instance's generator go on. options: none are defined."""
        self._usable("reset")
        if options:
            raise ValueError(f"SamVectorEnv.reset takes no options (got {sorted(options)})")
        if seed is None or isinstance(seed, (int, np.integer)):
            seeds = [None if seed is None else int(seed) + i for i in range(self.num_envs)]
            super().reset(seed=None if seed is None else int(seed))
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"reset(seed=...) takes one seed per instance ({self.num_envs}), "
                                 f"an int or None; got {len(seeds)} seeds")
        requests = []
        for env_id, episode_seed in zip(self.env_ids, seeds):
            request = pb.ResetRequest(env_id=env_id)
            if episode_seed is not None:
                request.seed = int(episode_seed)
            requests.append(request)
        self._must_reset = "the last reset() failed"
        responses = self._gather("Reset", [(server.stub.Reset, request)
                                           for server, request in zip(self._server_of, requests)])
        observations, _, _, _, infos = self._batch(responses, np.zeros(self.num_envs, dtype=bool))
        self._autoreset[:] = False
        self._must_reset = None
        return observations, infos

    def step(self, actions) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        """One action per instance (an int array of shape (num_envs,), each in
        single_action_space): (observations, rewards, terminated, truncated, infos), each batched
        over the instances. An instance whose episode ended at the previous step is reset
        instead (next-step auto-reset, above)."""
        self._usable("step")
        if self._must_reset is not None:
            raise RuntimeError(f"SamVectorEnv.step(): call reset() first ({self._must_reset})")
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,) or not np.issubdtype(actions.dtype, np.integer):
            raise ValueError(f"step() takes one integer action per instance, shape ({self.num_envs},); "
                             f"got {actions.dtype} of shape {actions.shape}")
        n = self.single_action_space.n
        outside = np.flatnonzero((actions < 0) | (actions >= n))
        if outside.size:
            i = int(outside[0])
            raise ValueError(f"action {int(actions[i])} of instance {i} is outside [0, {n})")
        calls = []
        for i, (server, env_id) in enumerate(zip(self._server_of, self.env_ids)):
            if self._autoreset[i]:
                calls.append((server.stub.Reset, pb.ResetRequest(env_id=env_id)))
            else:
                calls.append((server.stub.Step, pb.StepRequest(env_id=env_id, action=int(actions[i]))))
        self._must_reset = "the last step() failed, some instances stepped"
        responses = self._gather("Step", calls)
        stepped = ~self._autoreset
        batch = self._batch(responses, stepped)
        self._autoreset = batch[2] | batch[3]
        self._must_reset = None
        return batch

    def close_extras(self, **kwargs) -> None:
        """Closes every instance (those of a lost server are gone already) and every channel."""
        self._close_instances()

    def _close_instances(self) -> None:
        calls = [(i, server, env_id) for i, (server, env_id) in enumerate(zip(self._server_of, self.env_ids))
                 if env_id is not None and not server.lost]
        futures = [(i, server.stub.CloseEnv.future(pb.CloseEnvRequest(env_id=env_id), timeout=self._timeout_s,
                                                   metadata=self._metadata)) for i, server, env_id in calls]
        failed = None
        for i, future in futures:
            try:
                future.result()
            except grpc.RpcError as error:
                # Gone already: its server stopped answering, or forgot it (--idle-timeout).
                if error.code() not in LOST_SERVER_CODES + (grpc.StatusCode.NOT_FOUND,) and failed is None:
                    failed = error
            self.env_ids[i] = None
        for server in self._servers:
            server.channel.close()
        if failed is not None:
            raise failed

    def __enter__(self) -> "SamVectorEnv":
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False

    def __repr__(self) -> str:
        servers = ", ".join(server.address for server in getattr(self, "_servers", ()))
        return f"<SamVectorEnv {getattr(self, 'env_name', '?')} x {self.num_envs} on {servers}>"
