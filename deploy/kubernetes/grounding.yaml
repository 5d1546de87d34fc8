# Step 4: grounding, the expensive stage: scale with `kubectl -n travel scale deployment
# travel-grounding --replicas=N` (or edit replicas); the broker spreads batches over them.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: travel-grounding
  namespace: travel
  labels: {app: travel, component: grounding}
spec:
  replicas: 4
  selector:
    matchLabels: {app: travel, component: grounding}
  template:
    metadata:
      labels: {app: travel, component: grounding}
    spec:
      securityContext: {runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, runAsNonRoot: true}
      containers:
        - name: grounding
          image: travel-cpp:latest
          command: [travel-grounding]
          args:
            - --config
            - /etc/travel/config.yaml
            - --data
            - /data
            - --secret-key
            - /etc/travel/keys/worker.key
          volumeMounts:
            - {name: config, mountPath: /etc/travel/config.yaml, subPath: config.yaml, readOnly: true}
            - {name: keys, mountPath: /etc/travel/keys, readOnly: true}
            - {name: data, mountPath: /data, readOnly: true}
      volumes:
        - name: config
          configMap: {name: travel-config}
        - name: keys
          secret: {secretName: travel-worker-keys, defaultMode: 0440}
        - {name: data, persistentVolumeClaim: {claimName: travel-data, readOnly: true}}
