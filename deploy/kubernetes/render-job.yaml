# The shards of one cherenkov render as an Indexed Job: pod K gets JOB_COMPLETION_INDEX=K and renders
# shard K of SHARDS into /data/parts/part-K.partial. Keep `completions`, `parallelism` and SHARDS equal.
# A pod that is evicted or deleted gets SIGTERM, writes its checkpoint within the grace period and exits
# 75; the Job starts it again and it resumes from the checkpoint. Then run merge-job.yaml
# (deploy/kubernetes/run.sh does both).
apiVersion: batch/v1
kind: Job
metadata:
  name: cherenkov-render
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 24
  # Evictions and preemptions (the pod checkpoints and exits 75) do not count against backoffLimit.
  podFailurePolicy:
    rules:
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  template:
    metadata:
      labels:
        app: cherenkov-render
    spec:
      restartPolicy: Never
      # Long enough to finish the current iteration and write the checkpoint.
      terminationGracePeriodSeconds: 300
      containers:
        - name: shard
          image: cherenkov:latest
          command: ["/opt/cherenkov/deploy/shard.sh"]
          env:
            - name: SHARDS
              value: "8"
            - name: SCENE
              value: /data/scene/scene.pbrt
            - name: OUT_DIR
              value: /data/parts
            - name: CHECKPOINT_EVERY
              value: 10m
            - name: RENDER_ARGS
              value: "--threads 4"
            # JOB_COMPLETION_INDEX, the shard index, is set by Kubernetes for Indexed Jobs.
          resources:
            requests:
              cpu: "4"
              memory: 4Gi
            limits:
              memory: 8Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: cherenkov-data
