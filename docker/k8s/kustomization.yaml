# kubectl apply -k docker/k8s/   (set the image with: kustomize edit set image sgplan=REGISTRY/sgplan:TAG)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - configmap.yaml
  - secret.yaml
  - redis.yaml
  - deployment.yaml
  - service.yaml
  - hpa.yaml
