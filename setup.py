"""ament_python package definition for pkblc_ros (colcon build, ros2 run, and pip install -e)."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'pkblc_ros'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*', 'benchmarks', 'benchmarks.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', sorted(glob('config/*.yaml'))),
        ('share/' + PACKAGE + '/launch', sorted(glob('launch/*.launch.py'))),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='pkblc_ros maintainers',
    maintainer_email='maintainers@pkblc-ros.invalid',
    description='P-KBLC and baseline trajectory-tracking laws for differential-drive robots, '
                'with ROS 2 nodes, a Monte Carlo study and MCAP tooling.',
    license='Apache-2.0',
    python_requires='>=3.10',
    entry_points={
        'console_scripts': [
            # ROS executables (ros2 run pkblc_ros <name>)
            'kinematic_sim = pkblc_ros.ros.kinematic_sim_node:main',
            'reference = pkblc_ros.ros.reference_node:main',
            'controller = pkblc_ros.ros.controller_node:main',
            'recorder = pkblc_ros.ros.recorder_node:main',
            'replay = pkblc_ros.ros.replay_node:main',
            'estimator = pkblc_ros.ros.estimator_node:main',
            # command-line tools
            'pkblc-sim = pkblc_ros.cli.sim:main',
            'pkblc-study = pkblc_ros.cli.study:main',
            'pkblc-bringup = pkblc_ros.cli.bringup:main',
            'pkblc-bag = pkblc_ros.cli.bag:main',
        ],
    },
)
