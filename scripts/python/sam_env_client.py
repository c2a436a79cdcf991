"""Compatibility module: the client now lives in the sam_client package next to this file
(`pip install ./scripts/python`, then `from sam_client import SamEnv`). Kept so that
`from sam_env_client import SamEnv` with scripts/python on sys.path still works; it honours
SAM_PYTHON_STUBS as before, and otherwise finds or generates the stubs as sam_client does.
"""
import os
import sys

_here = os.path.dirname(os.path.abspath(__file__))
if _here not in sys.path:
    sys.path.insert(0, _here)

from sam_client.env import (SamEnv, info_to_dict, make_channel, observation_to_numpy, pb,  # noqa: E402,F401
                            pb_grpc)
