from glob import glob

from setuptools import find_packages, setup

package_name = 'esni_bringup'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml', 'README.md']),
        ('share/' + package_name + '/config', glob('config/*')),
        ('share/' + package_name + '/launch', glob('launch/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ESNI maintainers',
    maintainer_email='maintainers@esni-robotics.org',
    description='ESNI bringup: the esni CLI, graph description, params, ros2cli stand-in.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'esni = esni_bringup.cli:main',
            'ros2 = esni_bringup.ros2cli.main:main',
        ],
    },
)
