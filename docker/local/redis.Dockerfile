# Redis for docker/compose.local.yaml: Debian's redis-server on the locally made Debian base, for hosts that cannot
# pull redis:7. Like the official image it works in /data and answers the compose network (protected mode off:
# the network is not published, only nginx's port is).
FROM debian:bookworm-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends redis-server \
 && rm -rf /var/lib/apt/lists/* \
 && mkdir -p /data \
 && printf '#!/bin/sh\nexec /usr/bin/redis-server "$@" --protected-mode no\n' >/usr/local/bin/redis-server \
 && chmod 0755 /usr/local/bin/redis-server
WORKDIR /data
CMD ["redis-server"]
