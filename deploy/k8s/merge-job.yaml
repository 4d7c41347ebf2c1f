# Merges every shard of ascent-mc into /data/study; run.sh applies it once
# ascent-mc is complete. `merge` refuses a set that does not cover the
# whole study (a failed shard) unless given --partial.
apiVersion: batch/v1
kind: Job
metadata:
  name: ascent-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example/ascent:0.1.0
          command: ["/bin/sh", "-c", "ascent merge /data/shards/* --out /data/study"]
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: ascent-mc-data }
