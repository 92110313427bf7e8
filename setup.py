from glob import glob
import os

from setuptools import find_packages
from setuptools import setup

package_name = 'adaptive_ros'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['tests']),
    package_data={package_name: ['fastdds_profile.xml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        (os.path.join('share', package_name, 'config'), glob('config/*.yaml')),
        (os.path.join('share', package_name, 'config', 'models'),
         glob('config/models/*.xml') + glob('config/models/*.urdf')),
        (os.path.join('share', package_name, 'config', 'campaigns'),
         glob('config/campaigns/*.yaml')),
        *[(os.path.join('share', package_name, 'config', 'campaigns', name),
           glob(f'config/campaigns/{name}/*.yaml'))
          for name in sorted(os.listdir('config/campaigns'))
          if os.path.isdir(os.path.join('config/campaigns', name))],
        (os.path.join('share', package_name, 'config', 'tuning'), glob('config/tuning/*.yaml')),
        (os.path.join('share', package_name, 'config', 'envelopes'),
         glob('config/envelopes/*.yaml')),
    ],
    # What the package imports at run time beside ROS 2 itself (rclpy and the message
    # packages come from ROS: package.xml); requirements-ros.txt pins the ones rosdep has
    # no key for, requirements.txt every one for this repository's own environment.
    install_requires=['setuptools', 'numpy', 'scipy', 'PyYAML', 'matplotlib', 'mcap',
                      'mcap-ros2-support', 'rosbags', 'mujoco', 'pin', 'pyarrow', 'dask',
                      'distributed', 'optuna', 'cmaes'],
    zip_safe=True,
    # colcon test runs pytest when 'test' extras name it (the template's tests_require is
    # gone from setuptools >= 72, which warns on it)
    extras_require={'test': ['pytest']},
    maintainer='adaptive_ros developers',
    maintainer_email='adaptive-ros@example.org',
    description='Direct adaptive control (Fu and Cheng) as ROS 2 nodes',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'adaptive-ros-sim = adaptive_ros.tools.sim:main',
            'adaptive-ros-plot = adaptive_ros.tools.plot:main',
            'plant_simulator = adaptive_ros.nodes.plant_simulator:main',
            'reference_generator = adaptive_ros.nodes.reference_generator:main',
            'adaptive_controller = adaptive_ros.nodes.adaptive_controller:main',
            'mcap_recorder = adaptive_ros.nodes.mcap_recorder:main',
            'mcap_replayer = adaptive_ros.nodes.mcap_replayer:main',
            'adaptive-ros-rerun = adaptive_ros.tools.rerun:main',
            'adaptive-ros-bench = adaptive_ros.tools.bench:main',
            'adaptive-ros-recover = adaptive_ros.tools.recover:main',
            'adaptive-ros-experiment = adaptive_ros.tools.experiment:main',
            'adaptive-ros-campaign = adaptive_ros.tools.campaign:main',
            'adaptive-ros-compare = adaptive_ros.tools.compare:main',
            'adaptive-ros-tune = adaptive_ros.tools.tune:main',
            'adaptive-ros-certify = adaptive_ros.tools.certify:main',
        ],
    },
)
