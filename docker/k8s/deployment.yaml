# sgplan-server pods: non-root, read-only root file system, gRPC health probes (Kubernetes >= 1.24 probes
# grpc.health.v1.Health natively), configuration from the ConfigMap and the API key from the Secret.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: sgplan
  labels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: server}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: server}
  strategy:
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}
  template:
    metadata:
      labels: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: server}
      # Prometheus's kubernetes-pods discovery scrapes each pod's HTTP door (SGPLAN_HTTP_LISTEN below).
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # SIGTERM: the server turns NOT_SERVING, drains for 1.5 s and exits; this leaves room for that.
      terminationGracePeriodSeconds: 10
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: sgplan-server
          image: sgplan:latest
          imagePullPolicy: IfNotPresent
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
            - {name: http, containerPort: 8080, protocol: TCP}
          envFrom:
            - configMapRef: {name: sgplan-config}
          env:
            - {name: SGPLAN_LISTEN, value: "0.0.0.0:50051"}
            # /metrics, /healthz, /readyz and JSON (POST /v1/<Method>) on the same rules as the gRPC port.
            - {name: SGPLAN_HTTP_LISTEN, value: "0.0.0.0:8080"}
            # Plaintext inside the cluster network; mount a certificate and set SGPLAN_TLS_CERT/KEY for TLS.
            - {name: SGPLAN_ALLOW_INSECURE_REMOTE, value: "true"}
            - {name: SGPLAN_LLM_API_KEY_FILE, value: /var/run/secrets/sgplan/api-key}
          volumeMounts:
            - {name: scenes, mountPath: /data, readOnly: true}
            - {name: state, mountPath: /var/lib/sgplan}
            - {name: llm-key, mountPath: /var/run/secrets/sgplan, readOnly: true}
            - {name: tmp, mountPath: /tmp}
          startupProbe:
            grpc: {port: 50051}
            periodSeconds: 1
            failureThreshold: 30
          readinessProbe:
            grpc: {port: 50051}
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            grpc: {port: 50051}
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {cpu: "2", memory: 4Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
      volumes:
        # Scene files LoadScene may read: replace with a PersistentVolumeClaim or another read-only source.
        - name: scenes
          emptyDir: {}
        - name: state
          emptyDir: {}
        - name: llm-key
          secret: {secretName: sgplan-llm, defaultMode: 0440}
        # The root file system is read-only; scratch space goes here.
        - name: tmp
          emptyDir: {}
