<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>adaptive_ros</name>
  <version>0.1.0</version>
  <description>
    Direct adaptive control of nonlinear uncertain systems with unknown disturbances
    (Fu and Cheng, Theorem 2.1 / Corollary 2.1) as ROS 2 nodes: plant simulator,
    reference generator, adaptive controller, MCAP recorder and replayer.
  </description>
  <maintainer email="adaptive-ros@example.org">adaptive_ros developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- recordings (mcap-ros2-support brings mcap with it), MuJoCo plants: rosdep's pip keys -->
  <exec_depend>mcap-ros2-support</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-mujoco-pip</exec_depend>
  <!-- any arm from its description: Pinocchio, released for Jazzy; the UR5 and Panda
       descriptions of the shipped configurations (example-robot-data/robots/...) -->
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>example-robot-data</exec_depend>
  <!-- pyarrow, dask, distributed, optuna and cmaes (campaigns, the gain search) have no
       rosdep key: requirements-ros.txt, with pip (doc/getting_started.md) -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
