"""Fixtures: a kbreg server (KBREG_ADDR of a running one, or KBREG_BIN to start one), a client,
and scratch agents forked from the bundled human_0 and deleted afterwards."""

import itertools
import os
import subprocess

import pytest

from kbreg import Client

_counter = itertools.count()


@pytest.fixture(scope="session")
def address():
    addr = os.environ.get("KBREG_ADDR")
    if addr:
        yield addr
        return
    binary = os.environ.get("KBREG_BIN")
    if not binary:
        pytest.skip("set KBREG_ADDR (a running `kbreg serve`) or KBREG_BIN (the kbreg binary)")
    proc = subprocess.Popen([binary, "serve", "--in-memory", "--addr", "127.0.0.1:0"], stdout=subprocess.PIPE, text=True)
    line = proc.stdout.readline().strip()
    assert line.startswith("kbreg listening on "), line
    yield line.removeprefix("kbreg listening on ")
    proc.terminate()
    proc.wait(timeout=10)


@pytest.fixture(scope="session")
def kb(address):
    client = Client(address, timeout=30)
    client.wait_ready()
    yield client
    client.close()


@pytest.fixture
def scratch(kb):
    """A fork of human_0 with a fresh name, deleted after the test."""
    name = f"pytest_{os.getpid()}_{next(_counter)}"
    kb.create_agent(name, fork_of="human_0")
    yield name
    kb.delete_agent(name)
