# Example autoscaling: planning is CPU-bound, so scale on CPU; scale in slowly so long Plan streams can end.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: sgplan
  labels: {app.kubernetes.io/name: sgplan}
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: sgplan}
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 600
      policies:
        - {type: Pods, value: 1, periodSeconds: 120}
