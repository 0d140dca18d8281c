# Overrides docker/compose.yaml on hosts that cannot pull from a registry: nginx, Redis, Python and Prometheus from
# images built on the locally made Debian base (docker/local/*.Dockerfile, built by scripts/compose-test.sh), and the
# sgplan image scripts/container-build.sh builds. With a registry, compose.yaml alone is the way to run it.
#   podman-compose -f docker/compose.yaml -f docker/compose.local.yaml --profile mock-llm up -d
services:
  sgplan:
    image: localhost/sgplan:dev
  nginx:
    image: localhost/sgplan-local-nginx:dev
  redis:
    image: localhost/sgplan-local-redis:dev
  mock-llm:
    image: localhost/sgplan-local-python:dev
  prometheus:
    image: localhost/sgplan-local-prometheus:dev
