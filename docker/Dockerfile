# sgplan-server image: a Release build stage from the project's own install script, and a slim runtime
# stage with only the binaries, the shared libraries they load and a gRPC health client for HEALTHCHECK.
#
#   podman build --format docker --network=host -f docker/Dockerfile -t localhost/sgplan:dev .
#   docker build -f docker/Dockerfile -t sgplan .
# (scripts/container-build.sh does the first, after making the base image without a registry.)
ARG BASE_IMAGE=debian:bookworm-slim

FROM ${BASE_IMAGE} AS build
ARG SGPLAN_JOBS=2
ENV DEBIAN_FRONTEND=noninteractive
# The package list changes less often than the code: its own layer keeps rebuilds fast.
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN bash /src/scripts/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DSGPLAN_BUILD_TESTS=OFF \
 && cmake --build /build -j"${SGPLAN_JOBS}" --target sgplan-server sgplan \
 && bash /src/docker/stage-runtime.sh /build/bin /opt/sgplan

FROM ${BASE_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# Exactly the Debian packages that own the libraries the binaries load (found by ldd in the build stage).
COPY --from=build /opt/sgplan/runtime-packages.txt /opt/sgplan/runtime-packages.txt
RUN apt-get update -qq \
 && xargs -a /opt/sgplan/runtime-packages.txt apt-get install -y -qq --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb /var/log/apt /var/log/dpkg.log \
 && groupadd --gid 10001 sgplan \
 && useradd --uid 10001 --gid sgplan --no-create-home --home-dir /var/lib/sgplan --shell /usr/sbin/nologin sgplan \
 && mkdir -p /data /var/lib/sgplan \
 && chown sgplan:sgplan /data /var/lib/sgplan
COPY --from=build /opt/sgplan /opt/sgplan
# Executable in git, so COPY keeps the mode (no --chmod: the classic docker builder lacks it).
COPY docker/healthcheck.sh /opt/sgplan/bin/sgplan-healthcheck

# Configuration is by environment (see `sgplan-server --help`); these are the in-container defaults.
# Only here does the server listen on every interface: the container's network is its boundary, so plaintext
# there is allowed explicitly (set SGPLAN_TLS_CERT/SGPLAN_TLS_KEY to serve TLS instead).
ENV PATH=/opt/sgplan/bin:$PATH \
    SGPLAN_LISTEN=0.0.0.0:50051 \
    SGPLAN_ALLOW_INSECURE_REMOTE=true \
    SGPLAN_DATA_ROOTS=/data:/opt/sgplan/share \
    SGPLAN_STATE_DIR=/var/lib/sgplan \
    SGPLAN_LOG_LEVEL=info
# /data: scene files LoadScene may read; /var/lib/sgplan: persistent state such as the LLM response cache.
VOLUME ["/data", "/var/lib/sgplan"]
USER sgplan:sgplan
WORKDIR /var/lib/sgplan
EXPOSE 50051
# Asks grpc.health.v1.Health on the port the server was told to listen on, over the transport it serves
# (plaintext, TLS or mTLS, with a token when health is private: see docker/healthcheck.sh).
HEALTHCHECK --interval=15s --timeout=7s --start-period=10s --retries=3 \
  CMD sgplan-healthcheck || exit 1
STOPSIGNAL SIGTERM
ENTRYPOINT ["/opt/sgplan/bin/sgplan-server"]
