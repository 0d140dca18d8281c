"""The one exception type the client raises for a failed call: the gRPC status code and the server's message."""

from __future__ import annotations

import grpc


class SgplanError(Exception):
    """A ScenePlanner call that ended with a non-OK status.

    `code` is the grpc.StatusCode (e.g. grpc.StatusCode.NOT_FOUND), `code_name` its name ("NOT_FOUND"),
    `details` the server's message (it names the field or flag at fault), `method` the RPC ("LoadScene").
    """

    def __init__(self, method: str, code: grpc.StatusCode, details: str):
        self.method = method
        self.code = code
        self.details = details
        super().__init__(f"{method}: {code.name}: {details}")

    @property
    def code_name(self) -> str:
        return self.code.name

    @classmethod
    def from_rpc_error(cls, method: str, error: grpc.RpcError) -> "SgplanError":
        return cls(method, *status_of(error))


def status_of(error: grpc.RpcError) -> tuple:
    """(code, details) of what grpc raised; UNKNOWN for an error that carries no status."""
    code = error.code() if hasattr(error, "code") else None
    details = error.details() if hasattr(error, "details") else None
    return code or grpc.StatusCode.UNKNOWN, details or ""
