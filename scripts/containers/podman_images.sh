# shellcheck shell=bash
# Shared by scripts/check_images.sh and scripts/check_kube.sh (sourced, not run): podman set-up and the
# two images built from a clean clone of the current commit. Needs root.

start_all=$(date +%s)
times=()
step() { echo; echo "== $* ($(($(date +%s) - start_all)) s)"; }
timed() {  # timed NAME COMMAND...: runs it, records "NAME: S s"
  local name=$1 t0; shift; t0=$(date +%s)
  "$@"
  times+=("$name: $(($(date +%s) - t0)) s")
}
print_times() {
  echo
  echo "== times"
  printf '  %s\n' "${times[@]}"
  echo "  all: $(($(date +%s) - start_all)) s"
}

# podman_prepare WORKDIR: installs podman, runc, debootstrap and podman-compose from Debian when missing,
# and points podman at WORKDIR/containers.conf.
podman_prepare() {
  local W=$1 need=() tool
  for tool in podman runc debootstrap podman-compose; do command -v "$tool" >/dev/null || need+=("$tool"); done
  if [ ${#need[@]} -gt 0 ]; then
    apt-get -o DPkg::Lock::Timeout=900 update -qq
    DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 install -y -qq "${need[@]}" >/dev/null
  fi
  podman --version
  mkdir -p "$W"
  # This sandbox needs runc (crun rejects its hybrid cgroups) and ulimits no higher than the VM allows.
  printf '[containers]\ndefault_ulimits = ["nofile=20000:20000", "nproc=32768:32768"]\n[engine]\nruntime = "runc"\n' \
    >"$W/containers.conf"
  export CONTAINERS_CONF=$W/containers.conf
}

# podman_base_image WORKDIR: docker.io/library/debian:12, pulled, or where no registry can be reached made
# with debootstrap (minbase, apt caches and lists removed like the official image) from the archive apt uses.
podman_base_image() {
  local W=$1 mirror
  if ! podman image exists docker.io/library/debian:12 && ! podman pull -q docker.io/library/debian:12 2>/dev/null; then
    mirror=$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources)
    rm -rf "$W/rootfs"
    debootstrap --variant=minbase bookworm "$W/rootfs" "$mirror" >"$W/debootstrap.log"
    cp /etc/apt/sources.list.d/debian.sources "$W/rootfs/etc/apt/sources.list.d/"
    rm -f "$W/rootfs/etc/apt/sources.list"
    rm -rf "$W/rootfs/var/cache/apt/archives/"*.deb "$W/rootfs/var/cache/apt/"*.bin "$W/rootfs/var/lib/apt/lists/"*
    printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost ip6-loopback\n' >"$W/rootfs/etc/hosts"
    tar -C "$W/rootfs" -c . | podman import - docker.io/library/debian:12 >/dev/null
    rm -rf "$W/rootfs"
  fi
  podman images docker.io/library/debian:12
}

# podman_build_images REPO WORKDIR TAG: clones REPO's HEAD into WORKDIR/src (uncommitted changes are not in
# it) and builds sam-server:TAG, sam-learner:TAG and sam-bridge:TAG (one shared, cached build stage), each labelled with
# the commit (org.opencontainers.image.revision). Leaves the shell in WORKDIR/src.
podman_build_images() {
  local repo=$1 W=$2 tag=$3 revision
  if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
    echo "note: uncommitted changes in $repo are not in the clone (the images are built from HEAD)"
  fi
  rm -rf "$W/src" && git clone -q "$repo" "$W/src" && cd "$W/src" || return 1
  git log -1 --format='%h %s' | cut -c1-100
  revision=$(git rev-parse HEAD)
  step "build the server image"
  timed "build server image (compiles the build stage)" \
    podman build --pull=never --network host --label "org.opencontainers.image.revision=$revision" \
    -f docker/Dockerfile --target server -t "sam-server:$tag" .
  local image
  for image in learner bridge; do
    step "build the $image image"
    timed "build $image image (reuses the build stage)" \
      podman build --pull=never --network host --label "org.opencontainers.image.revision=$revision" \
      -f docker/Dockerfile --target "$image" -t "sam-$image:$tag" .
  done
}

# image_revision IMAGE: the commit an image was built from ("unknown" when it carries no label).
image_revision() {
  podman image inspect "$1" --format '{{index .Labels "org.opencontainers.image.revision"}}' 2>/dev/null |
    sed 's/^$/unknown/; s/^<no value>$/unknown/'
}
