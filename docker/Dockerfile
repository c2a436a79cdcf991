# sam_env_server (and sam_learner) image. Installs exactly what CI installs, through the same
# scripts/setup.sh, so the image cannot drift from what the tests run on.
#   docker build -f docker/Dockerfile -t sam:latest .     (from the repository root; BuildKit
#   applies docker/Dockerfile.dockerignore, which keeps local build trees out of the context)
FROM debian:12 AS build
WORKDIR /src
COPY scripts/setup.sh scripts/setup.sh
RUN bash scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# SAM_TARGETS: what the image carries; drop sam_learner for a server-only image.
ARG SAM_TARGETS="sam_env_server sam_learner"
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAM_BUILD_TESTS=OFF \
 && cmake --build build --target ${SAM_TARGETS} sam_proto_python \
 && mkdir -p /opt/sam/bin \
 && for target in ${SAM_TARGETS}; do find build -type f -name "$target" -perm -u+x -exec cp {} /opt/sam/bin/ \; ; done \
 && ls /opt/sam/bin

# The runtime image: same packages (setup.sh), only the binaries from the build stage.
FROM debian:12
COPY scripts/setup.sh /tmp/setup.sh
RUN bash /tmp/setup.sh && rm -rf /var/lib/apt/lists/* /tmp/setup.sh
COPY --from=build /opt/sam/bin/ /usr/local/bin/
COPY --from=build /src/build/generated/python /opt/sam/python
COPY scripts/python /opt/sam/scripts/python
ENV SAM_PYTHON_STUBS=/opt/sam/python
# The simulation renders headless through Mesa's surfaceless EGL (no GPU, no X server);
# SAM_EGL_PLATFORM=device prefers a GPU when the container has one.
EXPOSE 50051
# Inside a container the server must listen on every interface to be reachable at all; add
# --token (and --tls-cert/--tls-key) whenever the container network is not private.
ENTRYPOINT ["sam_env_server", "--host", "0.0.0.0", "--port", "50051"]
CMD ["--env", "SmallEmpty"]
