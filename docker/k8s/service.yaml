# Two ways in. A ClusterIP Service balances TCP connections, and a gRPC client keeps one HTTP/2 connection,
# so all of one client's calls go to one pod. `sgplan` suits many small clients or an L7 proxy in front
# (an Ingress with a gRPC backend, a mesh); `sgplan-headless` gives clients every pod's address for their own
# per-call balancing: target dns:///sgplan-headless:50051 with the round_robin policy.
apiVersion: v1
kind: Service
metadata:
  name: sgplan
  labels: {app.kubernetes.io/name: sgplan}
spec:
  type: ClusterIP
  selector: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: server}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, protocol: TCP, appProtocol: grpc}
    - {name: http, port: 8080, targetPort: http, protocol: TCP, appProtocol: http}
---
apiVersion: v1
kind: Service
metadata:
  name: sgplan-headless
  labels: {app.kubernetes.io/name: sgplan}
spec:
  clusterIP: None
  selector: {app.kubernetes.io/name: sgplan, app.kubernetes.io/component: server}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, protocol: TCP, appProtocol: grpc}
