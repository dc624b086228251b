# A Kubernetes indexed Job that writes one dataset, one shard per pod:
#
#     kubectl apply -f deploy/kubernetes/dataset-job.yaml
#
# `completionMode: Indexed` gives each pod its index in JOB_COMPLETION_INDEX;
# Kubernetes does not tell a pod the Job's `completions`, so the command
# names the count: `--shard auto/8` must match `completions: 8`. All pods
# write into one volume that every node mounts (ReadWriteMany); a pod that
# is retried resumes its own shard (`--resume`).
#
# The image is any image with the `chassis` binary and the repository's
# `models/` and `datasets/` (their relative paths kept, since a spec names
# its model relative to itself), here under /opt/chassis.
apiVersion: batch/v1
kind: Job
metadata:
  name: chassis-dataset-paper-friction
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: chassis
          image: registry.example.org/chassis:latest
          workingDir: /opt/chassis
          command:
            - chassis
            - dataset
            - datasets/paper_friction.toml
            - --out
            - /data/paper_friction
            - --shard
            - auto/8
            - --jobs
            - "2"
            - --resume
          resources:
            requests: { cpu: "2", memory: 256Mi }
            limits: { memory: 1Gi }
          volumeMounts:
            - { name: data, mountPath: /data }
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: chassis-datasets
