# The shared LLM response cache: one Redis, memory only (a cache, not a database).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: sgplan-redis
  labels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: cache}
spec:
  replicas: 1
  selector:
    matchLabels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: cache}
  template:
    metadata:
      labels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: cache}
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 999
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: redis
          image: redis:7
          args: ["--save", "", "--appendonly", "no", "--maxmemory", "256mb", "--maxmemory-policy", "allkeys-lru"]
          ports:
            - {name: redis, containerPort: 6379}
          readinessProbe:
            exec: {command: ["redis-cli", "ping"]}
            periodSeconds: 5
          resources:
            requests: {cpu: 100m, memory: 300Mi}
            limits: {memory: 400Mi}
          securityContext:
            allowPrivilegeEscalation: false
            capabilities: {drop: ["ALL"]}
---
apiVersion: v1
kind: Service
metadata:
  name: sgplan-redis
  labels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: cache}
spec:
  selector: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: cache}
  ports:
    - {name: redis, port: 6379, targetPort: redis}
