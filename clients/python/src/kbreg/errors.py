"""Failed calls as exceptions named after the gRPC status code; the message names the bad
field or entity."""

from __future__ import annotations

import grpc


class KbregError(Exception):
    """A failed call: `code` is the gRPC status code name, `message` the server's message."""

    def __init__(self, code: str, message: str):
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message


class NotFound(KbregError):
    """Unknown agent, entity or cursor."""


class InvalidArgument(KbregError):
    """A malformed request; the message names the field."""


class FailedPrecondition(KbregError):
    """The agent is not at the expected version."""


class AlreadyExists(KbregError):
    """The agent name is taken."""


class DeadlineExceeded(KbregError):
    """The call's deadline ran out."""


class ResourceExhausted(KbregError):
    """A size or count limit of the server."""


class Unavailable(KbregError):
    """No server at the address (or it is shutting down)."""


class Unauthenticated(KbregError):
    """The server needs a token (`Client(token=...)`) and got none, or an unknown one."""


class PermissionDenied(KbregError):
    """The token's role or agents do not allow the call."""


_ERRORS = {
    grpc.StatusCode.NOT_FOUND: NotFound,
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgument,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPrecondition,
    grpc.StatusCode.ALREADY_EXISTS: AlreadyExists,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceeded,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhausted,
    grpc.StatusCode.UNAVAILABLE: Unavailable,
    grpc.StatusCode.UNAUTHENTICATED: Unauthenticated,
    grpc.StatusCode.PERMISSION_DENIED: PermissionDenied,
}


def _error(e: grpc.RpcError) -> KbregError:
    code = e.code() if hasattr(e, "code") else grpc.StatusCode.UNKNOWN
    message = e.details() if hasattr(e, "details") else str(e)
    return _ERRORS.get(code, KbregError)(code.name, message or "")
