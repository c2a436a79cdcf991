"""ServerProcess: a sam_env_server child process on a free loopback port, for tests and
notebooks.

    with ServerProcess("build/server/service/sam_env_server", "--env", "LargeColumns") as server:
        env = SamEnv(server.address)
"""
import signal
import subprocess
from typing import Optional

READY_MARKER = "sam_env_server ready on "


class ServerProcess:
    """Starts `binary --host host --port 0 --stats-interval 0 *extra` and waits for its
    "sam_env_server ready on HOST:PORT" line; `address` is then that HOST:PORT."""

    def __init__(self, binary: str = "sam_env_server", *extra: str, host: str = "127.0.0.1", stderr=None):
        self.process = subprocess.Popen([binary, "--host", host, "--port", "0", "--stats-interval", "0", *extra],
                                        stdout=subprocess.PIPE, stderr=stderr, text=True)
        line = self.process.stdout.readline()
        if not line.startswith(READY_MARKER):
            self.process.kill()
            self.process.wait()
            raise RuntimeError(f"{binary} did not start: {line!r}")
        self.address: str = line[len(READY_MARKER):].strip()

    def stop(self, timeout_s: float = 20) -> Optional[int]:
        """SIGTERM (a clean shutdown) and its exit status."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
        status = self.process.wait(timeout=timeout_s)
        self.process.stdout.close()
        return status

    def __enter__(self) -> "ServerProcess":
        return self

    def __exit__(self, *exc) -> bool:
        self.stop()
        return False
