"""Fixtures for the SPARQL endpoint and console tests: a running `kbreg serve --http` (its
gRPC address in KBREG_ADDR, its HTTP address in KBREG_HTTP, as .ci/run sets them), the kbreg
binary (KBREG_BIN), and scratch agents forked through gRPC and deleted afterwards."""

import itertools
import os

import pytest

_counter = itertools.count()


@pytest.fixture(scope="session")
def http_address():
    addr = os.environ.get("KBREG_HTTP")
    if not addr:
        pytest.skip("set KBREG_HTTP (the address `kbreg serve --http` printed)")
    return addr


@pytest.fixture(scope="session")
def grpc_address():
    addr = os.environ.get("KBREG_ADDR")
    if not addr:
        pytest.skip("set KBREG_ADDR (the gRPC address of the same `kbreg serve`)")
    return addr


@pytest.fixture(scope="session")
def kb(grpc_address):
    from kbreg import Client

    client = Client(grpc_address, timeout=30)
    client.wait_ready()
    yield client
    client.close()


@pytest.fixture
def scratch(kb):
    """A fork of robot with a fresh name, deleted after the test."""
    name = f"http_{os.getpid()}_{next(_counter)}"
    kb.create_agent(name, fork_of="robot")
    yield name
    kb.delete_agent(name)


@pytest.fixture(scope="session")
def kbreg_bin():
    binary = os.environ.get("KBREG_BIN")
    if not binary:
        pytest.skip("set KBREG_BIN (the kbreg binary)")
    return binary
