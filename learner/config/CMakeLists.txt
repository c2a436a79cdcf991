# A run's configuration: the learner's keys beside the environment's, how the tools build it
# (preset, experiment file, --set), and the Q-network's layer widths.
add_library(sam_learner_config STATIC learner_config.cpp config_loading.cpp network_shape.cpp)
target_include_directories(sam_learner_config PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_learner_config PUBLIC sam_sim yaml-cpp nlohmann_json::nlohmann_json)
