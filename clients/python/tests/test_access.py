"""Tokens and TLS: a server started with --tokens and --tls-cert/--tls-key (certificates made
here with the openssl command) answers a client that sends a valid token over TLS, turns away
one without, and refuses a call the token's role does not allow. Needs KBREG_BIN (the kbreg
binary) and openssl; skipped without them."""

import os
import shutil
import subprocess

import pytest

from kbreg import Client, PermissionDenied, Unauthenticated, add

READER = "reader-0123456789abcdef"
WRITER = "writer-0123456789abcdef"


def _openssl(*args, cwd):
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


def _pki(d):
    ec = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
    _openssl("req", "-x509", *ec, "-keyout", "ca.key", "-out", "ca.pem", "-days", "1",
             "-subj", "/CN=kbreg test CA", "-addext", "basicConstraints=critical,CA:TRUE",
             "-addext", "keyUsage=critical,keyCertSign", cwd=d)
    _openssl("req", *ec, "-keyout", "server.key", "-out", "server.csr", "-subj", "/CN=localhost", cwd=d)
    (d / "san.ext").write_text("subjectAltName=DNS:localhost,IP:127.0.0.1\n")
    _openssl("x509", "-req", "-in", "server.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
             "-CAcreateserial", "-out", "server.pem", "-days", "1", "-extfile", "san.ext", cwd=d)


@pytest.fixture(scope="module")
def secured(tmp_path_factory):
    binary = os.environ.get("KBREG_BIN")
    if not binary:
        pytest.skip("set KBREG_BIN (the kbreg binary) to start a server with tokens and TLS")
    if not shutil.which("openssl"):
        pytest.skip("the openssl command makes the test certificates")
    d = tmp_path_factory.mktemp("tls")
    _pki(d)
    tokens = d / "tokens"
    tokens.write_text(f"viewer read * {READER}\nplanner write robot {WRITER}\n")
    proc = subprocess.Popen(
        [binary, "serve", "--in-memory", "--addr", "127.0.0.1:0", "--tokens", str(tokens),
         "--tls-cert", str(d / "server.pem"), "--tls-key", str(d / "server.key")],
        stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline().strip()
    assert line.startswith("kbreg listening on "), line
    port = line.rsplit(":", 1)[1]
    yield f"localhost:{port}", d / "ca.pem"
    proc.terminate()
    proc.wait(timeout=10)


def test_a_token_over_tls(secured):
    address, ca = secured
    with Client(address, token=READER, tls_ca=ca) as c:
        c.wait_ready()
        assert [a.name for a in c.agents()] == ["human_0", "robot"]
        assert c.query("robot", "ASK { ?s ?p ?o }").boolean
        with pytest.raises(PermissionDenied, match="read role"):
            c.update("robot", [add("C1", "isInArea", "area_red")])
    with Client(address, token=WRITER, tls_ca=ca) as c:
        assert c.update("robot", [add("C1", "isInArea", "area_red")]) > 0
        assert [a.name for a in c.agents()] == ["robot"]
        with pytest.raises(PermissionDenied, match="human_0"):
            c.update("human_0", [add("C1", "isInArea", "area_red")])


def test_no_token_is_turned_away(secured):
    address, ca = secured
    with Client(address, token="", tls_ca=ca) as c:
        with pytest.raises(Unauthenticated):
            c.agents()
