# Scores each episode and sends its record back to the client, which writes the run's files
# where it runs; `travel submit --evaluator-out /reports/<run>` also has a copy written to this
# volume. One replica (a run is scored and journaled by one evaluator).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: travel-evaluator
  namespace: travel
  labels: {app: travel, component: evaluator}
spec:
  replicas: 1
  selector:
    matchLabels: {app: travel, component: evaluator}
  template:
    metadata:
      labels: {app: travel, component: evaluator}
    spec:
      securityContext: {runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, runAsNonRoot: true}
      containers:
        - name: evaluator
          image: travel-cpp:latest
          command: [travel-evaluator]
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
            - {name: reports, mountPath: /reports}
      volumes:
        - name: config
          configMap: {name: travel-config}
        - name: keys
          secret: {secretName: travel-worker-keys, defaultMode: 0440}
        - {name: data, persistentVolumeClaim: {claimName: travel-data, readOnly: true}}
        - {name: reports, persistentVolumeClaim: {claimName: travel-reports}}
