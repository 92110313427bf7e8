<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant defaults for the processes adaptive_ros's tools and tests start
  (adaptive_ros/tools/discovery.py): a new participant announces itself 30 times in its first
  3 s instead of 5 times in its first 0.5 s (Fast DDS's default), so that processes started
  together find each other within about a second. Everything else is rmw_fastrtps's own:
  ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST still keeps discovery on loopback.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="adaptive_ros_discovery" is_default_profile="true">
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
</profiles>
