# A CARLA ego vehicle (carla-ros-bridge, role name ego_vehicle).
#   ros2 run steer_feedback node --ros-args -p use_sim_time:=true \
#     --params-file config/steer_feedback.yaml --params-file THIS_FILE
# Needs carla_msgs importable (the bridge's workspace); start-up then logs
# "adapter carla: subscribed to carla/ego_vehicle/vehicle_status,
# carla/ego_vehicle/vehicle_info".  The bridge publishes /clock: run the
# node on simulated time.
# Topics, at the bridge's 20 Hz tick (fixed_delta_seconds 0.05):
#   /carla/ego_vehicle/vehicle_status  CarlaEgoVehicleStatus  steer, speed
#   /carla/ego_vehicle/vehicle_info    CarlaEgoVehicleInfo (latched): the
#                                      front wheels' max steer angle
# Another role name (role_name:=hero), or a node in a namespace:
#   -r carla/ego_vehicle/vehicle_status:=/carla/hero/vehicle_status
#   -r carla/ego_vehicle/vehicle_info:=/carla/hero/vehicle_info
#   -r steering/feedback_effort:=/wheel_device/effort   # the FFB wheel
/**:
  ros__parameters:
    input:
      # input.timeout stays the shipped 0.1 s: the steering's timeout
      # scales to 2.5 periods of the 20 Hz status (0.125 s); the
      # speed's is input.speed_timeout (0.5 s)
      steer_source: topic          # the status's control.steer
      speed_source: topic          # the status's velocity
      # rad: the road-wheel angle at steer 1 until vehicle_info comes
      # (70 deg, carla.WheelPhysicsControl's default)
      carla_max_steer_angle: 1.2217304763960306
      # The 20 Hz status is reconstructed between its samples, one sample
      # period (50 ms) late (docs/interface.md, "Slow inputs")
