# sgplan scaled out: N sgplan-server replicas behind nginx (gRPC round-robin, long stream timeouts), Redis as
# their shared workflow registry (so any replica answers any call of a workflow) and LLM response cache, and
# optionally the replay LLM for trying it without an API key and a Prometheus scraping every replica's /metrics.
#
#   docker compose -f docker/compose.yaml up --build                         # real LLM: set OPENAI_API_KEY
#   docker compose -f docker/compose.yaml --profile mock-llm up --build      # replay LLM, no key
#   docker compose -f docker/compose.yaml --profile metrics up --build       # + Prometheus on 127.0.0.1:9090
#   grpcurl -plaintext 127.0.0.1:50051 list                                  # clients talk to nginx only
#
# Settings come from the environment (or an .env file next to this one): SGPLAN_REPLICAS, SGPLAN_PORT,
# SGPLAN_LLM_BASE_URL, SGPLAN_LLM_MODEL, OPENAI_API_KEY, SGPLAN_SCENES_DIR, SGPLAN_MOCK_REPLIES,
# SGPLAN_PROMETHEUS_PORT.
name: sgplan

services:
  sgplan:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: sgplan:latest
    deploy:
      replicas: ${SGPLAN_REPLICAS:-3}
    environment:
      SGPLAN_LLM_BASE_URL: ${SGPLAN_LLM_BASE_URL:-http://mock-llm:8000/v1}
      SGPLAN_LLM_MODEL: ${SGPLAN_LLM_MODEL:-gpt-4o}
      OPENAI_API_KEY: ${OPENAI_API_KEY:-}
      SGPLAN_LLM_CACHE_URL: redis://redis:6379/0
      SGPLAN_REGISTRY_URL: redis://redis:6379/0
      SGPLAN_LOG_LEVEL: ${SGPLAN_LOG_LEVEL:-info}
      # The HTTP door (/metrics, JSON, the viewer) on the compose network only: nginx publishes gRPC alone.
      SGPLAN_HTTP_LISTEN: 0.0.0.0:8080
    volumes:
      # Scene files LoadScene may read, the same for every replica; each replica keeps its own /var/lib/sgplan.
      - ${SGPLAN_SCENES_DIR:-./scenes}:/data:ro
    expose:
      - "50051"
      - "8080"
    depends_on:
      redis:
        condition: service_healthy
    restart: unless-stopped
    stop_grace_period: 5s

  nginx:
    image: nginx:1.25
    ports:
      - "${SGPLAN_PORT:-50051}:50051"
    volumes:
      - ./nginx/compose.conf:/etc/nginx/conf.d/default.conf:ro
      - ./nginx/grpc-proxy.conf:/etc/nginx/sgplan/grpc-proxy.conf:ro
      - ./nginx/log-format.conf:/etc/nginx/sgplan/log-format.conf:ro
    depends_on:
      sgplan:
        condition: service_healthy
    restart: unless-stopped

  redis:
    image: redis:7
    # The workflow registry (keys without a TTL, kept in the append-only file across restarts) and the LLM
    # response cache (keys with a TTL): volatile-lru evicts only cache entries when memory is full.
    command: ["redis-server", "--save", "", "--appendonly", "yes", "--appendfsync", "everysec",
              "--maxmemory", "256mb", "--maxmemory-policy", "volatile-lru"]
    volumes:
      - redis-data:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 5
    restart: unless-stopped

  mock-llm:
    profiles: ["mock-llm"]
    image: python:3.12-slim
    command: ["python3", "/opt/mock-llm/mock_llm.py", "--listen", "0.0.0.0:8000",
              "--replies", "/opt/mock-llm/replies.json"]
    volumes:
      - ./mock-llm/mock_llm.py:/opt/mock-llm/mock_llm.py:ro
      - ${SGPLAN_MOCK_REPLIES:-./mock-llm/demo-replies.json}:/opt/mock-llm/replies.json:ro
    expose:
      - "8000"
    restart: unless-stopped

  prometheus:
    profiles: ["metrics"]
    image: prom/prometheus:v2.42.0
    command: ["--config.file=/etc/prometheus/prometheus.yml", "--storage.tsdb.path=/prometheus",
              "--storage.tsdb.retention.time=2d", "--web.listen-address=0.0.0.0:9090"]
    volumes:
      - ./prometheus/prometheus.yml:/etc/prometheus/prometheus.yml:ro
    ports:
      - "127.0.0.1:${SGPLAN_PROMETHEUS_PORT:-9090}:9090"
    depends_on:
      - sgplan
    restart: unless-stopped

volumes:
  redis-data:
