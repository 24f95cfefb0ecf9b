# A ros2_control Ackermann model (Gazebo with gz_ros2_control, or a robot):
# joint_state_broadcaster on /joint_states with the two steering hinges,
# ackermann_steering_controller's odometry at base_link (the rear axle),
# and optionally a steer-by-wire motor behind a JointGroupEffortController.
#   ros2 run steer_feedback node --ros-args \
#     --params-file config/steer_feedback.yaml --params-file THIS_FILE \
#     -r steering/joint_states:=/joint_states \
#     -r vehicle/odometry:=/ackermann_steering_controller/odometry \
#     -r steering/effort_command:=/effort_controller/commands
# What each line assumes (docs/interface.md, In a vehicle stack):
# - /joint_states: joint_state_broadcaster lists every joint with
#   position, velocity and effort, NaN where a joint lacks the interface;
#   the hinges' names are the racecar and gz_ros2_control demos' (another
#   model: front_left_steer_joint, front_right_steer_joint, ...).  The
#   road-wheel angle is the hinges' mean.
# - /ackermann_steering_controller/odometry: nav_msgs/Odometry whose twist
#   is base_link's, the rear axle's centre (steering_controllers_library's
#   odometry), so vehicle.odometry_x = -vehicle.rear_axle_distance.
#   Give your model's geometry: vehicle.front_axle_distance and
#   vehicle.rear_axle_distance from its centre of mass, and odometry_x
#   minus the second (the values below are the shipped small car's).
# - /effort_controller/commands: a JointGroupEffortController with the
#   steering motor's joint takes std_msgs/Float64MultiArray [torque].
/**:
  ros__parameters:
    input:
      steering_joints: [left_steering_hinge_joint, right_steering_hinge_joint]
      steer_source: joint_state    # the hinges only, never a stray topic
      speed_source: odometry       # the controller's forward speed
      motion_source: odometry
      # the ros2_control demos publish at 10 Hz: the shipped
      # input.timeout (0.1 s) scales to 2.5 periods of it (0.25 s, at
      # most 0.3 s; the slow input is interpolated between samples, one
      # period late); speed and motion have 0.5 s already
    vehicle:
      front_axle_distance: 1.0235  # m, centre of mass to front axle
      rear_axle_distance: 1.4365   # m, centre of mass to rear axle
      odometry_x: -1.4365          # m: base_link is the rear axle
