# The containers: the images' runtime sets and the container scripts' own logic. The images themselves and
# the live runs are checked by scripts/check_images.sh and scripts/check_kube.sh, by hand, with podman.

# The Kubernetes manifests rewritten for podman.
add_test(NAME containers.kube_for_podman
  COMMAND /usr/bin/python3 ${SAM_SOURCE_ROOT}/tests/containers/kube_for_podman_test.py)
set_tests_properties(containers.kube_for_podman PROPERTIES TIMEOUT 60 LABELS containers)

# Every shared library of a shipped binary comes with its image's runtime set (setup.sh --runtime ROLE);
# only where every shipped binary is built (not in the sanitizer builds without the learner).
if(TARGET sam_env_server AND TARGET sam_robot_bridge AND TARGET sam_learner AND TARGET sam_eval)
  add_test(NAME containers.runtime_sets
    COMMAND /usr/bin/python3 ${SAM_SOURCE_ROOT}/tests/containers/runtime_sets_test.py
            server=$<TARGET_FILE:sam_env_server> bridge=$<TARGET_FILE:sam_robot_bridge>
            learner=$<TARGET_FILE:sam_learner> learner=$<TARGET_FILE:sam_eval>)
  set_tests_properties(containers.runtime_sets PROPERTIES TIMEOUT 120 LABELS containers)
endif()
