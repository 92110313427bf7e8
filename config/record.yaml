# Record a lock-step run from its first sample: give this file after the experiment's, to the
# three nodes and to the recorder, in any start order:
#
#   ros2 run adaptive_ros <node> --ros-args --params-file config/one_link.yaml \
#       --params-file config/record.yaml [-p output:=run.mcap for the recorder]
#
# The simulator, the reference generator and the controller then count the recorder among
# the subscribers they wait for before the first sample (an example's file alone waits for
# the other nodes only), and the recorder subscribes to joint_states only once it has matched
# the other topics, so the loop starts with the recording ready.
/**/plant_simulator:
  ros__parameters:
    min_subscribers: 2            # joint_states: the controller and the recorder
    min_clock_subscribers: 2      # /clock: the reference generator and the recorder's clock

/**/reference_generator:
  ros__parameters:
    min_subscribers: 2            # reference: the controller and the recorder

/**/adaptive_controller:
  ros__parameters:
    min_subscribers:
      effort_command: 2           # the simulator and the recorder
      effort_controller_commands: 1
      state: 1

/**/mcap_recorder:
  ros__parameters:
    use_sim_time: true
    topics: [joint_states, reference, effort_command, effort_controller/commands,
             adaptive_controller/state]
    ready_topics: [reference, effort_command, effort_controller/commands,
                   adaptive_controller/state]
    gate_topics: [joint_states]
