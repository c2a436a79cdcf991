# sam images, one per role, from one build stage (compiled once; both targets reuse its cached layers):
#   docker build -f docker/Dockerfile --target server  -t sam-server:latest  .   # sam_env_server
#   docker build -f docker/Dockerfile --target bridge  -t sam-bridge:latest  .   # sam_robot_bridge (cameras, robots)
#   docker build -f docker/Dockerfile --target learner -t sam-learner:latest .   # sam_learner, sam_eval, Python client
# from the repository root; without --target it builds the server image (the last stage).
# docker/Dockerfile.dockerignore keeps local build trees out of the context.
# Every stage installs its packages through scripts/setup.sh, the script CI runs: the build stage the build set,
# each runtime stage only its runtime set (setup.sh --runtime ROLE), so the images cannot drift from CI.

FROM debian:12 AS build
WORKDIR /src
COPY scripts/setup.sh scripts/setup.sh
RUN bash scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAM_BUILD_TESTS=OFF \
 && cmake --build build --target sam_env_server sam_robot_bridge sam_learner sam_eval sam_proto_python \
 && mkdir -p /opt/sam/server/bin /opt/sam/bridge/bin /opt/sam/learner/bin \
 && cp build/server/service/sam_env_server /opt/sam/server/bin/ \
 && cp build/robot_bridge/sam_robot_bridge /opt/sam/bridge/bin/ \
 && cp build/learner/sam_learner build/learner/sam_eval /opt/sam/learner/bin/ \
 && ls -l /opt/sam/server/bin /opt/sam/bridge/bin /opt/sam/learner/bin

# The learner image: sam_learner (default), sam_eval and the Python client with its generated stubs.
FROM debian:12 AS learner
COPY scripts/setup.sh /tmp/setup.sh
RUN bash /tmp/setup.sh --runtime learner && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/setup.sh
COPY --from=build /opt/sam/learner/bin/ /usr/local/bin/
RUN ! ldd /usr/local/bin/* | grep "not found"
COPY --from=build /src/build/generated/python /opt/sam/python
COPY scripts/python /opt/sam/scripts/python
ENV SAM_PYTHON_STUBS=/opt/sam/python
WORKDIR /runs
ENTRYPOINT ["sam_learner"]
CMD ["--help"]

# The bridge image: sam_robot_bridge, the same contract served by tracked real robots (docker/README.md,
# "Cameras": a container sees a V4L2 camera only when it is passed in). Its defaults, like the server's,
# are SAM_HOST=0.0.0.0 and SAM_PORT=50052 (flags beat them); it needs --config or --fake-world.
FROM debian:12 AS bridge
COPY scripts/setup.sh /tmp/setup.sh
RUN bash /tmp/setup.sh --runtime bridge && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/setup.sh
COPY --from=build /opt/sam/bridge/bin/ /usr/local/bin/
RUN ! ldd /usr/local/bin/* | grep "not found"
ENV SAM_HOST=0.0.0.0 SAM_PORT=50052
EXPOSE 50052
ENTRYPOINT ["sam_robot_bridge"]
CMD ["--help"]

# The server image: runtime libraries only.
FROM debian:12 AS server
COPY scripts/setup.sh /tmp/setup.sh
RUN bash /tmp/setup.sh --runtime server && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /tmp/setup.sh
COPY --from=build /opt/sam/server/bin/ /usr/local/bin/
# Fails the build when the runtime set lacks a library a binary needs.
RUN ! ldd /usr/local/bin/* | grep "not found"
# Defaults as environment variables (flags beat them): inside a container the server must listen on every
# interface to be reachable at all, so SAM_HOST=0.0.0.0. `docker run sam-server --host 127.0.0.1 --port 50077`
# or `-e SAM_PORT=50077` replace them. Add a token (--token-file or SAM_TOKEN) and TLS whenever the container
# network is not private. The simulation renders headless through Mesa's surfaceless EGL (no GPU, no X server);
# SAM_EGL_PLATFORM=device prefers a GPU when the container has one.
ENV SAM_HOST=0.0.0.0 SAM_PORT=50051
EXPOSE 50051
ENTRYPOINT ["sam_env_server"]
