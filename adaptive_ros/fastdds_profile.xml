<?xml version="1.0" encoding="UTF-8" ?>
<!--
  adaptive_ros's Fast DDS defaults (adaptive_ros/dds.py): every node of the package uses them
  unless FASTRTPS_DEFAULT_PROFILES_FILE or FASTDDS_DEFAULT_PROFILES_FILE names a profile of
  the user's own. Everything not set here is rmw_fastrtps's own; the ROS QoS of each topic
  (reliability, history, depth, durability) still comes from the node.

  participant: a new participant announces itself 30 times in its first 3 s instead of 5
  times in its first 0.5 s, so that processes started together find each other within about
  a second.

  data_writer, for a recording that loses nothing (doc/recording.md):
  - heartbeatPeriod 20 ms instead of 3 s. A reliable reader acknowledges, and asks again for
    what it missed (a shared-memory port that was full while its process was descheduled),
    only when a heartbeat comes: with 3 s, a writer destroyed at its node's stop never sent
    again what was lost in its last seconds, and a stop that waited for acknowledgments took
    up to 3 s.
  - max_blocking_time 30 s instead of 100 ms. A lock-step output is keep-all: its writer
    holds every sample until each reliable reader has it, and a publish waits while the
    writer's history is full. 30 s is longer than the participant lease (20 s), after which
    a reader whose process died is forgotten and the loop goes on.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="adaptive_ros_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>30</count>
            <period>
              <sec>0</sec>
              <nanosec>100000000</nanosec>
            </period>
          </initialAnnouncements>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <data_writer profile_name="adaptive_ros_writer" is_default_profile="true">
    <qos>
      <reliability>
        <max_blocking_time>
          <sec>30</sec>
          <nanosec>0</nanosec>
        </max_blocking_time>
      </reliability>
    </qos>
    <times>
      <heartbeatPeriod>
        <sec>0</sec>
        <nanosec>20000000</nanosec>
      </heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
