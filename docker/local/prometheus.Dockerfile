# Prometheus for docker/compose.local.yaml: Debian's prometheus on the locally made Debian base, for hosts that
# cannot pull prom/prometheus. Its command line is compose.yaml's, as for the official image.
FROM debian:bookworm-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends prometheus \
 && rm -rf /var/lib/apt/lists/* \
 && mkdir -p /prometheus \
 && chown prometheus:prometheus /prometheus
USER prometheus
WORKDIR /prometheus
ENTRYPOINT ["/usr/bin/prometheus"]
