# kubectl apply -k deploy/kubernetes   (after filling secrets.yaml and the travel-data volume)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - namespace.yaml
  - configmap.yaml
  - secrets.yaml
  - storage.yaml
  - broker.yaml
  - coordinator.yaml
  - evaluator.yaml
  - landmarks.yaml
  - retrieval.yaml
  - paths.yaml
  - grounding.yaml
  - alignment.yaml
