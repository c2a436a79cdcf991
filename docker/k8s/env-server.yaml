# Env servers: a Deployment with one server per node (pod anti-affinity) behind a headless
# Service, whose DNS name resolves to every ready pod's IP. Scale with
#   kubectl scale deployment/sam-env --replicas=N
# The token comes from the Secret sam-token (key "token"), mounted as a file and read with
# --token-file, never on a command line or in the environment:
#   kubectl create secret generic sam-token --from-literal=token="$(openssl rand -hex 32)"
apiVersion: apps/v1
kind: Deployment
metadata:
  name: sam-env
  labels: {app: sam-env}
spec:
  replicas: 4
  selector:
    matchLabels: {app: sam-env}
  template:
    metadata:
      labels: {app: sam-env}
    spec:
      terminationGracePeriodSeconds: 30  # SIGTERM: finish in-flight steps, close instances, exit 0
      affinity:
        podAntiAffinity:
          requiredDuringSchedulingIgnoredDuringExecution:
            - labelSelector:
                matchLabels: {app: sam-env}
              topologyKey: kubernetes.io/hostname
      containers:
        - name: sam-env-server
          image: sam-server:latest  # docker/Dockerfile --target server
          imagePullPolicy: IfNotPresent
          # The image's entrypoint is sam_env_server with SAM_HOST=0.0.0.0 and SAM_PORT=50051 set in its
          # environment; a --host or --port here would replace them.
          args: ["--env", "LargeColumns", "--threads", "0", "--max-envs", "32", "--idle-timeout", "1800",
                 "--token-file", "/secrets/sam/token"]
          volumeMounts:
            - {name: sam-token, mountPath: /secrets/sam, readOnly: true}
          ports:
            - {name: grpc, containerPort: 50051}
          readinessProbe:
            grpc: {port: 50051}  # the standard grpc.health.v1.Health service
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            periodSeconds: 20
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 8Gi}
      volumes:
        - name: sam-token
          secret: {secretName: sam-token, defaultMode: 0400}
---
apiVersion: v1
kind: Service
metadata:
  name: sam-env
spec:
  clusterIP: None  # headless: DNS answers with every ready pod
  selector: {app: sam-env}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc}
