# nginx for docker/compose.local.yaml: Debian's nginx-light on the locally made Debian base, for hosts that cannot
# pull nginx:1.25. compose.yaml mounts the same configuration into /etc/nginx/conf.d, which Debian's nginx.conf
# includes inside its http block as the official image's does.
FROM debian:bookworm-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nginx-light \
 && rm -rf /var/lib/apt/lists/* /etc/nginx/sites-enabled/default
STOPSIGNAL SIGQUIT
CMD ["nginx", "-g", "daemon off;"]
