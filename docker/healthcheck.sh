#!/bin/sh
# The image's HEALTHCHECK: asks grpc.health.v1.Health on the port the server listens on, over the transport
# the server was configured with (the same SGPLAN_* environment), so the check keeps working when the
# container serves TLS, mutual TLS or private health. Plaintext stays the default.
#   SGPLAN_TLS_CERT set         -> TLS; trusts SGPLAN_HEALTH_TLS_CA (default: SGPLAN_TLS_CERT itself, enough
#                                  for a self-signed certificate or a chain file that ends with its CA) and
#                                  verifies the name SGPLAN_HEALTH_TLS_SERVER_NAME (default localhost)
#   SGPLAN_TLS_CLIENT_CA set    -> also presents SGPLAN_HEALTH_TLS_CERT/_KEY (default: the server's own pair,
#                                  which must then allow client authentication)
#   SGPLAN_AUTH_PUBLIC_HEALTH=false -> sends a token: SGPLAN_HEALTH_TOKEN_FILE, else the first token of
#                                  SGPLAN_AUTH_TOKEN_FILE, else the first of SGPLAN_AUTH_TOKENS
set -eu
port="${SGPLAN_LISTEN:-127.0.0.1:50051}"
port="${port##*:}"
set -- --server "127.0.0.1:${port}"
if [ -n "${SGPLAN_TLS_CERT:-}" ]; then
  set -- "$@" --tls-ca "${SGPLAN_HEALTH_TLS_CA:-$SGPLAN_TLS_CERT}" \
    --tls-server-name "${SGPLAN_HEALTH_TLS_SERVER_NAME:-localhost}"
  if [ -n "${SGPLAN_TLS_CLIENT_CA:-}" ]; then
    set -- "$@" --tls-cert "${SGPLAN_HEALTH_TLS_CERT:-$SGPLAN_TLS_CERT}" \
      --tls-key "${SGPLAN_HEALTH_TLS_KEY:-${SGPLAN_TLS_KEY:-}}"
  fi
fi
case "${SGPLAN_AUTH_PUBLIC_HEALTH:-true}" in
  false | 0 | no)
    if [ -n "${SGPLAN_HEALTH_TOKEN_FILE:-}" ]; then
      set -- "$@" --token-file "$SGPLAN_HEALTH_TOKEN_FILE"
    elif [ -n "${SGPLAN_AUTH_TOKEN_FILE:-}" ]; then
      set -- "$@" --token-file "$SGPLAN_AUTH_TOKEN_FILE"
    elif [ -n "${SGPLAN_AUTH_TOKENS:-}" ]; then
      first="${SGPLAN_AUTH_TOKENS%%,*}"
      SGPLAN_TOKEN="$(printf '%s' "$first" | tr -d ' \t\r\n')"
      export SGPLAN_TOKEN
    fi
    ;;
esac
exec sgplan "$@" health >/dev/null
