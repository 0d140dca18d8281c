# The LLM API key. Mounted as a file (SGPLAN_LLM_API_KEY_FILE), never put in the environment, so it does not
# show up in `kubectl describe pod` or process listings. Create it from a file rather than editing this one:
#   kubectl create secret generic sgplan-llm --from-file=api-key=./openai-api-key
apiVersion: v1
kind: Secret
metadata:
  name: sgplan-llm
  labels: {app.kubernetes.io/name: sgplan}
type: Opaque
stringData:
  api-key: set-me
