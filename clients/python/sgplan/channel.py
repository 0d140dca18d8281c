"""The gRPC channel to a server: plaintext or TLS, keepalive pings, message size limits, the bearer token."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional, Sequence, Tuple, Union

import grpc

# Rendered floors and long paths are large answers; the server's own request cap is --max-message-bytes.
DEFAULT_MAX_MESSAGE_BYTES = 256 << 20


@dataclass(frozen=True)
class Tls:
    """TLS to the server. Without `ca_file` the system's root certificates verify it; `cert_file` and
    `key_file` (both or neither) are the client's certificate for mutual TLS; `server_name` is the name to verify
    when the target is an IP address (e.g. "localhost")."""

    ca_file: Optional[str] = None
    cert_file: Optional[str] = None
    key_file: Optional[str] = None
    server_name: Optional[str] = None

    def __post_init__(self):
        if (self.cert_file is None) != (self.key_file is None):
            raise ValueError("Tls: give cert_file and key_file together, or neither")

    def credentials(self) -> grpc.ChannelCredentials:
        return grpc.ssl_channel_credentials(
            root_certificates=_read(self.ca_file), private_key=_read(self.key_file),
            certificate_chain=_read(self.cert_file))


@dataclass(frozen=True)
class Keepalive:
    """HTTP/2 keepalive pings, every `time_s` while a call is open.

    Behind a gRPC proxy such as nginx a ping is what makes the proxy deliver the reset of a stream whose replica
    died (README "Deployment"), so pings are on by default. `pings_without_data` caps the pings sent while the
    client itself sends nothing: sgplan-server keeps gRPC's default ping policy, which closes the connection
    (GOAWAY "too_many_pings", every call on it UNAVAILABLE) when more than two pings arrive while it sends
    nothing; a quiet stream pinged every second without the cap failed after 3 s. Hence the default cap of 2.
    nginx answers pings itself: behind it, `Keepalive.behind_proxy()` pings without a cap, as quiet Plan streams
    there need.
    """

    time_s: float = 10.0
    timeout_s: float = 5.0
    pings_without_data: int = 2

    @classmethod
    def behind_proxy(cls) -> "Keepalive":
        return cls(time_s=5.0, timeout_s=5.0, pings_without_data=0)

    def channel_options(self) -> list:
        return [("grpc.keepalive_time_ms", int(self.time_s * 1000)),
                ("grpc.keepalive_timeout_ms", int(self.timeout_s * 1000)),
                ("grpc.http2.max_pings_without_data", self.pings_without_data),
                ("grpc.keepalive_permit_without_calls", 0)]


def channel_options(keepalive: Optional[Keepalive], max_message_bytes: int,
                    extra: Sequence[Tuple[str, Any]] = ()) -> list:
    """Options of the channel; `extra` ones win over the defaults of the same name."""
    options = {"grpc.max_receive_message_length": max_message_bytes,
               "grpc.max_send_message_length": max_message_bytes,
               # Reconnect soon after a server comes back, so that retries find it (gRPC's default backoff grows
               # to two minutes).
               "grpc.initial_reconnect_backoff_ms": 200,
               "grpc.max_reconnect_backoff_ms": 2000}
    if keepalive is not None:
        options.update(keepalive.channel_options())
    options.update(dict(extra))
    return list(options.items())


def open_channel(target: str, tls: Union[Tls, bool, None], options: list) -> grpc.Channel:
    """A channel to `target` (HOST:PORT, or any gRPC target such as dns:///name:port); tls=True: system roots."""
    if tls is None or tls is False:
        return grpc.insecure_channel(target, options=options)
    settings = Tls() if tls is True else tls
    if settings.server_name:
        options = options + [("grpc.ssl_target_name_override", settings.server_name)]
    return grpc.secure_channel(target, settings.credentials(), options=options)


def bearer_metadata(token: Optional[str]) -> tuple:
    """Call metadata that carries the token. Sent per call rather than as call credentials, which gRPC refuses on
    plaintext channels, and servers on loopback may be plaintext with tokens."""
    if token is None:
        return ()
    if not token or token != token.strip() or any(c in token for c in "\r\n"):
        raise ValueError("token: a non-empty bearer token without surrounding blanks or line breaks")
    return (("authorization", f"Bearer {token}"),)


def _read(path: Optional[str]) -> Optional[bytes]:
    return None if path is None else Path(path).read_bytes()
