# The replicas' shared workflow registry and LLM response cache: one Redis. The registry's keys have no TTL and
# are kept in the append-only file on a persistent volume; the cache's have one, and volatile-lru evicts only
# them when memory is full.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: sgplan-redis
  labels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: cache}
spec:
  replicas: 1
  strategy: {type: Recreate}  # the volume is ReadWriteOnce: the old pod lets go of it before the new one starts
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
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: sgplan-redis-data}
      containers:
        - name: redis
          image: redis:7
          args: ["--save", "", "--appendonly", "yes", "--appendfsync", "everysec", "--dir", "/data",
                 "--maxmemory", "256mb", "--maxmemory-policy", "volatile-lru"]
          volumeMounts:
            - {name: data, mountPath: /data}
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
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: sgplan-redis-data
  labels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: cache}
spec:
  accessModes: ["ReadWriteOnce"]
  resources:
    requests: {storage: 1Gi}
