# Lock-step without a recorder: the experiment files' start-up waits, less the recorder's
# readers. Give it after the experiment's file, to each node:
#   ros2 run adaptive_ros plant_simulator --ros-args --params-file $CFG \
#     --params-file $SHARE/config/without_recorder.yaml
/**/plant_simulator:
  ros__parameters:
    min_subscribers: 1            # joint_states: the controller
    min_clock_subscribers: 1      # /clock: the reference generator

/**/reference_generator:
  ros__parameters:
    min_subscribers: 1            # reference: the controller

/**/adaptive_controller:
  ros__parameters:
    min_subscribers:
      effort_command: 1           # the simulator
      effort_controller_commands: 0
      state: 0
