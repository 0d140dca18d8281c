"""TLS and bearer tokens: a client with the server's CA and a token is served; without the token it gets
UNAUTHENTICATED; the channel's keepalive and size options are what the client promises."""

import subprocess

import grpc
import pytest

import processes

TOKEN = "python-client-test-token"


@pytest.fixture(scope="module")
def tls_server(paths, data_root, tmp_path_factory):
    directory = tmp_path_factory.mktemp("tls")
    cert, key = directory / "server.pem", directory / "server.key"
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2", "-subj",
                    "/CN=localhost", "-addext", "subjectAltName=DNS:localhost", "-keyout", str(key), "-out",
                    str(cert)], check=True, capture_output=True, timeout=60)
    tokens = directory / "tokens.txt"
    tokens.write_text(f"# the client tests' token\n{TOKEN}\n")
    process = processes.sgplan_server(paths.server_bin, directory / "server.log", "--data-root", data_root,
                                      "--tls-cert", cert, "--tls-key", key, "--auth-token-file", tokens)
    yield process.start(), cert
    process.stop()


def test_tls_with_a_token_is_served(sgplan, tls_server):
    server, cert = tls_server
    tls = sgplan.Tls(ca_file=str(cert), server_name="localhost")
    with sgplan.Client(server.address, token=TOKEN, tls=tls) as client:
        assert client.stats().uptime_s > 0
        info = client.load_scene(path="demo_scene.pb", scene_id="secure")
        assert client.get_scene("secure").digest == info.digest


def test_a_missing_or_wrong_token_is_unauthenticated(sgplan, tls_server):
    server, cert = tls_server
    tls = sgplan.Tls(ca_file=str(cert), server_name="localhost")
    for token in (None, "not-the-token"):
        with sgplan.Client(server.address, token=token, tls=tls) as client:
            with pytest.raises(sgplan.SgplanError) as raised:
                client.scenes()
        assert raised.value.code == grpc.StatusCode.UNAUTHENTICATED
        assert TOKEN not in raised.value.details


def test_plaintext_to_a_tls_server_is_unavailable_without_hanging(sgplan, tls_server):
    server, _ = tls_server
    with sgplan.Client(server.address, token=TOKEN, retry=None) as client:
        with pytest.raises(sgplan.SgplanError) as raised:
            client.stats(timeout_s=5)
    assert raised.value.code in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.DEADLINE_EXCEEDED)


def test_client_arguments_are_checked(sgplan):
    with pytest.raises(ValueError, match="bearer token"):
        sgplan.Client("127.0.0.1:1", token="two\nlines")
    with pytest.raises(ValueError, match="cert_file and key_file"):
        sgplan.Tls(cert_file="client.pem")


def test_channel_options_carry_keepalive_and_limits(sgplan):
    channel = sgplan.channel
    options = dict(channel.channel_options(sgplan.Keepalive(), channel.DEFAULT_MAX_MESSAGE_BYTES))
    assert options["grpc.keepalive_time_ms"] == 10000 and options["grpc.http2.max_pings_without_data"] == 2
    assert options["grpc.max_receive_message_length"] == 256 << 20
    proxied = dict(channel.channel_options(sgplan.Keepalive.behind_proxy(), 1 << 20,
                                           [("grpc.keepalive_time_ms", 2000)]))
    assert proxied["grpc.http2.max_pings_without_data"] == 0 and proxied["grpc.keepalive_time_ms"] == 2000
    assert "grpc.keepalive_time_ms" not in dict(channel.channel_options(None, 1 << 20))
