"""`kbreg console` in a pseudo-terminal: the line editor starts, shows its prompt, answers a
command and a query, completes a command with Tab, and leaves on `quit` — in embedded mode
and in client mode (`--connect`)."""

import os
import pty
import re
import select
import time

ANSI = re.compile(rb"\x1b\[[0-9;?]*[A-Za-z]|\x1b[=>]|\r")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class Pty:
    def __init__(self, argv, env):
        self.pid, self.fd = pty.fork()
        if self.pid == 0:
            os.execve(argv[0], argv, env)
        self.seen = b""

    def expect(self, text, timeout=20.0):
        """Reads until `text` appears on the screen (escape sequences removed)."""
        deadline = time.monotonic() + timeout
        want = text.encode()
        while want not in ANSI.sub(b"", self.seen):
            left = deadline - time.monotonic()
            assert left > 0, f"no {text!r} in {ANSI.sub(b'', self.seen)!r}"
            ready, _, _ = select.select([self.fd], [], [], left)
            if ready:
                try:
                    chunk = os.read(self.fd, 4096)
                except OSError:  # the child closed the terminal
                    chunk = b""
                assert chunk, f"the console exited before {text!r}: {ANSI.sub(b'', self.seen)!r}"
                self.seen += chunk
        screen = ANSI.sub(b"", self.seen).decode(errors="replace")
        self.seen = b""
        return screen

    def send(self, keys):
        os.write(self.fd, keys.encode())

    def wait(self, timeout=20.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                return os.waitstatus_to_exitcode(status)
            try:  # keep the terminal drained
                if select.select([self.fd], [], [], 0.1)[0]:
                    os.read(self.fd, 4096)
            except OSError:
                pass
        os.kill(self.pid, 9)
        raise AssertionError("the console did not quit")


def session(argv, tmp_path, agent):
    env = dict(os.environ, TERM="xterm", KBREG_HISTORY=str(tmp_path / "history"))
    console = Pty(argv, env)
    console.expect(f"kbreg({agent})> ")
    console.send("agents\r")
    assert f"* {agent}" in console.expect(f"kbreg({agent})> ")
    # a multi-line query ends at an empty line (one line at a time: the editor drops what
    # was typed ahead of its prompt)
    console.send("SELECT (COUNT(*) AS ?n)\r")
    console.expect("...> ")
    console.send("WHERE { ?c a :Cube }\r")
    console.expect("...> ")
    console.send("\r")
    screen = console.expect(f"kbreg({agent})> ")
    assert "1 row" in screen, screen
    # Tab completes a command
    console.send("descr\t")
    console.expect("describe")
    console.send(" C1\r")
    assert "isA Cube (asserted)" in console.expect(f"kbreg({agent})> ")
    console.send("quit\r")
    assert console.wait() == 0
    assert "describe C1" in (tmp_path / "history").read_text()


def test_embedded_console_in_a_terminal(kbreg_bin, tmp_path):
    files = [os.path.join(ROOT, f) for f in ("ontologies/common/tabletop.ttl", "ontologies/sorting/table.ttl", "ontologies/sorting/scene.ttl")]
    session([kbreg_bin, "console", "--load", *files], tmp_path, "robot")


def test_client_console_in_a_terminal(kbreg_bin, grpc_address, tmp_path):
    session([kbreg_bin, "console", "--connect", grpc_address], tmp_path, "robot")
