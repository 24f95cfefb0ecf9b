# The shipped defaults with the paper's model alone (model.aligning false,
# one steered tire: model.steering_system false, and the gain 0.1 the
# paper-only node shipped with): for the tests that check replays of the
# paper's scenarios against its equations.  Every other parameter keeps its
# default, which is the value in config/steer_feedback.yaml
# (test_shipped_parameters_are_the_node_defaults).
/**:
  ros__parameters:
    model:
      aligning: false
      steering_system: false
    output:
      gain: 0.1
