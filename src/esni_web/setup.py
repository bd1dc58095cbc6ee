from glob import glob

from setuptools import find_packages, setup

package_name = 'esni_web'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml', 'README.md']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/static', glob('static/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ESNI maintainers',
    maintainer_email='maintainers@esni-robotics.org',
    description='ESNI on the web: the live page and the Foxglove bridge.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'web_node = esni_web.web_node:main',
        ],
    },
)
