# CURVE keys. Replace the placeholders with `travel keygen` output before applying, e.g.
#   travel keygen --out keys/server; travel keygen --out keys/worker; travel keygen --out keys/client
#   cat keys/server.pub keys/worker.pub keys/client.pub | grep -v '^#' > keys/allowed
#   kubectl -n travel create secret generic travel-server-keys --from-file=server.key=keys/server.key \
#     --from-file=server.pub=keys/server.pub --from-file=allowed=keys/allowed --dry-run=client -o yaml
# (and travel-worker-keys from worker.key and server.pub). A placeholder left in fails the
# pod at start with the file named ("not a Z85 CURVE key").
apiVersion: v1
kind: Secret
metadata:
  name: travel-server-keys
  namespace: travel
type: Opaque
stringData:
  server.key: REPLACE-with-keys/server.key
  server.pub: REPLACE-with-keys/server.pub
  allowed: REPLACE-with-the-allowed-public-keys
---
apiVersion: v1
kind: Secret
metadata:
  name: travel-worker-keys
  namespace: travel
type: Opaque
stringData:
  worker.key: REPLACE-with-keys/worker.key
  server.pub: REPLACE-with-keys/server.pub
