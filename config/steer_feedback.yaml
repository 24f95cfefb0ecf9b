# steer_feedback defaults: Table I of Prakash, Vignati, Sabbioni, in SI.
# ros2 run steer_feedback node --ros-args --params-file THIS_FILE
/**:  # any node name and namespace: works with -r __ns:=... and __node:=...
  ros__parameters:
    tire:
      vertical_load: 1962.0        # N (200 kg)
      width: 0.145                 # m
      diameter: 0.5042             # m
      pressure: 250000.0           # Pa
      construction: radial         # radial | bias
      torsional_stiffness: 3000.0  # N m/rad
      # Magic Formula tire at speed; relative: to the package share dir
      property_file: config/tires/paper_145_60R13.tir
      relaxation_length: 0.0       # m, 0: from the property file
      # road mu the .tir data stand on: LMUY x road mu / this.  0.7, the
      # shipped road's: there the tire is as its file gives it (its own
      # peak mu_y is 0.878; docs/magic_formula.md, "The road's friction")
      file_friction_coefficient: 0.7
    road:
      friction_coefficient: 0.7    # Table I; contact patch (eq 8) and LMUY
    loop:
      rate_hz: 1000.0              # Hz, one torque message per tick
      executor: events             # events | single (start-up only)
      realtime_priority: 0         # SCHED_FIFO 1-99, 0 off (start-up only)
      integration_step: 0.001      # s, longest model sub-step
      max_substeps: 100            # per tick
    input:
      timeout: 0.1                 # s of silence before a steering input
                                   # (angle, rate, joint) is stale; for a
                                   # slow source 2.5 of its periods, up
                                   # to 3 x this (10 Hz: 0.25 s)
      speed_timeout: 0.5           # s, the speed's: 10 Hz with margin
      motion_timeout: 0.5          # s, odometry's and twist's
      rate_source: auto            # auto | topic | angle
      rate_filter_time_constant: 0.02  # s, angle-derived rate filter
      max_angle: 1.0               # rad
      max_rate: 10.0               # rad/s
      max_speed: 100.0             # m/s (wheel speed and odometry)
      max_yaw_rate: 10.0           # rad/s (odometry, twist)
      # where each quantity comes from: auto (the source heard first,
      # while it is heard; two at once are a warning) or pinned
      steer_source: auto           # auto | topic | joint_state
      speed_source: auto           # auto | topic | odometry | twist
      motion_source: auto          # auto | odometry | twist
      steering_joint: steering_joint    # joint in steering/joint_states
      steering_joints: [steering_joint]  # or the left and right hinges (mean)
      steering_joint_angle: road_wheel  # road_wheel | hand_wheel
      max_joints: 256                   # most joints of a JointState input; more: refused unread
      queue_depth: 10                   # kept per input between ticks; a coarse /clock needs its step's count (start-up only)
      hand_wheel_joint: hand_wheel      # joint in handwheel/joint_states
      max_hand_wheel_angle: 12.566370614359172  # rad, 2 turns
      max_hand_wheel_rate: 60.0    # rad/s
      joy_axis: -1                 # axis of joy (sensor_msgs/Joy) that is the hand wheel; -1: off
      joy_range: 7.853981633974483  # rad at axis +1: half a 900 deg wheel
      link_blend_time: 0.0         # s, a new speed ramps in; 0: at once
      link_delay_warn: 0.2         # s, link delay WARN (docs/teleoperation.md)
      # CARLA: road-wheel angle at steer 1 until vehicle_info (70 deg)
      carla_max_steer_angle: 1.2217304763960306  # rad
    model:
      aligning: true               # the tire at speed; false: paper only
      combined_friction: true      # side force shrinks M_f,lim
      steering_system: true        # two tires to the hand wheel; false:
                                   # one tire's moment x output.gain
    vehicle:                       # single-track model, a small car
      slip_source: auto            # auto | odometry | model
      front_axle_distance: 1.0235  # m, centre of mass to front axle
      rear_axle_distance: 1.4365   # m, centre of mass to rear axle
      odometry_x: 0.0              # m, odometry's point forward of the centre
                                   # of mass (rear-axle base_link: -1.4365)
      mass: 685.0                  # kg
      yaw_inertia: 972.0           # kg m^2
      rear_tire_file: ''           # '': tire.property_file
    axle:                          # the steered axle, a small car on
                                   # Table I's tires (docs/steering_system.md)
      track_width: 1.42            # m, Toyota Aygo 2005-09 (car-param.com)
      ackermann_percentage: 60.0   # %, assumed
      caster_angle: 0.03490658503988659  # rad, 2 deg (docs/references.md: 1.7-2)
      kingpin_inclination: 0.29670597283903605  # rad, 17 deg (docs/references.md)
      scrub_radius: 0.010          # m (docs/references.md: -3 to 19 mm)
      wheel_radius: 0.2381         # m, D/2 less eq 1's deflection
      cg_height: 0.50              # m, assumed
      front_roll_stiffness_share: 0.6  # assumed, = front weight share
    steering:
      mechanical_trail: 0.0083     # m, 0.2381 m x tan(2 deg caster)
      ratio:                       # hand-wheel / mean road-wheel angle
        hand_wheel_angles: [0.0]   # rad; one value: a constant ratio
        ratios: [15.2]             # median of commaai/opendbc steerRatio
      efficiency: 1.0              # backward; losses in the friction
      friction_torque: 0.5         # N m at the hand wheel, assumed
      friction_smoothing_rate: 0.05  # rad/s, assumed
      damping: 0.05                # N m s/rad (docs/references.md: 0.02-0.1)
      hand_wheel_angle_limit: 8.79645943005142  # rad, 1.4 turns each way
      end_stop_stiffness: 50.0     # N m/rad, assumed
      end_stop_damping: 2.8        # N m s/rad, critical with 0.04 kg m^2
      assist:                      # power assist (docs/steering_system.md)
        enabled: true              # false: none, a steer-by-wire feel
        hand_wheel_torques: [0.0, 1.0, 6.0]  # N m, the driver's
        vehicle_speeds: [0.0, 10.0, 30.0]    # m/s, one row each
        torques: [0.0, 0.0, 15.0,  # N m: none within 1 N m (dead band),
                  0.0, 0.0, 10.0,  # then factor 3 at rest (CarMaker),
                  0.0, 0.0, 5.0]   # 2 at 10 m/s, 1 at 30 m/s
    output:
      gain: 1.0                    # feel scale: N m out per hand-wheel N m
      max_torque: 5.0              # N m, both signs
      hard_max_torque: 10.0        # N m, device rating, start-up only
      slew_rate: 200.0             # N m/s
      max_step: 1.0                # N m per tick, however long the tick
      fade_time: 0.2               # s
      device_rated_torque: 10.0    # N m that steering/feedback_effort = 1
      invert: false                # effort negated: device positive CW
      left_wheel_frame: front_left_wheel    # frame of tire/front_left/wrench
      right_wheel_frame: front_right_wheel  # frame of tire/front_right/wrench
