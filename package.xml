<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pkblc_ros</name>
  <version>0.1.0</version>
  <description>
    P-KBLC (preview-kinematic backstepping Lyapunov control) and seven baseline trajectory-tracking
    laws for differential-drive robots: a pure numpy core, a Monte Carlo study, ROS 2 nodes (kinematic
    simulator, timed reference, pluggable controller, MCAP recorder, bag replay) and offline bag metrics.
  </description>
  <maintainer email="maintainers@pkblc-ros.invalid">pkblc_ros maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_python</buildtool_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-zstandard</exec_depend>
  <exec_depend>python3-lz4</exec_depend>
  <!-- not in rosdep's base keys on every platform: installed from PyPI (requirements.txt) -->
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-rerun-sdk-pip</exec_depend>
  <exec_depend>python3-casadi-pip</exec_depend>
  <exec_depend>python3-cma-pip</exec_depend>
  <!-- optional, from PyPI (requirements.txt): numba compiles the core's hot loops (saturation,
       arc integration, path queries, mpc_grid, MPPI); without it the same results from numpy,
       slower -->

  <test_depend>ament_flake8</test_depend>
  <test_depend>python3-mypy</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
