"""The committed stubs are those the pinned generator makes from crates/server/proto/kbreg/v1."""

import importlib.util
import pathlib

import pytest

HERE = pathlib.Path(__file__).resolve().parent
PACKAGE = HERE.parent


def test_committed_stubs_are_current(tmp_path):
    pytest.importorskip("grpc_tools", reason="grpcio-tools is needed to regenerate the stubs")
    spec = importlib.util.spec_from_file_location("regenerate", PACKAGE / "regenerate.py")
    regenerate = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(regenerate)
    fresh = regenerate.generate(tmp_path)
    committed = PACKAGE / "src" / "kbreg" / "v1"
    assert [f.name for f in fresh] == sorted(f.name for f in committed.glob("*_pb2*.py*"))
    stale = [f.name for f in fresh if f.read_bytes() != (committed / f.name).read_bytes()]
    assert not stale, f"stale stubs {stale}: run `python clients/python/regenerate.py` and commit"


def test_stubs_import_with_the_installed_runtime():
    from kbreg.v1 import reg_pb2, reg_pb2_grpc

    assert reg_pb2.DESCRIPTOR.package == "kbreg.v1"
    assert hasattr(reg_pb2_grpc, "RegStub")
