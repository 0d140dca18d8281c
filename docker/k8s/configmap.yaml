# sgplan-server's configuration, by environment variable (see `sgplan-server --help` and README "Deployment").
apiVersion: v1
kind: ConfigMap
metadata:
  name: sgplan-config
  labels: {app.kubernetes.io/name: sgplan}
data:
  SGPLAN_LOG_LEVEL: info
  SGPLAN_LLM_BASE_URL: https://api.openai.com/v1
  SGPLAN_LLM_MODEL: gpt-4o
  # Every replica shares one response cache, so a translation made by one is a cache hit on the others.
  SGPLAN_LLM_CACHE_URL: redis://sgplan-redis:6379/0
  SGPLAN_REGISTRY_URL: redis://sgplan-redis:6379/0
  # Plan calls running at once per pod; match the CPU limit in deployment.yaml.
  SGPLAN_MAX_PLANS: "2"
  SGPLAN_MAX_PLAN_SECONDS: "600"
