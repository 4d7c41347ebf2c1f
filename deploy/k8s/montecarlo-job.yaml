# One shard per pod of an Indexed Job: pod i runs shard i of K (here
# K = 50 shards of a 5000-launch study); the shards write to a shared
# ReadWriteMany volume, merged afterwards by merge-job.yaml (run.sh).
# Image: any image with the `ascent` binary on PATH.
apiVersion: batch/v1
kind: Job
metadata:
  name: ascent-mc
spec:
  completionMode: Indexed
  completions: 50            # K
  parallelism: 10
  backoffLimitPerIndex: 2    # retry a shard, not the whole Job (Kubernetes >= 1.29)
  maxFailedIndexes: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example/ascent:0.1.0
          resources:
            requests: { cpu: "4", memory: 512Mi }
          env:
            - { name: RAYON_NUM_THREADS, value: "4" }
          command: ["/bin/sh", "-c"]
          args:
            - >-
              ascent montecarlo --scenario /config/scenario.toml
              --runs 5000 --seed 1
              --shard "$JOB_COMPLETION_INDEX/50"
              --out "/data/shards/$JOB_COMPLETION_INDEX"
          volumeMounts:
            - { name: data, mountPath: /data }
            - { name: config, mountPath: /config }
      volumes:
        - name: data
          persistentVolumeClaim: { claimName: ascent-mc-data }
        - name: config
          configMap: { name: ascent-scenario }
