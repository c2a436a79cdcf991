# What a run writes: CSV tables, TensorBoard events, Q-map pictures, videos, and file digests (the
# atomic writes themselves are server/files).
add_library(sam_learner_outputs STATIC
  crc32c.cpp
  file_digest.cpp
  tensorboard_writer.cpp
  metrics_log.cpp
  q_map_picture.cpp
  episode_video.cpp
)
target_include_directories(sam_learner_outputs PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_learner_outputs PUBLIC sam_sim sam_pictures sam_files opencv_core opencv_imgproc opencv_imgcodecs
                      opencv_videoio)
