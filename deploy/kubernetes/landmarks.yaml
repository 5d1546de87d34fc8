# Step 1: the landmarks of each instruction.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: travel-landmarks
  namespace: travel
  labels: {app: travel, component: landmarks}
spec:
  replicas: 1
  selector:
    matchLabels: {app: travel, component: landmarks}
  template:
    metadata:
      labels: {app: travel, component: landmarks}
    spec:
      securityContext: {runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, runAsNonRoot: true}
      containers:
        - name: landmarks
          image: travel-cpp:latest
          command: [travel-landmarks]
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
