"""Closed loop on a full ROS 2 Jazzy install: kinematic_sim + reference + controller.

    ros2 launch pkblc_ros sim.launch.py law:=pkblc trajectory:=figure_eight scenario:=noise_slip \
        mode:=lockstep

The same nodes and parameter files (share/pkblc_ros/config) as ``pkblc-bringup``, which is the way
to run it without the ros2 CLI (and which compares the run with the core simulation).
"""
from __future__ import annotations

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'pkblc_ros'
PARAM_FILES = {'kinematic_sim': 'sim.yaml', 'reference': 'reference.yaml',
               'controller': 'controller.yaml', 'estimator': 'estimator.yaml'}
ARGUMENTS = {
    'law': ('pkblc', 'tracking law'),
    'trajectory': ('figure_eight', 'reference trajectory'),
    'scenario': ('noise_slip', 'disturbance scenario: ideal, noise, noise_slip, or a realistic '
                 'one of study_realistic.yaml: latency, actuation, encoder_slip, realistic, '
                 'realistic_ekf'),
    'estimator': ('false', 'true: the estimator node (EKF over odom, imu, fix) feeds the '
                  'controller its odometry/filtered (with scenario:=realistic_ekf)'),
    'mode': ('lockstep', 'lockstep (sim time, as fast as possible) or realtime'),
    'rate_hz': ('50.0', 'control rate (dt = 1 / rate_hz)'),
    'seed': ('0', 'base seed of the disturbance streams'),
    'trial': ('0', 'trial index'),
}


def _nodes(context, *args, **kwargs):
    arg = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    lockstep = arg['mode'] == 'lockstep'
    rate = float(arg['rate_hz'])
    config = os.path.join(get_package_share_directory(PACKAGE), 'config')
    files = {node: os.path.join(config, name) for node, name in PARAM_FILES.items()}
    sim = {'mode': arg['mode'], 'trajectory': arg['trajectory'], 'scenario': arg['scenario'],
           'seed': int(arg['seed']), 'trial': int(arg['trial']), 'dt': 1.0 / rate,
           'rate_hz': rate, 'use_clock': lockstep, 'cmd_input': 'twist_stamped',
           'sync_to_reference': not lockstep, 'exit_on_end': True}
    reference = {'trajectory': arg['trajectory'], 'start': 'zero' if lockstep else 'now',
                 'delay': 0.0 if lockstep else 3.0, 'spacing': 1.0 / rate}
    controller = {'law': arg['law'], 'mode': arg['mode'], 'rate_hz': rate, 'dt': 1.0 / rate,
                  'enable_stamped_cmd_vel': True}
    if lockstep:   # the trajectory itself as the reference, as pkblc-bringup does
        controller.update(trajectory=arg['trajectory'], trajectory_start='zero')
    with_estimator = arg['estimator'].lower() == 'true'
    extra = []
    if with_estimator:
        extra.append(Node(package=PACKAGE, executable='estimator', name='estimator',
                          output='screen', parameters=[files['estimator'], {
                              'scenario': arg['scenario'], 'dt': 1.0 / rate}]))
    return extra + [
        Node(package=PACKAGE, executable='reference', name='reference', output='screen',
             parameters=[files['reference'], reference]),
        Node(package=PACKAGE, executable='controller', name='controller', output='screen',
             parameters=[files['controller'], controller],
             remappings=[('odom', 'odometry/filtered')] if with_estimator else []),
        Node(package=PACKAGE, executable='kinematic_sim', name='kinematic_sim', output='screen',
             parameters=[files['kinematic_sim'], sim]),
    ]


def generate_launch_description():
    return LaunchDescription(
        [DeclareLaunchArgument(name, default_value=default, description=text)
         for name, (default, text) in ARGUMENTS.items()]
        + [OpaqueFunction(function=_nodes)])
