# Takes runs from `travel submit` (CURVE server, the same allow-list) and drives the stages
# through the broker. One replica: it holds the runs in flight.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: travel-coordinator
  namespace: travel
  labels: {app: travel, component: coordinator}
spec:
  replicas: 1
  selector:
    matchLabels: {app: travel, component: coordinator}
  template:
    metadata:
      labels: {app: travel, component: coordinator}
    spec:
      securityContext: {runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, runAsNonRoot: true}
      containers:
        - name: coordinator
          image: travel-cpp:latest
          command: [travel-coordinator]
          args:
            - --config
            - /etc/travel/config.yaml
            - --data
            - /data
            - --bind
            - tcp://0.0.0.0:5556
            - --secret-key
            - /etc/travel/keys/server.key
            - --allow-list
            - /etc/travel/keys/allowed
          ports:
            - {name: runs, containerPort: 5556}
          volumeMounts:
            - {name: config, mountPath: /etc/travel/config.yaml, subPath: config.yaml, readOnly: true}
            - {name: keys, mountPath: /etc/travel/keys, readOnly: true}
            - {name: data, mountPath: /data, readOnly: true}   # the train split's length prior
      volumes:
        - name: config
          configMap: {name: travel-config}
        - name: keys
          secret: {secretName: travel-server-keys, defaultMode: 0440}
        - name: data
          persistentVolumeClaim: {claimName: travel-data, readOnly: true}
---
# `travel submit --coordinator tcp://travel-coordinator.travel.svc.cluster.local:5556` (or a port-forward).
apiVersion: v1
kind: Service
metadata:
  name: travel-coordinator
  namespace: travel
spec:
  selector: {app: travel, component: coordinator}
  ports:
    - {name: runs, port: 5556, targetPort: runs}
