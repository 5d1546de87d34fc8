# The data root (R2R, connectivity, observations; read by every stage and the evaluator) and the
# evaluator's reports. Fill travel-data once (e.g. a Job that copies ../shared/data into it).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: travel-data
  namespace: travel
spec:
  accessModes: [ReadOnlyMany]
  resources:
    requests:
      storage: 20Gi
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: travel-reports
  namespace: travel
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 5Gi
