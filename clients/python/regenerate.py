"""Regenerates the gRPC stubs of kbreg.v1 (src/kbreg/v1/*_pb2*.py) from crates/server/proto.

The stubs are committed so that `pip install ./clients/python` needs only grpcio and protobuf;
run this after changing a .proto (with the grpcio-tools version pinned below), and commit the
result. tests/test_stubs.py fails while the committed stubs differ from a fresh generation.

    pip install grpcio-tools==1.85.4 && python clients/python/regenerate.py
"""

import pathlib
import sys

GRPCIO_TOOLS = "1.85.4"
HERE = pathlib.Path(__file__).resolve().parent
PROTO_ROOT = HERE.parent.parent / "crates" / "server" / "proto"


def protos():
    """The .proto files of the API, relative to the proto root, sorted."""
    return sorted(str(p.relative_to(PROTO_ROOT)) for p in (PROTO_ROOT / "kbreg" / "v1").glob("*.proto"))


def generate(out_dir):
    """Writes the stubs under out_dir (as kbreg/v1/...); returns the files written."""
    from grpc_tools import protoc  # grpcio-tools, a development dependency
    import grpc_tools

    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    include = pathlib.Path(grpc_tools.__file__).parent / "_proto"
    args = [
        "grpc_tools.protoc",
        f"-I{PROTO_ROOT}",
        f"-I{include}",
        f"--python_out={out_dir}",
        f"--pyi_out={out_dir}",
        f"--grpc_python_out={out_dir}",
        *protos(),
    ]
    if protoc.main(args) != 0:
        raise RuntimeError("protoc failed: " + " ".join(args))
    return sorted((out_dir / "kbreg" / "v1").glob("*_pb2*.py*"))


if __name__ == "__main__":
    from importlib.metadata import version

    if version("grpcio-tools") != GRPCIO_TOOLS:
        print(f"warning: grpcio-tools {version('grpcio-tools')} is installed, the stubs are made with {GRPCIO_TOOLS}", file=sys.stderr)
    for f in generate(HERE / "src"):
        print(f.relative_to(HERE))
