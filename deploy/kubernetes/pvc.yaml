# Storage every shard and the merge share: the scene goes in /data/scene, parts in /data/parts.
# It must be ReadWriteMany (NFS, CephFS, EFS, Filestore...) since the shards run on several nodes.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: cherenkov-data
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 20Gi
