# An Autoware vehicle: the node on Autoware's vehicle status topics.
#   ros2 run steer_feedback node --ros-args \
#     --params-file config/steer_feedback.yaml --params-file THIS_FILE
# Needs autoware_vehicle_msgs importable (source the Autoware workspace);
# start-up then logs "adapter autoware: subscribed to
# vehicle/status/steering_status, vehicle/status/velocity_status".
# Topics (Autoware's names; the node's relative names resolve to them in
# the root namespace), both specified at 10 Hz:
#   /vehicle/status/steering_status  SteeringReport  the road-wheel angle
#   /vehicle/status/velocity_status  VelocityReport  the motion and speed
# Remaps, for a node in a namespace (-r __ns:=/car1) or other topics:
#   -r vehicle/status/steering_status:=/vehicle/status/steering_status
#   -r vehicle/status/velocity_status:=/vehicle/status/velocity_status
#   -r steering/feedback_effort:=/wheel_device/effort   # the FFB wheel
# VelocityReport is at base_link, Autoware's rear-axle centre:
# vehicle.odometry_x below puts it there (-vehicle.rear_axle_distance;
# set both to your vehicle's).
/**:
  ros__parameters:
    input:
      # input.timeout stays the shipped 0.1 s: the steering's timeout
      # scales to 2.5 periods of the 10 Hz report (0.25 s, at most
      # 0.3 s); the speed and the motion have their own 0.5 s
      steer_source: topic          # the steering report (steering/angle)
      speed_source: twist          # VelocityReport's longitudinal speed
      motion_source: twist         # VelocityReport for the slip
      # Both 10 Hz inputs are reconstructed between their samples, one
      # sample period (100 ms) late; the steer rate is the reconstructed
      # angle's (docs/interface.md, "Slow inputs")
    vehicle:
      odometry_x: -1.4365          # m: base_link, the rear axle (1.4365 m
                                   # behind the centre of mass by default)
