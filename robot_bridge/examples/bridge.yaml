# A sam_robot_bridge config for one tabletop station: an overhead USB camera, the tag layout next
# to this file, and an Anki Vector set up with the Vector SDK (its ~/.anki_vector/sdk_config.ini).
#   sam_robot_bridge --config robot_bridge/examples/bridge.yaml --port 50052
# Relative paths are relative to this file's folder.
stations:
  - name: table-1
    room: SmallEmpty                 # the simulation preset the mirror uses: its size and receptacle
    camera:
      source: "0"                    # /dev/video0 by index; or /dev/video2, clip.mp4, frames/
      calibration: camera.yaml       # written by: sam_bridge_tool calibrate ... --out camera.yaml
      frames_per_s: 30
      width_px: 1280
      height_px: 720
    tags: tags.yaml
    robot:
      driver: vector
      name: Vector-A1B2              # the [serial] entry's name in sdk_config.ini
      sdk_config: ~/.anki_vector/sdk_config.ini
      max_wheel_speed_m_per_s: 0.15
      max_turn_rate_rad_per_s: 2.0
    timing: {pose_timeout_s: 0.5, action_timeout_s: 30, still_time_s: 0.5, reset_timeout_s: 60}
    tracking: {decimate: 2, min_decision_margin: 25, cube_missing_frames: 5, receptacle_frames: 2}
