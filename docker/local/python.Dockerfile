# Python for docker/compose.local.yaml's replay LLM: Debian's python3 on the locally made Debian base, for hosts that
# cannot pull python:3.12-slim (docker/mock-llm/mock_llm.py needs only the standard library).
FROM debian:bookworm-slim
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends python3 \
 && rm -rf /var/lib/apt/lists/*
CMD ["python3"]
