# Prometheus for docker/compose.yaml's `metrics` profile: scrapes the HTTP door (/metrics) of every sgplan replica.
# The compose network's DNS answers the service name with one address per replica, so a replica added by scaling
# is scraped from the next refresh on, and one removed drops out.
global:
  scrape_interval: 5s
  evaluation_interval: 15s

scrape_configs:
  - job_name: sgplan
    metrics_path: /metrics
    dns_sd_configs:
      - names: [sgplan]
        type: A
        port: 8080
        refresh_interval: 5s
