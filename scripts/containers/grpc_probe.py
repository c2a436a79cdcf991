#!/usr/bin/python3
"""Asks sam_env_servers what a Kubernetes gRPC probe and a client would: is it SERVING, and does it
want the token. Needs only python3-grpcio (raw bytes, no generated stubs).

  grpc_probe.py [--wait S] [--token-file F] ADDRESS...

For each address: polls grpc.health.v1.Health/Check until it answers SERVING (up to --wait seconds,
like a readiness probe); with --token-file also checks that sam.v1.Environment/GetServerInfo is
refused with UNAUTHENTICATED without the token and answered with it. Exit 0 when every address
passes, 1 otherwise, each address's result on a line.
"""
import argparse
import pathlib
import sys
import time

import grpc

SERVING = b"\x08\x01"  # HealthCheckResponse{status: SERVING}


def wait_serving(channel, wait_s):
    check = channel.unary_unary("/grpc.health.v1.Health/Check")
    deadline = time.monotonic() + wait_s
    last = "no answer"
    while True:
        try:
            reply = check(b"", timeout=5)
            if reply == SERVING:
                return None
            last = f"health answered {reply.hex()}"
        except grpc.RpcError as error:
            last = f"health: {error.code().name} {error.details()}"
        if time.monotonic() >= deadline:
            return f"not SERVING within {wait_s} s ({last})"
        time.sleep(1)


def check_token(channel, token):
    info = channel.unary_unary("/sam.v1.Environment/GetServerInfo")
    try:
        info(b"", timeout=10)
        return "GetServerInfo answered without the token"
    except grpc.RpcError as error:
        if error.code() != grpc.StatusCode.UNAUTHENTICATED:
            return f"GetServerInfo without the token: {error.code().name}, expected UNAUTHENTICATED"
    try:
        info(b"", timeout=10, metadata=(("authorization", f"Bearer {token}"),))
    except grpc.RpcError as error:
        return f"GetServerInfo with the token: {error.code().name} {error.details()}"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("addresses", nargs="+", metavar="ADDRESS", help="host:port")
    parser.add_argument("--wait", type=float, default=0, help="seconds to wait for SERVING (default: ask once)")
    parser.add_argument("--token-file", help="the servers' token: check it is required and accepted")
    args = parser.parse_args()
    token = pathlib.Path(args.token_file).read_text().strip() if args.token_file else None
    failed = False
    for address in args.addresses:
        with grpc.insecure_channel(address) as channel:
            problem = wait_serving(channel, args.wait)
            if problem is None and token is not None:
                problem = check_token(channel, token)
        failed |= problem is not None
        print(f"{address}: {problem or 'SERVING' + (', token required and accepted' if token else '')}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
