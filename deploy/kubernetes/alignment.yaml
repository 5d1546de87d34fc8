# Step 5: alignment and ranking.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: travel-alignment
  namespace: travel
  labels: {app: travel, component: alignment}
spec:
  replicas: 1
  selector:
    matchLabels: {app: travel, component: alignment}
  template:
    metadata:
      labels: {app: travel, component: alignment}
    spec:
      securityContext: {runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, runAsNonRoot: true}
      containers:
        - name: alignment
          image: travel-cpp:latest
          command: [travel-alignment]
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
