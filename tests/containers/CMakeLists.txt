# The container scripts' own logic (the images and the live runs are checked by scripts/check_images.sh
# and scripts/check_kube.sh, by hand, with podman): the Kubernetes manifests rewritten for podman.
add_test(NAME containers.kube_for_podman
  COMMAND /usr/bin/python3 ${SAM_SOURCE_ROOT}/tests/containers/kube_for_podman_test.py)
set_tests_properties(containers.kube_for_podman PROPERTIES TIMEOUT 60 LABELS containers)
