# The learner as a Job. An init container resolves the headless Service to the ready env
# server pods and writes the --servers list; the learner then drives instances on all of them,
# authenticating with the token of the Secret sam-token, mounted as a file (--token-file).
apiVersion: batch/v1
kind: Job
metadata:
  name: sam-learner
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      volumes:
        - {name: shared, emptyDir: {}}
        - {name: runs, persistentVolumeClaim: {claimName: sam-runs}}
        - name: sam-token  # the servers' token (see env-server.yaml), as a file
          secret: {secretName: sam-token, defaultMode: 0400}
      initContainers:
        - name: find-env-servers
          image: sam-learner:latest  # any image with getent, awk and paste; this one is pulled anyway
          command: ["/bin/sh", "-c"]  # the image's entrypoint is sam_learner; override it
          workingDir: /shared  # the image's is /runs, which only the learner container mounts
          args:
            - |
              until getent ahostsv4 sam-env >/dev/null; do sleep 2; done
              getent ahostsv4 sam-env | awk '{print $1}' | sort -u | sed 's/$/:50051/' | paste -sd, - > /shared/servers
              echo "env servers: $(cat /shared/servers)"
          volumeMounts: [{name: shared, mountPath: /shared}]
      containers:
        - name: sam-learner
          image: sam-learner:latest  # docker/Dockerfile --target learner
          command: ["/bin/sh", "-c"]
          args:
            - exec sam_learner --env LargeColumns --servers "$(cat /shared/servers)"
              --envs-per-server 2 --token-file /secrets/sam/token --out /runs/large-columns
          volumeMounts:
            - {name: shared, mountPath: /shared}
            - {name: runs, mountPath: /runs}
            - {name: sam-token, mountPath: /secrets/sam, readOnly: true}
          resources:
            requests: {cpu: "4", memory: 8Gi}
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: sam-runs
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests: {storage: 10Gi}
