# The Majordomo broker, a CURVE server with the allow-list of travel-server-keys. One replica:
# workers and the coordinator reach it through the Service.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: travel-broker
  namespace: travel
  labels: {app: travel, component: broker}
spec:
  replicas: 1
  selector:
    matchLabels: {app: travel, component: broker}
  template:
    metadata:
      labels: {app: travel, component: broker}
    spec:
      securityContext: {runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001, runAsNonRoot: true}
      containers:
        - name: broker
          image: travel-cpp:latest
          command: [travel-broker]
          args:
            - --bind
            - tcp://0.0.0.0:5555
            - --secret-key
            - /etc/travel/keys/server.key
            - --allow-list
            - /etc/travel/keys/allowed
          ports:
            - {name: mdp, containerPort: 5555}
          volumeMounts:
            - {name: config, mountPath: /etc/travel/config.yaml, subPath: config.yaml, readOnly: true}
            - {name: keys, mountPath: /etc/travel/keys, readOnly: true}
      volumes:
        - name: config
          configMap: {name: travel-config}
        - name: keys
          secret: {secretName: travel-server-keys, defaultMode: 0440}
---
# Workers and the coordinator connect to tcp://travel-broker.travel.svc.cluster.local:5555.
apiVersion: v1
kind: Service
metadata:
  name: travel-broker
  namespace: travel
spec:
  selector: {app: travel, component: broker}
  ports:
    - {name: mdp, port: 5555, targetPort: mdp}
