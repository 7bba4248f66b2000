# Merges the parts of render-job.yaml into /data/parts/image.exr and image.png. Apply it once the
# render Job is complete (deploy/kubernetes/run.sh waits for that); it refuses, and writes nothing, if
# a part is missing, damaged or does not belong to the same render.
apiVersion: batch/v1
kind: Job
metadata:
  name: cherenkov-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: cherenkov:latest
          command: ["/opt/cherenkov/deploy/merge.sh"]
          env:
            - name: SHARDS
              value: "8"
            - name: OUT_DIR
              value: /data/parts
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: cherenkov-data
